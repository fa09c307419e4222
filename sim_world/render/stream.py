"""Frames rendered ahead in a worker process (own GL context and model), streamed through a bounded queue,
so that rendering overlaps estimation on the second core.
"""

from __future__ import annotations

import atexit
import multiprocessing as mp
import os
import queue as queue_mod
import signal
import threading
import time
import traceback
from collections.abc import Iterator
from multiprocessing import shared_memory

import numpy as np

from measurements import StereoFrame
from sim_world.render.calibration import make_calibration
from sim_world.render.config import CameraConfig, RenderWorldConfig
from sim_world.render.gl import GLUnavailableError
from sim_world.terrain import TerrainConfig

_POLL_S = 0.5
_PARENT_POLL_S = 0.2
# Workers started here and not yet joined, with their queues, event and frame slots: held so that an exception
# that unwinds the consumer (Ctrl-C) cannot free them, which unlinks their semaphores while a worker may still be
# starting up and about to open them (it would fail with a traceback of its own).
_LIVE: dict = {}


@atexit.register  # runs before multiprocessing's own exit handler (which unlinks the semaphores)
def _end_live_workers() -> None:
    for proc in list(_LIVE):
        proc.terminate()
    for proc in list(_LIVE):
        proc.join(timeout=2.0)
        _LIVE[proc][-1].close(unlink=True)  # a stream never finished (Ctrl-C): its shared memory goes too


class _FrameSlots:
    """``n`` stereo pairs of (H, W) uint8 images in one shared-memory block, so that a frame crosses from the
    worker to the consumer as one copy in and one copy out instead of a pickle through a pipe (more copies and
    a system call per 64 kB on both sides). The worker writes frame i into slot i mod n, then queues i; the
    consumer copies the pair out before it takes the next index. At most ``queue_size`` indices wait in the
    queue, so with n = queue_size + 2 the worker never overwrites a pair that has not been copied out."""

    def __init__(self, shm: shared_memory.SharedMemory, cam_cfg: CameraConfig, n: int) -> None:
        self._shm = shm
        self._pairs: np.ndarray | None = np.ndarray(
            (n, 2, cam_cfg.height_px, cam_cfg.width_px), np.uint8, buffer=shm.buf
        )

    @property
    def name(self) -> str:
        return self._shm.name

    @staticmethod
    def nbytes(cam_cfg: CameraConfig, n: int) -> int:
        return n * 2 * cam_cfg.height_px * cam_cfg.width_px

    def put(self, i: int, left: np.ndarray, right: np.ndarray) -> None:
        pair = self._pairs[i % len(self._pairs)]
        pair[0], pair[1] = left, right

    def get(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        pair = self._pairs[i % len(self._pairs)]
        return pair[0].copy(), pair[1].copy()

    def close(self, unlink: bool = False) -> None:
        """Detach (idempotent); ``unlink`` also frees the block (the consumer's side, once)."""
        if self._pairs is None:
            return
        self._pairs = None  # the view first: a block with a live view cannot be closed
        self._shm.close()
        if unlink:
            self._shm.unlink()


class RenderWorkerError(RuntimeError):
    """The render worker failed; the message carries its traceback."""


def exit_when_orphaned(parent_pid: int) -> None:
    """Watchdog thread of the worker: end the process as soon as its parent is gone (even SIGKILLed), so that
    no renderer (and, with it, no multiprocessing resource tracker) outlives the run."""
    while os.getppid() == parent_pid:
        time.sleep(_PARENT_POLL_S)
    os._exit(1)


def start_orphan_watch(parent_pid: int) -> None:
    """Start ``exit_when_orphaned`` in a daemon thread of this (child) process."""
    threading.Thread(target=exit_when_orphaned, args=(parent_pid,), name="orphan-watch", daemon=True).start()


def _worker(world_cfg, cam_cfg, terrain_cfg, seed, in_q, out_q, stop, cache_dir, parent_pid, shm_name, n_slots) -> None:
    # Ctrl-C reaches the whole process group: the parent handles it (and ends this worker), no second traceback.
    # SIGINT was blocked from the fork on (see stream_frames), so one that came while this process started up
    # is dropped here too.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    start_orphan_watch(parent_pid)
    times_s, p_w, R_wb, v_w, omega_b = in_q.get()
    try:
        from sim_world.render.gl import configure_backend

        configure_backend()  # before mujoco is imported in this fresh process
        import cv2

        # This process is one core of a run's two (the estimator has the other): OpenCV's own thread pool
        # only adds contention, 4.8 against 3.0 CPU-ms per exposed pair here, the same bytes.
        cv2.setNumThreads(0)
        from sim_world.render.renderer import StereoRenderer
        from sim_world.terrain import Terrain

        with StereoRenderer(world_cfg, cam_cfg, Terrain(terrain_cfg), seed) as renderer:
            if cache_dir is not None:
                from sim_world.render.dataset import CleanFrameCache

                cache = CleanFrameCache(renderer, cache_dir)
                frames = (cache.frame(float(t), p_w[i], R_wb[i]) for i, t in enumerate(times_s))
            else:
                frames = renderer.render_frames(times_s, p_w, R_wb, v_w, omega_b)  # pipelined
            slots = _FrameSlots(shared_memory.SharedMemory(name=shm_name), cam_cfg, n_slots)
            try:
                for i, f in enumerate(frames):
                    if stop.is_set():
                        return
                    slots.put(i, f.left, f.right)  # the slot's previous frame was copied out (see _FrameSlots)
                    while not stop.is_set():
                        try:
                            out_q.put(("frame", i), timeout=_POLL_S)
                            break
                        except queue_mod.Full:
                            continue
            finally:
                slots.close()
        out_q.put(("done",))
    except GLUnavailableError as e:
        out_q.put(("gl", str(e)))
    except Exception:  # reported to the consumer, which raises it
        out_q.put(("error", traceback.format_exc()))


def stream_frames(
    world_cfg: RenderWorldConfig,
    cam_cfg: CameraConfig,
    terrain_cfg: TerrainConfig,
    seed: int,
    times_s: np.ndarray,
    p_w: np.ndarray,
    R_wb: np.ndarray,
    v_w_m_s: np.ndarray | None = None,
    omega_b_rad_s: np.ndarray | None = None,
    queue_size: int = 8,
    start_method: str = "spawn",
    clean_cache_dir: str | None = None,
) -> Iterator[StereoFrame]:
    """Yield the frames at ``times_s`` for IMU poses (p_w (N, 3), R_wb (N, 3, 3)), rendered by a worker.

    Same bytes as ``StereoRenderer.render`` in-process. With ``clean_cache_dir`` (and motion blur off) the
    worker takes noise-free images from a ``CleanFrameCache`` there (rendering only the poses it lacks)
    and adds this seed's noise, so runs that differ in seed or estimator settings render once.
    At most ``queue_size`` frames wait in memory; closing the generator early stops the worker.

    The worker starts at this call (not at the first frame). It ignores Ctrl-C (the parent's to handle), is
    ended at the parent's exit, and ends itself within ``_PARENT_POLL_S`` if the parent dies.
    """
    times_s = np.asarray(times_s, float)
    n = len(times_s)
    p_w, R_wb = np.asarray(p_w, float).reshape(n, 3), np.asarray(R_wb, float).reshape(n, 3, 3)
    if (v_w_m_s is None) != (omega_b_rad_s is None):
        raise ValueError("give both v_w_m_s and omega_b_rad_s (for motion blur) or neither")
    calib = make_calibration(cam_cfg)
    if clean_cache_dir is not None and cam_cfg.blur_exposure_s > 0:
        raise ValueError("clean_cache_dir: the clean-frame cache cannot hold motion-blurred frames; set blur off")
    ctx = mp.get_context(start_method)
    in_q, out_q, stop = ctx.Queue(), ctx.Queue(maxsize=queue_size), ctx.Event()
    in_q.cancel_join_thread()  # never wait at exit to hand the poses to a worker that is gone
    n_slots = queue_size + 2  # frames queued, the one the consumer copies out, the one the worker writes
    slots = _FrameSlots(
        shared_memory.SharedMemory(create=True, size=_FrameSlots.nbytes(cam_cfg, n_slots)), cam_cfg, n_slots
    )
    args = (world_cfg, cam_cfg, terrain_cfg, seed, in_q, out_q, stop, clean_cache_dir, os.getpid(), slots.name, n_slots)
    proc = ctx.Process(target=_worker, args=args, name="stereo-render", daemon=True)
    # Small arguments (the poses follow through in_q) make start() quick; SIGINT, blocked meanwhile, is
    # inherited blocked by the worker, which then ignores it.
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        proc.start()
        _LIVE[proc] = (in_q, out_q, stop, slots)
    except BaseException:
        slots.close(unlink=True)
        raise
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
    in_q.put((times_s, p_w, R_wb, v_w_m_s, omega_b_rad_s))
    return _receive(proc, out_q, stop, times_s, calib, slots)


def _receive(proc, out_q, stop, times_s: np.ndarray, calib, slots: _FrameSlots) -> Iterator[StereoFrame]:
    """The worker's frames in order, copied out of their shared slots; on close or error, stop the worker,
    wait for it and free the shared memory."""
    n, received = len(times_s), 0
    try:
        while received < n:
            try:
                msg = out_q.get(timeout=_POLL_S)
            except queue_mod.Empty:
                if not proc.is_alive():
                    raise RenderWorkerError(f"render worker died (exit code {proc.exitcode})") from None
                continue
            if msg[0] == "gl":
                raise GLUnavailableError(msg[1])
            if msg[0] == "error":
                raise RenderWorkerError(f"render worker failed:\n{msg[1]}")
            if msg[0] == "frame":
                i = msg[1]
                left, right = slots.get(i)
                received += 1
                yield StereoFrame(t_s=float(times_s[i]), left=left, right=right, calib=calib)
    finally:
        stop.set()
        if received < n:  # closed early or failed: do not wait for a frame being drawn (Ctrl-C within a second)
            proc.terminate()
        while proc.is_alive():
            try:
                out_q.get(timeout=0.05)
            except queue_mod.Empty:
                proc.join(timeout=0.05)
        proc.join()
        _LIVE.pop(proc, None)
        slots.close(unlink=True)
