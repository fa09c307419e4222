"""``python -m scenarios.disparity_bench``: sub-pixel disparity bias and precision of the VO's stereo matcher on
rendered MuJoCo frames, against the renderer's depth (issue 11, Sec. 3; paper Sec. 3.1, Eq. 1).

Frames are rendered at random level poses ``altitude`` metres above the ground under the camera (the default
render world and camera of every scenario). Features and their disparities come from the calls the VO makes for a
keyframe's new features (``estimator.vo.odometry.detect_new_features`` and ``match_new_features``: the
``VoConfig`` grid, a search over [-1, max_disparity_px]). The truth is d = f_x B / z at the left feature, z
the left camera's depth buffer
(along the optical axis, one value per pixel centre in the OpenCV convention of ``make_calibration``) with the
disparity bilinearly interpolated at the feature (1/z is affine in the image over a plane). A feature is left out
where its patch and margin see the sky, a depth discontinuity (the disparity is not a plane there to
``PLANE_TOL_PX``) or a point the right camera does not see (its depth there disagrees).

Prints, per altitude and sub-pixel mode, the median error (bias), robust sigma (1.4826 MAD) and count per bin of
true disparity, and per bin of its fractional part (where a pull toward whole pixels shows). It lives in
``scenarios`` because it wires the simulator's renderer to the estimator's matcher (DESIGN.md, Sec. 1).
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import sys
from dataclasses import dataclass

import numpy as np

from estimator.vo import VoConfig
from estimator.vo.odometry import detect_new_features, match_new_features
from estimator.vo.stereo_matching import SUBPIXEL
from measurements.so3 import R_from_euler_zyx

R_ENU_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
PLANE_TOL_PX = 0.01  # largest residual of the disparity to its plane over a feature's window
WINDOW_MARGIN_PX = 2  # around the matcher's patch
OCCLUSION_TOL = 0.01  # relative depth disagreement of the right camera at the matched point
NEAR_EDGES_PX = [2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 32.0, 64.0]
BIN_EDGES_PX = np.concatenate([np.round(np.arange(0.1, 2.0, 0.1), 1), NEAR_EDGES_PX])
FRACTION_EDGES = np.round(np.arange(0.0, 1.01, 0.1), 1)
TICKS_PX = (0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0)
FAR_RANGE_PX = (0.1, 2.0)  # the long-range disparities of issue 11, Sec. 3


@dataclass(frozen=True)
class Samples:
    """Every feature's true disparity (N,) and each mode's error (N,), measured minus true (NaN: no match)."""

    true_px: np.ndarray
    error_px: dict[str, np.ndarray]


@dataclass(frozen=True)
class BinStats:
    lo_px: float
    hi_px: float
    n: int
    median_px: float
    robust_sigma_px: float


def level_poses(terrain, altitude_m: float, n: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """``n`` level IMU poses (p_w, R_wb) at random places and headings, ``altitude_m`` above the ground below."""
    rng = np.random.default_rng(seed)
    half = 0.35 * terrain.config.size_m
    poses = []
    for _ in range(n):
        x, y = rng.uniform(-half, half, 2)
        R_wb = R_ENU_NED @ R_from_euler_zyx(0.0, 0.0, rng.uniform(0.0, 2.0 * np.pi))
        poses.append((np.array([x, y, float(terrain.height_m(x, y)) + altitude_m]), R_wb))
    return poses


def true_disparity(
    z_left: np.ndarray, z_right: np.ndarray, uv: np.ndarray, fb_px_m: float, half_window_px: int
) -> np.ndarray:
    """(N,) f_x B / z bilinearly interpolated at the left pixels ``uv`` (N, 2); NaN where it is ill-defined.

    Ill-defined: the window of half-width ``half_window_px`` leaves the image, sees the sky, is not a plane in
    disparity to ``PLANE_TOL_PX`` (a depth discontinuity), or the right camera sees another depth at u - d.
    """
    h, w = z_left.shape
    disp = fb_px_m / z_left  # 0 where the sky (inf) is
    out = np.full(len(uv), np.nan)
    k = half_window_px
    u0, v0 = np.floor(uv[:, 0]).astype(int), np.floor(uv[:, 1]).astype(int)
    inside = (u0 >= k) & (u0 + 1 < w - k) & (v0 >= k) & (v0 + 1 < h - k)
    dv, du = np.mgrid[-k : k + 2, -k : k + 2]
    A = np.column_stack([np.ones(du.size), du.ravel(), dv.ravel()])
    for i in np.flatnonzero(inside):
        win = disp[v0[i] + dv, u0[i] + du].ravel()
        if not np.all(np.isfinite(z_left[v0[i] + dv, u0[i] + du])):
            continue
        coef = np.linalg.lstsq(A, win, rcond=None)[0]
        if np.max(np.abs(win - A @ coef)) > PLANE_TOL_PX:
            continue
        a, b = uv[i, 0] - u0[i], uv[i, 1] - v0[i]
        q = disp[v0[i] : v0[i] + 2, u0[i] : u0[i] + 2]
        d = (1 - b) * ((1 - a) * q[0, 0] + a * q[0, 1]) + b * ((1 - a) * q[1, 0] + a * q[1, 1])
        ur, vr = round(uv[i, 0] - d), round(uv[i, 1])
        if not 0 <= ur < w or abs(z_right[vr, ur] * d / fb_px_m - 1.0) > OCCLUSION_TOL:
            continue
        out[i] = d
    return out


def _block_depth(z: np.ndarray, n: int) -> np.ndarray:
    h, w = z.shape[0] // n, z.shape[1] // n
    blocks = z.reshape(h, n, w, n)
    with np.errstate(divide="ignore"):
        return np.where(np.isinf(blocks).any(axis=(1, 3)), np.inf, 1.0 / (1.0 / blocks).mean(axis=(1, 3)))


def render_pair(renderer, p_w: np.ndarray, R_wb: np.ndarray, supersample: int, t_s: float | None):
    """(left, right) uint8 images and (left, right) depth maps at the base resolution of a renderer whose camera
    is ``supersample`` times finer: each image pixel the mean of supersample x supersample rendered ones (a
    sensor pixel's area), each depth the harmonic mean (the mean disparity, exact over a plane; inf if any is).
    Noise (``renderer.expose`` at ``t_s``) is added at the base resolution; ``t_s`` None: the clean images."""
    clean = renderer.render_clean(p_w, R_wb)
    z = renderer.depth(p_w, R_wb)
    if supersample > 1:
        n = supersample
        h, w = clean[0].shape[0] // n, clean[0].shape[1] // n
        clean = [img.reshape(h, n, w, n).astype(np.float32).mean(axis=(1, 3)) for img in clean]
        z = [_block_depth(zz, n) for zz in z]
    if t_s is None:
        images = [np.clip(np.rint(img), 0, 255).astype(np.uint8) for img in clean]
    else:
        frame = renderer.expose(t_s, *clean)
        images = [frame.left, frame.right]
    return images[0], images[1], z[0], z[1]


def measure(
    renderer,
    poses: list[tuple[np.ndarray, np.ndarray]],
    config: VoConfig,
    modes: tuple[str, ...],
    clean: bool = False,
    supersample: int = 1,
) -> Samples:
    """Features and matches as the VO finds them at a keyframe, on each pose's frame (noisy, or ``clean``), from a
    renderer whose camera is ``supersample`` times the sensor's (see :func:`render_pair`)."""
    c, calib = config, renderer.calib
    fb = calib.fx_px * calib.baseline_m / supersample
    half_window = c.stereo_patch_radius_px + WINDOW_MARGIN_PX
    true, err = [], {m: [] for m in modes}
    for k, (p_w, R_wb) in enumerate(poses):
        left, right, z_left, z_right = render_pair(renderer, p_w, R_wb, supersample, None if clean else 0.1 * k)
        uv = detect_new_features(left, np.zeros((0, 2)), c)
        d_true = true_disparity(z_left, z_right, uv, fb, half_window)
        keep = np.isfinite(d_true)
        uv, d_true = uv[keep], d_true[keep]
        true.append(d_true)
        for m in modes:
            err[m].append(match_new_features(left, right, uv, c, m) - d_true)
    return Samples(np.concatenate(true), {m: np.concatenate(e) for m, e in err.items()})


def bin_stats(key: np.ndarray, error: np.ndarray, edges: np.ndarray, min_count: int = 1) -> list[BinStats]:
    """Median and robust sigma (1.4826 MAD) of the finite ``error`` per bin [lo, hi) of ``key``."""
    rows = []
    for lo, hi in itertools.pairwise(edges):
        e = error[(key >= lo) & (key < hi) & np.isfinite(error)]
        if len(e) < min_count:
            continue
        med = float(np.median(e)) if len(e) else np.nan
        rows.append(BinStats(float(lo), float(hi), len(e), med, 1.4826 * float(np.median(np.abs(e - med)))))
    return rows


def fraction_stats(s: Samples, mode: str) -> list[BinStats]:
    """Bias per fractional part of the true disparity over ``FAR_RANGE_PX``: a pull toward whole pixels is
    negative just above an integer and positive just below."""
    far = (s.true_px >= FAR_RANGE_PX[0]) & (s.true_px < FAR_RANGE_PX[1])
    return bin_stats(np.mod(s.true_px[far], 1.0), s.error_px[mode][far], FRACTION_EDGES)


def _table(title: str, rows: list[BinStats]) -> str:
    lines = [title, f"  {'bin px':>13} {'n':>6} {'bias px':>9} {'sigma px':>9}"]
    lines += [f"  [{r.lo_px:5.2f},{r.hi_px:5.2f}) {r.n:6d} {r.median_px:+9.4f} {r.robust_sigma_px:9.4f}" for r in rows]
    return "\n".join(lines)


def report(altitude_m: float, s: Samples) -> str:
    out = []
    for mode, e in s.error_px.items():
        found = np.isfinite(e)
        far = found & (s.true_px >= FAR_RANGE_PX[0]) & (s.true_px < FAR_RANGE_PX[1])
        all_rows = bin_stats(s.true_px, e, np.array([0.0, np.inf]))
        far_rows = bin_stats(s.true_px[far], e[far], np.array(FAR_RANGE_PX))
        head = f"{altitude_m:g} m, {mode}: {found.sum()} of {len(e)} features matched"
        for name, rows in (("overall", all_rows), ("0.1-2 px", far_rows)):
            if rows:
                head += f"; {name} bias {rows[0].median_px:+.4f} px, sigma {rows[0].robust_sigma_px:.4f} px"
        out.append(_table(head + "\n per true disparity:", bin_stats(s.true_px, e, BIN_EDGES_PX)))
        out.append(_table(" per fractional part of the true disparity (0.1-2 px):", fraction_stats(s, mode)))
    return "\n".join(out)


def write_png(path: str, results: dict[float, Samples]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    from measurements.io import atomic_open

    fig, axes = plt.subplots(2, len(results), figsize=(6 * len(results), 7), squeeze=False)
    for j, (alt, s) in enumerate(results.items()):
        for mode, e in s.error_px.items():
            rows = bin_stats(s.true_px, e, BIN_EDGES_PX, min_count=10)
            x = [0.5 * (r.lo_px + r.hi_px) for r in rows]
            se = [1.2533 * r.robust_sigma_px / np.sqrt(r.n) for r in rows]
            axes[0, j].errorbar(x, [r.median_px for r in rows], yerr=se, marker="o", capsize=2, label=mode)
            axes[1, j].plot(x, [r.robust_sigma_px for r in rows], marker="o", label=mode)
        axes[0, j].axhspan(-0.005, 0.005, color="0.85")
        axes[0, j].set(xscale="log", title=f"{alt:g} m above ground", ylabel="median error (px)")
        axes[1, j].set(xscale="log", xlabel="true disparity (px)", ylabel="robust sigma (px)")
        for ax in axes[:, j]:
            ax.set_xticks(TICKS_PX, [f"{t:g}" for t in TICKS_PX])
            ax.xaxis.set_minor_formatter(NullFormatter())
        axes[0, j].legend()
    fig.tight_layout()
    with atomic_open(path, "wb") as f:
        fig.savefig(f, format="png", dpi=100)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m scenarios.disparity_bench", description=__doc__.split("\n")[0])
    p.add_argument("--altitudes", type=float, nargs="+", default=[10.0, 40.0, 150.0], help="metres above ground")
    p.add_argument("--frames", type=int, default=40, help="frames per altitude")
    p.add_argument("--seed", type=int, default=1, help="poses (the image noise seed is the renderer's, 7)")
    p.add_argument("--modes", nargs="+", default=sorted(SUBPIXEL), choices=sorted(SUBPIXEL))
    p.add_argument("--clean", action="store_true", help="noise-free images (the matcher's systematic error)")
    p.add_argument(
        "--supersample", type=int, default=1, help="render N times finer and average N x N pixels (a pixel's area)"
    )
    p.add_argument("--png", default="", help="write the bias and sigma plot here")
    args = p.parse_args(argv)
    if args.frames < 1 or args.supersample < 1 or any(a <= 0 for a in args.altitudes):
        print("error: --frames and --supersample must be >= 1 and --altitudes > 0 m", file=sys.stderr)
        return 2
    from sim_world.render import CameraConfig, GLUnavailableError, RenderWorldConfig, StereoRenderer
    from sim_world.terrain import Terrain

    terrain = Terrain()
    cam, n = CameraConfig(), args.supersample
    cam = dataclasses.replace(cam, width_px=n * cam.width_px, height_px=n * cam.height_px, fx_px=n * cam.fx_px)
    try:
        renderer = StereoRenderer(RenderWorldConfig(), cam, terrain, seed=7)
    except GLUnavailableError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    results = {}
    with renderer:
        for alt in args.altitudes:
            poses = level_poses(terrain, alt, args.frames, args.seed)
            results[alt] = measure(renderer, poses, VoConfig(), tuple(args.modes), args.clean, n)
            print(report(alt, results[alt]), flush=True)
    if args.png:
        write_png(args.png, results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
