"""Renderer benchmark: ``python -m sim_world.render.bench [--frames N] [--blocks B] [--repeats R]``.

Prints stereo pairs/s at 640x480 at about 10 m and 150 m above ground: in one process, frame by frame
(``render``) and pipelined (``render_frames``), timed in interleaved blocks of N pairs (median of B blocks,
so that both see the same machine load); and through the worker process. Also the ratio to a trivial GL
scene on the same machine (to compare loaded machines), the terrain's levels of detail drawn, memory (RSS),
the world build cost (median of R builds; texture synthesis uncached once), the dataset's PNG disk cost and
the clean-frame cache's cost per pair (size, CPU-ms to write and to read back) as ``.npy`` and as PNG.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import tempfile
import time
from pathlib import Path

from sim_world.render import configure_backend

configure_backend()

import cv2  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from measurements.so3 import R_from_euler_zyx  # noqa: E402
from sim_world.render.config import CameraConfig, RenderWorldConfig  # noqa: E402
from sim_world.render.dataset import PNG_PARAMS  # noqa: E402
from sim_world.render.gl import create_context  # noqa: E402
from sim_world.render.renderer import StereoRenderer  # noqa: E402
from sim_world.render.stream import stream_frames  # noqa: E402
from sim_world.render.texture import _generate  # noqa: E402
from sim_world.terrain import Terrain, TerrainConfig  # noqa: E402

R_ENU_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])


def _rss_mb() -> float:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmRSS")) / 1024.0


def path(terrain: Terrain, agl_m: float, n: int, rate_hz: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A straight 10 m/s flight north-east at constant height above ground, gently yawing."""
    t = np.arange(n) / rate_hz
    xy = np.stack([7.0 * t, 7.0 * t], axis=1)
    p = np.c_[xy, terrain.height_m(xy[:, 0], xy[:, 1]) + agl_m]
    R = np.stack([R_ENU_NED @ R_from_euler_zyx(0.0, 0.0, np.deg2rad(45.0 + 2.0 * k / rate_hz)) for k in range(n)])
    return t, p, R


def cache_costs(pairs: list[np.ndarray]) -> dict[str, tuple[float, float, float]]:
    """Clean-cache storage of (H, 2W) uint8 pairs: format -> (kB/pair, CPU-ms to write, CPU-ms to read back)."""
    formats = {
        "npy": (lambda f, a: np.save(f, a, allow_pickle=False), lambda f: np.load(f, allow_pickle=False)),
        "png": (lambda f, a: cv2.imwrite(str(f), a, PNG_PARAMS), lambda f: cv2.imread(str(f), cv2.IMREAD_UNCHANGED)),
    }
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, (write, read) in formats.items():
            files = [Path(tmp) / f"{i}.{name}" for i in range(len(pairs))]
            c0 = time.process_time()
            for f, a in zip(files, pairs, strict=True):
                write(f, a)
            c1 = time.process_time()
            for f, a in zip(files, pairs, strict=True):
                if not np.array_equal(read(f), a):
                    raise AssertionError(f"clean cache as {name}: a pair did not read back as written")
            c2 = time.process_time()
            n = len(pairs)
            out[name] = (sum(f.stat().st_size for f in files) / n / 1e3, (c1 - c0) / n * 1e3, (c2 - c1) / n * 1e3)
    return out


def trivial_pairs_per_s(cam: CameraConfig, n: int) -> float:
    """A plane and a box drawn side by side at the same size: the machine's GL speed right now."""
    xml = f"""<mujoco><visual><global offwidth="{2 * cam.width_px}" offheight="{cam.height_px}"/>
    <quality offsamples="0"/></visual><worldbody><light pos="0 0 10" castshadow="false"/>
    <geom type="plane" size="50 50 1"/><geom type="box" size="1 1 1" pos="0 5 1"/>
    <camera name="c" pos="0 -5 2" xyaxes="1 0 0 0 0.3 1" ipd="0.41"/></worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    gl = create_context(2 * cam.width_px, cam.height_px)
    ctx = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_100)
    mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, ctx)
    scn = mujoco.MjvScene(m, maxgeom=10)
    scn.stereo = mujoco.mjtStereo.mjSTEREO_SIDEBYSIDE
    cam_v = mujoco.MjvCamera()
    cam_v.type, cam_v.fixedcamid = mujoco.mjtCamera.mjCAMERA_FIXED, 0
    rect = mujoco.MjrRect(0, 0, 2 * cam.width_px, cam.height_px)
    buf = np.empty((cam.height_px, 2 * cam.width_px, 3), np.uint8)
    opt = mujoco.MjvOption()
    t0 = time.perf_counter()
    for _ in range(n):
        mujoco.mjv_updateScene(m, d, opt, None, cam_v, mujoco.mjtCatBit.mjCAT_ALL, scn)
        mujoco.mjr_render(rect, scn, ctx)
        mujoco.mjr_readPixels(buf, None, rect, ctx)
    rate = n / (time.perf_counter() - t0)
    ctx.free()
    gl.free()
    return rate


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=100, help="pairs per timed block")
    ap.add_argument("--blocks", type=int, default=5, help="interleaved blocks per mode to take the median of")
    ap.add_argument("--repeats", type=int, default=3, help="world builds to take the median of")
    ap.add_argument("--no-texture-synthesis", action="store_true", help="skip timing the uncached texture build")
    ap.add_argument("--texture-filter", choices=("trilinear", "bilinear"), default="trilinear")
    args = ap.parse_args(argv)
    world, cam = RenderWorldConfig(texture_filter=args.texture_filter), CameraConfig()
    tcfg = TerrainConfig()
    terrain = Terrain(tcfg)
    lp = os.environ.get("LP_NUM_THREADS", "unset")
    print(
        f"GL backend {configure_backend()} (LP_NUM_THREADS={lp}), {cam.width_px}x{cam.height_px} stereo, "
        f"{args.frames} pairs each, texture filter {world.texture_filter}, load avg {os.getloadavg()[0]:.1f}"
    )
    if not args.no_texture_synthesis:
        t0 = time.perf_counter()
        _generate(world, tcfg.size_m)
        print(f"texture synthesis ({world.texture_px}^2, uncached, once): {time.perf_counter() - t0:.1f} s")
    StereoRenderer(world, cam, terrain, seed=1).close()  # fills the texture cache
    builds = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        StereoRenderer(world, cam, terrain, seed=1).close()
        builds.append(time.perf_counter() - t0)
    print(f"world build + GL upload (texture cached): median {statistics.median(builds):.2f} s of {args.repeats}")
    base = trivial_pairs_per_s(cam, args.frames)
    print(f"trivial scene: {base:.0f} pairs/s")
    rss0 = _rss_mb()
    with StereoRenderer(world, cam, terrain, seed=1) as r:
        rss = _rss_mb()
        for agl in (10.0, 150.0):
            times, p, R = path(terrain, agl, args.frames * args.blocks, cam.rate_hz)
            r.render(times[0], p[0], R[0])
            rates: dict[str, list[float]] = {"frame by frame": [], "pipelined": []}
            cpu_ms: dict[str, list[float]] = {k: [] for k in rates}
            for b in range(args.blocks):
                blk = slice(b * args.frames, (b + 1) * args.frames)
                for mode in rates:
                    t0, c0 = time.perf_counter(), time.process_time()
                    if mode == "pipelined":
                        frames = list(r.render_frames(times[blk], p[blk], R[blk]))
                    else:
                        frames = [r.render(t, pi, Ri) for t, pi, Ri in zip(times[blk], p[blk], R[blk], strict=True)]
                    rates[mode].append(args.frames / (time.perf_counter() - t0))
                    cpu_ms[mode].append((time.process_time() - c0) / args.frames * 1e3)
            for mode in rates:
                rate = statistics.median(rates[mode])
                print(
                    f"single process, {agl:5.0f} m AGL, {mode:>14s}: {rate:5.1f} pairs/s (x{rate / base:.2f} of "
                    f"trivial), {statistics.median(cpu_ms[mode]):.1f} CPU-ms/pair"
                )
            lod = r.world.terrain
            levels = [lod.levels_for(pi, cam.fx_px, world.terrain_lod_error_px) for pi in p[:: args.frames // 4 or 1]]
            hist = np.bincount(np.concatenate(levels), minlength=world.terrain_lod_levels) / len(levels)
            print(f"  terrain tiles per level of detail (every 1st, 2nd, 4th, ... sample): {np.round(hist, 1)}")
            noisy = np.mean([len(cv2.imencode(".png", f.left, PNG_PARAMS)[1]) for f in frames[::10]])
            clean = [np.hstack(r.render_clean(pi, Ri)) for pi, Ri in zip(p[::10], R[::10], strict=True)]
            print(f"  dataset PNG {noisy / 1e3:.0f} kB/image = {2 * noisy * 7200 / 1e9:.1f} GB per 720 s at 10 Hz")
            for fmt, (kb, write_ms, read_ms) in cache_costs(clean).items():
                print(
                    f"  clean cache as {fmt}: {kb:.0f} kB/pair = {kb * 7200 / 1e6:.1f} GB per 720 s; "
                    f"write {write_ms:.2f}, read {read_ms:.2f} CPU-ms/pair"
                )
    print(f"RSS: {rss:.0f} MB with one renderer ({rss - rss0:.0f} MB for the renderer)")
    for agl in (10.0, 150.0):
        times, p, R = path(terrain, agl, args.frames * args.blocks + 1, cam.rate_hz)
        gen = stream_frames(world, cam, tcfg, 1, times, p, R, queue_size=8)
        t_start = time.perf_counter()
        next(gen)
        t0 = time.perf_counter()
        n = sum(1 for _ in gen)
        rate = n / (time.perf_counter() - t0)
        print(f"worker process, {agl:5.0f} m AGL: {rate:5.1f} pairs/s steady (start-up {t0 - t_start:.1f} s)")
    worker_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    print(f"worker peak RSS: {worker_mb:.0f} MB")


if __name__ == "__main__":
    main()
