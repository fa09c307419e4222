"""``python -m scenarios.vo_statistics NAME [--seed N] [--variant V] [--save DIR | --poses DIR]``: the error
statistics of a relative-pose stream against the truth, the numbers behind the ``long_range_stereo_measured``
ideal-VO preset (``sim_world/sensors/presets/ideal_vo.yaml``, variant ``ekf_ideal_vo_drift``).

With ``--variant ekf`` (the default) the long-range stereo VO runs inside the EKF over the scenario's rendered
frames, as in a scenario run; with an ideal-VO variant (``ekf_ideal_vo``, ``ekf_ideal_vo_drift``) the dataset's
stream that its row names is measured (a check that the model gives what its preset says). Each relative pose
T_c0c1 from t0 to t1 (left camera) is split as the drift model writes it (``sim_world.sensors.ideal_vo``):
scale error s = u . (p - p_true) / |p_true| along the true direction u, rotation error log(R_true^T R) per
second of span, and the stated per-frame sigmas. Printed: the stated translation sigma as floor + slope x
height above take-off; per height band, the stated sigmas, the scale error of 10 s windows (% of distance)
and first-order Gauss-Markov fits (sigma, correlation time) of the window means of the scale error and of the
rotation drift rate, their white (per-pose) part removed; and the windowed NEES of the accumulated relative
pose over 1, 10, 100 and 300 consecutive frames against its composed stated covariance (issue 11 Sec. 2).
"""

from __future__ import annotations

import argparse
import itertools
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from measurements import RelativePose, so3
from measurements.euroc.dataset import Dataset

HEIGHT_BANDS_M = ((0.0, 40.0), (40.0, 90.0), (90.0, 1e4))
SAVED_FOLDER = "vo0"  # --save / --poses: the poses under <dir>/mav0/vo0/
MIN_STEP_M = 0.3  # relative poses shorter than this (hover) carry no scale information


@dataclass(frozen=True)
class PoseErrors:
    """Per relative pose: time (t1), height of the camera above take-off, true step, the errors and the
    stated sigmas (translation along u and across it, rotation: root-mean of the diagonal)."""

    t_s: np.ndarray
    height_m: np.ndarray
    step_m: np.ndarray
    span_s: np.ndarray
    scale: np.ndarray  # u . (p - p_true) / |p_true|
    rot_err_rad: np.ndarray  # (n, 3) log(R_true^T R)
    sigma_along_m: np.ndarray
    sigma_cross_m: np.ndarray
    sigma_rot_rad: np.ndarray


def true_camera_poses(ds: Dataset, T_bc: np.ndarray, t_s: np.ndarray) -> np.ndarray:
    """(n, 4, 4) true left-camera poses in the world frame at ``t_s`` (interpolated in the ground truth)."""
    from sim_world.render.poses import poses_at

    p_wb, R_wb, _, _ = poses_at(ds.ground_truth, t_s)
    T = np.tile(np.eye(4), (len(t_s), 1, 1))
    T[:, :3, :3] = R_wb @ T_bc[:3, :3]
    T[:, :3, 3] = p_wb + R_wb @ T_bc[:3, 3]
    return T


def true_relative_poses(ds: Dataset, T_bc: np.ndarray, poses: list[RelativePose]) -> tuple[np.ndarray, np.ndarray]:
    """(T_c0c1 (n, 4, 4), T_wc1 (n, 4, 4)): the true relative left-camera pose of each of ``poses`` and the true
    camera pose at its end, from the dataset's ground truth (camera ``T_bc`` in the body)."""
    T0 = true_camera_poses(ds, T_bc, np.array([p.t_from_s for p in poses]))
    T1 = true_camera_poses(ds, T_bc, np.array([p.t_to_s for p in poses]))
    return np.linalg.inv(T0) @ T1, T1


def pose_errors(ds: Dataset, T_bc: np.ndarray, poses: list[RelativePose]) -> PoseErrors:
    """The errors of ``poses`` against the dataset's ground truth (camera ``T_bc`` in the body)."""
    t0 = np.array([p.t_from_s for p in poses])
    t1 = np.array([p.t_to_s for p in poses])
    T_rel, T1 = true_relative_poses(ds, T_bc, poses)
    p_true = T_rel[:, :3, 3]
    step = np.linalg.norm(p_true, axis=1)
    u = p_true / np.maximum(step, 1e-9)[:, None]
    p_meas = np.array([p.p_c0c1_m for p in poses])
    cov = np.array([p.cov for p in poses])
    var_along = np.einsum("ni,nij,nj->n", u, cov[:, :3, :3], u)
    var_cross = (np.trace(cov[:, :3, :3], axis1=1, axis2=2) - var_along) / 2.0
    rot = np.array([so3.log(Tr[:3, :3].T @ p.R_c0c1) for Tr, p in zip(T_rel, poses, strict=True)])
    return PoseErrors(
        t_s=t1,
        height_m=T1[:, 2, 3],
        step_m=step,
        span_s=t1 - t0,
        scale=np.einsum("ni,ni->n", u, p_meas - p_true) / np.maximum(step, 1e-9),
        rot_err_rad=rot,
        sigma_along_m=np.sqrt(var_along),
        sigma_cross_m=np.sqrt(np.maximum(var_cross, 0.0)),
        sigma_rot_rad=np.sqrt(np.trace(cov[:, 3:, 3:], axis1=1, axis2=2) / 3.0),
    )


@dataclass(frozen=True)
class WindowMeans:
    """Per window of consecutive relative poses: mean height, scale error (along-track error over distance),
    mean rotation error rate (n, 3) [rad/s], and the white (per-pose) parts of both, estimated from the
    scatter inside the window."""

    t_s: np.ndarray
    height_m: np.ndarray
    scale: np.ndarray
    rate_rad_s: np.ndarray
    scale_white_var: np.ndarray
    rate_white_var: np.ndarray  # (n, 3)


def window_means(e: PoseErrors, window_s: float, min_poses: int = 20) -> WindowMeans:
    """The errors of ``e`` averaged over consecutive windows of ``window_s`` (those with ``min_poses`` or more)."""
    edges = np.arange(e.t_s[0], e.t_s[-1] + window_s, window_s)
    idx = np.searchsorted(edges, e.t_s, side="right") - 1
    rows = []
    for k in range(len(edges) - 1):
        m = idx == k
        if m.sum() < min_poses:
            continue
        step, rate = e.step_m[m], e.rot_err_rad[m] / e.span_s[m, None]
        s_w = float(np.sum(e.scale[m] * step) / step.sum())
        white_s = float(np.sum((step * (e.scale[m] - s_w)) ** 2) / step.sum() ** 2)
        rows.append((edges[k] + window_s / 2, e.height_m[m].mean(), s_w, rate.mean(0), white_s,
                     rate.var(0) / m.sum()))  # fmt: skip
    cols = list(zip(*rows, strict=True)) if rows else [[]] * 6
    return WindowMeans(*(np.array(c, dtype=float) for c in cols))


def window_mean_moments(tau_s: float, window_s: float) -> tuple[float, float]:
    """(variance factor, adjacent correlation) of the means over consecutive windows of a unit-variance
    Gauss-Markov process of correlation time ``tau_s``: Var = 2 r (1 - r (1 - a)), Cov = r^2 (1 - a)^2 with
    r = tau / window, a = exp(-window / tau) (the double integral of exp(-|t - s| / tau) over the windows)."""
    r, a = tau_s / window_s, np.exp(-window_s / tau_s)
    var = 2.0 * r * (1.0 - r * (1.0 - a))
    return var, r * r * (1.0 - a) ** 2 / var


def gauss_markov_fit(x: np.ndarray, white_var: np.ndarray, t_s: np.ndarray, window_s: float) -> tuple[float, float]:
    """(sigma, tau_s) of a zero-mean first-order Gauss-Markov process seen through window means ``x`` (n,) or
    (n, d): the correlation of adjacent windows gives tau (``window_mean_moments``, solved by bisection in log
    tau), the mean square less the white part, divided by the window's variance factor, gives sigma^2."""
    x, white_var = x.reshape(len(x), -1), white_var.reshape(len(x), -1)
    var = float(np.mean(x**2) - np.mean(white_var))
    adjacent = np.isclose(np.diff(t_s), window_s)
    if var <= 0 or adjacent.sum() < 2:
        return max(var, 0.0) ** 0.5, float("nan")
    rho = float(np.mean(x[:-1][adjacent] * x[1:][adjacent]) / var)
    if not 0.0 < rho < 1.0:
        return var**0.5, float("inf") if rho >= 1.0 else 0.0
    lo, hi = np.log(1e-3 * window_s), np.log(1e4 * window_s)  # rho rises with tau from 0 to 1
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if window_mean_moments(np.exp(mid), window_s)[1] < rho else (lo, mid)
    tau = float(np.exp(0.5 * (lo + hi)))
    return (var / window_mean_moments(tau, window_s)[0]) ** 0.5, tau


def stated_sigma_fit(e: PoseErrors) -> tuple[float, float, float]:
    """(floor_m, per_height, rotation_rad): the stated translation sigma (root-mean of along and across) as
    floor + per_height * h, least squares over the medians of 10 m height bins; the median stated rotation."""
    sig = np.sqrt((e.sigma_along_m**2 + 2 * e.sigma_cross_m**2) / 3)
    bins = np.floor(e.height_m / 10.0)
    h, med = zip(*[(np.median(e.height_m[bins == b]), np.median(sig[bins == b]))
                   for b in np.unique(bins) if np.sum(bins == b) >= 20], strict=True)  # fmt: skip
    per_height, floor = np.polyfit(h, med, 1) if len(h) > 1 else (0.0, med[0])
    return float(floor), float(per_height), float(np.median(e.sigma_rot_rad))


def band_summary(e: PoseErrors, window_s: float = 10.0) -> list[str]:
    """The stated-sigma fit, then per height band (at least 3 windows of moving poses): the stated sigmas, the
    scale error of its windows and the Gauss-Markov fits of the scale and rotation drift."""
    moving = e.step_m >= MIN_STEP_M
    e = PoseErrors(**{k: v[moving] for k, v in e.__dict__.items()})
    floor, per_h, rot = stated_sigma_fit(e)
    lines = [f"stated per-frame sigma: translation {100 * floor:.3f} cm + {1e4 * per_h:.2f} cm per 100 m of "
             f"height, rotation {1e3 * rot:.3f} mrad (median)"]  # fmt: skip
    w = window_means(e, window_s)
    for lo, hi in HEIGHT_BANDS_M:
        m = (w.height_m >= lo) & (w.height_m < hi)
        if m.sum() < 3:
            continue
        pm = (e.height_m >= lo) & (e.height_m < hi)
        sigma_s, tau_s = gauss_markov_fit(w.scale[m], w.scale_white_var[m], w.t_s[m], window_s)
        sigma_b, tau_b = gauss_markov_fit(w.rate_rad_s[m], w.rate_white_var[m], w.t_s[m], window_s)
        lines += [
            f"height {lo:.0f}-{min(hi, 9999):.0f} m: {pm.sum()} relative poses, {m.sum()} windows of {window_s:g} s, "
            f"median step {np.median(e.step_m[pm]):.2f} m",
            f"  stated sigma (median): along {100 * np.median(e.sigma_along_m[pm]):.2f} cm, across "
            f"{100 * np.median(e.sigma_cross_m[pm]):.2f} cm, rotation {1e3 * np.median(e.sigma_rot_rad[pm]):.3f} mrad",
            f"  window scale error: median {100 * np.median(w.scale[m]):+.2f} %, range {100 * w.scale[m].min():+.2f} "
            f"to {100 * w.scale[m].max():+.2f} % of distance",
            f"  scale drift (Gauss-Markov): sigma {100 * sigma_s:.2f} %, tau {tau_s:.0f} s",
            f"  rotation drift rate (Gauss-Markov, per axis): sigma {1e3 * sigma_b:.3f} mrad/s, tau {tau_b:.0f} s",
        ]  # fmt: skip
    return lines


WINDOW_FRAMES = (1, 10, 100, 300)  # issue 11 Sec. 2: windowed consistency from one frame to about 30 s


def compose_jacobians(T_a: np.ndarray, T_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(J_a, J_b): the first-order change of T_a T_b (translation, right rotation error, as ``RelativePose.cov``)
    with the errors of T_a and T_b: p = p_a + R_a p_b gives d_p = d_p_a - R_a [p_b]x d_th_a + R_a d_p_b, and
    R_a Exp(d_th_a) R_b Exp(d_th_b) = R_a R_b Exp(R_b^T d_th_a + d_th_b)."""
    R_a, R_b, p_b = T_a[:3, :3], T_b[:3, :3], T_b[:3, 3]
    J_a, J_b = np.eye(6), np.eye(6)
    J_a[:3, 3:] = -R_a @ so3.skew(p_b)
    J_a[3:, 3:] = R_b.T
    J_b[:3, :3] = R_a
    return J_a, J_b


@dataclass(frozen=True)
class WindowNees:
    """The mean NEES over ``count`` non-overlapping windows of ``frames`` chained relative poses: the accumulated
    pose against the truth, under the covariance the stream states, propagated as if the poses were independent
    (what a per-frame fusion assumes); translation and rotation have 3 degrees of freedom each."""

    frames: int
    count: int
    translation: float
    rotation: float
    band: tuple[float, float]  # 95 % band of the mean of `count` chi-square(3) values


def _as_matrix(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def windowed_nees(
    T_true: np.ndarray, poses: list[RelativePose], frames: tuple[int, ...] = WINDOW_FRAMES
) -> list[WindowNees]:
    """Windowed consistency of ``poses`` whose true relative poses are ``T_true`` (n, 4, 4): per window length
    in ``frames``, the poses are cut into chains (each starting where the previous one ended) and each chain
    into windows of that many poses. Window lengths with no complete window are left out."""
    from scipy.stats import chi2

    breaks = [0] + [k for k in range(1, len(poses)) if poses[k].t_from_s != poses[k - 1].t_to_s] + [len(poses)]
    out = []
    for n in frames:
        nees = []
        for a, b in itertools.pairwise(breaks):
            for start in range(a, b - n + 1, n):
                T_m, T_t, C = np.eye(4), np.eye(4), np.zeros((6, 6))
                for k in range(start, start + n):
                    T_k = _as_matrix(poses[k].R_c0c1, poses[k].p_c0c1_m)
                    J_a, J_b = compose_jacobians(T_m, T_k)
                    C = J_a @ C @ J_a.T + J_b @ poses[k].cov @ J_b.T
                    T_m, T_t = T_m @ T_k, T_t @ T_true[k]
                e_p, e_r = T_m[:3, 3] - T_t[:3, 3], so3.log(T_t[:3, :3].T @ T_m[:3, :3])
                nees.append((e_p @ np.linalg.solve(C[:3, :3], e_p), e_r @ np.linalg.solve(C[3:, 3:], e_r)))
        if nees:
            lo, hi = chi2.ppf([0.025, 0.975], 3 * len(nees)) / len(nees)
            mean_p, mean_r = np.mean(nees, axis=0)
            out.append(WindowNees(n, len(nees), float(mean_p), float(mean_r), (float(lo), float(hi))))
    return out


def nees_summary(rows: list[WindowNees]) -> list[str]:
    """One line per window length of ``windowed_nees``."""
    lines = ["windowed NEES of the accumulated relative pose (consistent: 3, 3 degrees of freedom each):"]
    for w in rows:
        lines.append(f"  {w.frames:4d} frames: {w.count} windows, translation {w.translation:.2f}, rotation "
                     f"{w.rotation:.2f}, 95 % band [{w.band[0]:.2f}, {w.band[1]:.2f}]")  # fmt: skip
    return lines


PROG = "python -m scenarios.vo_statistics"


def main(argv: list[str] | None = None) -> int:
    from measurements.cli import guarded

    return guarded(lambda: _main(argv), PROG)


def _main(argv: list[str] | None) -> int:
    from measurements.cli import EXIT_GATE_FAILED, EXIT_OK, EXIT_USAGE
    from measurements.config import ConfigError
    from measurements.euroc.dataset import DatasetError, read_dataset, read_relative_poses, write_relative_poses
    from measurements.variants import KINDS
    from scenarios.runner import configure_estimator
    from scenarios.spec import load_scenario
    from scenarios.variants import ideal_vo_dataset, run_ekf_variant
    from sim_world.export import ensure_dataset, frame_stream_from_truth

    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", help="a name from scenarios/ or a scenario file")
    ap.add_argument("--seed", type=int, default=None, help="override the scenario's seed")
    ap.add_argument("--variant", default="ekf", help="ekf (the real VO, default) or an ideal-VO variant")
    ap.add_argument("--save", type=Path, help="also write the relative poses to SAVE/mav0/vo0/ (dataset columns)")
    ap.add_argument("--poses", type=Path, help="measure the relative poses saved in POSES/mav0/vo0/ instead")
    args = ap.parse_args(argv)
    kind = KINDS.get(args.variant)
    if kind is None or not kind.is_ekf or not (kind.ideal_vo or kind.frames):
        allowed = [n for n, k in KINDS.items() if k.is_ekf and (k.ideal_vo or k.frames)]
        print(f"error: --variant {args.variant!r}: allowed: {', '.join(allowed)}", file=sys.stderr)
        return EXIT_USAGE
    try:
        scenario = load_scenario(args.scenario, seed=args.seed)
        poses_path = None if args.poses is None else args.poses / "mav0" / SAVED_FOLDER
        if poses_path is not None and not (poses_path / "data.csv").is_file():
            raise DatasetError(f"--poses: {poses_path / 'data.csv'}: missing")
    except (ConfigError, DatasetError) as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_USAGE
    root, _ = ensure_dataset(scenario.sim, progress=False)
    ds = read_dataset(root)
    cfg = configure_estimator(scenario, ds)
    if poses_path is not None:
        poses = read_relative_poses(poses_path, {})
    elif kind.ideal_vo:
        poses = ideal_vo_dataset(kind, ds).ideal_vo
    else:
        frames = frame_stream_from_truth(scenario.sim, ds.camera_times_s, ds.ground_truth)
        poses = run_ekf_variant(args.variant, ds, cfg, scenario.vo, frames).vo_outputs or []
    if len(poses) < 100:
        print(f"error: {len(poses)} relative poses: too few to measure", file=sys.stderr)
        return EXIT_GATE_FAILED
    if args.save is not None:
        source = f"{scenario.name} seed {scenario.sim.seed} {args.variant}"
        meta = {"sensor_type": "relative_pose", "frame": "left camera", "source": source}
        write_relative_poses(args.save, SAVED_FOLDER, poses, meta)
    print(f"{scenario.name} seed {scenario.sim.seed} {args.variant}: {len(poses)} relative poses")
    T_bc = np.asarray(cfg.vo.T_bc)
    print("\n".join(band_summary(pose_errors(ds, T_bc, poses))))
    print("\n".join(nees_summary(windowed_nees(true_relative_poses(ds, T_bc, poses)[0], poses))))
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
