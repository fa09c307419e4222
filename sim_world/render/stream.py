"""Frames rendered ahead in a worker process (own GL context and model), streamed through a bounded queue,
so that rendering overlaps estimation on the second core.
"""

from __future__ import annotations

import multiprocessing as mp
import queue as queue_mod
import traceback
from collections.abc import Iterator

import numpy as np

from measurements import StereoFrame
from sim_world.render.calibration import make_calibration
from sim_world.render.config import CameraConfig, RenderWorldConfig
from sim_world.render.gl import GLUnavailableError
from sim_world.terrain import TerrainConfig

_POLL_S = 0.5


class RenderWorkerError(RuntimeError):
    """The render worker failed; the message carries its traceback."""


def _worker(world_cfg, cam_cfg, terrain_cfg, seed, times_s, p_w, R_wb, v_w, omega_b, out_q, stop, cache_dir) -> None:
    try:
        from sim_world.render.gl import configure_backend

        configure_backend()  # before mujoco is imported in this fresh process
        from sim_world.render.renderer import StereoRenderer
        from sim_world.terrain import Terrain

        with StereoRenderer(world_cfg, cam_cfg, Terrain(terrain_cfg), seed) as renderer:
            if cache_dir is not None:
                from sim_world.render.dataset import CleanFrameCache

                cache = CleanFrameCache(renderer, cache_dir)
                frames = (cache.frame(float(t), p_w[i], R_wb[i]) for i, t in enumerate(times_s))
            else:
                frames = renderer.render_frames(times_s, p_w, R_wb, v_w, omega_b)  # pipelined
            for i, f in enumerate(frames):
                if stop.is_set():
                    return
                while not stop.is_set():
                    try:
                        out_q.put(("frame", i, f.left, f.right), timeout=_POLL_S)
                        break
                    except queue_mod.Full:
                        continue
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
    At most ``queue_size`` frames wait in memory; closing
    the generator early stops the worker.
    """
    times_s = np.asarray(times_s, float)
    n = len(times_s)
    p_w, R_wb = np.asarray(p_w, float).reshape(n, 3), np.asarray(R_wb, float).reshape(n, 3, 3)
    if (v_w_m_s is None) != (omega_b_rad_s is None):
        raise ValueError("give both v_w_m_s and omega_b_rad_s (for motion blur) or neither")
    calib = make_calibration(cam_cfg)
    ctx = mp.get_context(start_method)
    out_q = ctx.Queue(maxsize=queue_size)
    stop = ctx.Event()
    if clean_cache_dir is not None and cam_cfg.blur_exposure_s > 0:
        raise ValueError("clean_cache_dir: the clean-frame cache cannot hold motion-blurred frames; set blur off")
    args = (
        world_cfg,
        cam_cfg,
        terrain_cfg,
        seed,
        times_s,
        p_w,
        R_wb,
        v_w_m_s,
        omega_b_rad_s,
        out_q,
        stop,
        clean_cache_dir,
    )
    proc = ctx.Process(target=_worker, args=args, name="stereo-render", daemon=True)
    proc.start()
    try:
        received = 0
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
                _, i, left, right = msg
                received += 1
                yield StereoFrame(t_s=float(times_s[i]), left=left, right=right, calib=calib)
    finally:
        stop.set()
        while proc.is_alive():
            try:
                out_q.get(timeout=0.05)
            except queue_mod.Empty:
                proc.join(timeout=0.05)
        proc.join()
