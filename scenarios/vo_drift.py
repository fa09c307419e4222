"""``python -m scenarios.vo_drift NAME [--seed N] --from T0 --to T1 [--set KEY=VALUE]... [--modes]``: the VO alone on a
scenario's rendered frames over [T0, T1] s, and the along-track scale error of its translation per window (the
paper's Table 1 analogue for one stretch of flight, issue 11 Sec. 3).

The long-range stereo VO (the scenario's ``vo:`` block, with ``--set`` overrides of ``VoConfig`` keys) starts
from scratch at T0 and is handed the true relative camera pose as its prior, with 1 cm / 2 mrad of noise
(``estimator.vo.synthetic.noisy_prior``) and the camera's true height above the take-off (which, with the frame's
depth, picks the matcher model: ``VoConfig.long_range_max_depth_per_height``): what it reports then is its own
error, not an EKF's. Per window of ``--window`` s: the distance flown by the left camera and the error of the VO's
translation along the true one, in % of that distance (negative: the VO's translation is too short). Also printed:
the VO's stated along-track sigma per frame (median, % of the step). With ``--modes``, per band of true height: the
frames, those the VO tracks in long-range mode, and their depth quantile (the one Sec. 3.1's mode switch takes)
over the height, which ``VoConfig.long_range_max_depth_per_height`` tests.
"""

from __future__ import annotations

import argparse
import itertools
import sys
from dataclasses import asdict, replace

import numpy as np
import yaml

from estimator.vo.config import VoConfig
from estimator.vo.odometry import LongRangeStereoVO
from estimator.vo.synthetic import noisy_prior
from measurements.cli import EXIT_OK, EXIT_USAGE, guarded
from measurements.config import ConfigError, load
from measurements.euroc.dataset import read_dataset
from scenarios.runner import configure_estimator
from scenarios.spec import load_scenario
from scenarios.vo_statistics import pose_errors, true_camera_poses
from sim_world.export import ensure_dataset, frame_stream_from_truth

PROG = "python -m scenarios.vo_drift"
MODE_BANDS_M = (-1e4, 5.0, 15.0, 22.0, 30.0, 60.0, 1e4)  # --modes: bands of true height above the take-off [m]
PRIOR_SIGMA_M, PRIOR_SIGMA_RAD = 0.01, 0.002


def scale_windows(
    t_s: np.ndarray, step_m: np.ndarray, along_m: np.ndarray, window_s: float, t0_s: float
) -> list[tuple[float, float, float]]:
    """(window start s, distance m, along-track error % of distance) per window of measurements ending in it;
    ``step_m`` the true step length of each measurement, ``along_m`` the VO's translation projected on it."""
    rows = []
    for ta in np.arange(t0_s, float(t_s.max()) if len(t_s) else t0_s, window_s):
        s = (t_s > ta) & (t_s <= ta + window_s)
        dist = float(step_m[s].sum())
        if dist > 0:
            rows.append((float(ta), dist, 100.0 * (float(along_m[s].sum()) - dist) / dist))
    return rows


def run(name: str, seed: int | None, t0_s: float, t1_s: float, vo: VoConfig | None = None) -> dict[str, np.ndarray]:
    """Per VO measurement over [t0_s, t1_s]: end time, true step (m), VO translation along it (m), stated sigma
    along it (m) (``scenarios.vo_statistics.pose_errors`` against the dataset's truth); and per frame
    (``frame_*``): time, the camera's true height above the take-off (m), whether the VO was in long-range mode
    after it, and the depth quantile its mode switch took (m)."""
    sc = load_scenario(name, seed=seed)
    ds = read_dataset(ensure_dataset(sc.sim)[0])
    t = ds.camera_times_s[(ds.camera_times_s >= t0_s) & (ds.camera_times_s <= t1_s)]
    if len(t) < 2:
        raise ConfigError(f"--from/--to: [{t0_s}, {t1_s}] s holds {len(t)} camera frames; give a longer span")
    T_bc = np.asarray(configure_estimator(sc, ds).vo.T_bc)
    T_wc = true_camera_poses(ds, T_bc, t)
    # the camera's true height above where it stood at the first frame (the take-off), as the EKF's prior gives it
    height_m = T_wc[:, 2, 3] - true_camera_poses(ds, T_bc, ds.camera_times_s[:1])[0, 2, 3]
    odometry, rng = LongRangeStereoVO(vo or sc.vo), np.random.default_rng(0)
    index = {float(x): k for k, x in enumerate(t)}
    outputs, frames = [], []
    for k, frame in enumerate(frame_stream_from_truth(sc.sim, t, ds.ground_truth)):
        a = None if odometry.anchor_t_s is None else index[float(odometry.anchor_t_s)]
        T_ak = None if a is None else np.linalg.inv(T_wc[a]) @ T_wc[k]
        prior = None if T_ak is None else noisy_prior(T_ak, t[a], t[k], PRIOR_SIGMA_M, PRIOR_SIGMA_RAD, rng)
        if prior is not None:
            prior = replace(prior, height_m=float(height_m[k]))  # VoConfig.long_range_max_depth_per_height
        if (out := odometry.process(frame, prior)) is not None:
            outputs.append(out)
        frames.append((t[k], height_m[k], odometry.mode == "long_range", odometry.depth_quantile_m))
    e = pose_errors(ds, T_bc, outputs)
    moving = e.step_m > 1e-6
    f = np.array(frames, dtype=float).reshape(-1, 4)
    return {"t_s": e.t_s[moving], "step_m": e.step_m[moving], "along_m": (e.step_m * (1.0 + e.scale))[moving],
            "sigma_along_m": e.sigma_along_m[moving], "frame_t_s": f[:, 0], "frame_height_m": f[:, 1],
            "frame_long_range": f[:, 2] > 0, "frame_depth_q_m": f[:, 3]}  # fmt: skip


def mode_rows(r: dict[str, np.ndarray], bands_m: tuple[float, ...] = MODE_BANDS_M) -> list[tuple]:
    """Per band of true height [lo, hi) m holding long-range frames: (lo, hi, frames, long-range frames, depth
    quantile / height at its 5th, 50th and 95th percentiles, the depth quantile's median m): the figures that
    ``VoConfig.long_range_max_depth_per_height`` is set from (terrain: about 1-3; skyline: tens and more)."""
    h, lr, dq = r["frame_height_m"], r["frame_long_range"], r["frame_depth_q_m"]
    rows = []
    for lo, hi in itertools.pairwise(bands_m):
        band = (h >= lo) & (h < hi)
        s = band & lr & np.isfinite(dq)
        if s.any():
            q = dq[s] / np.maximum(h[s], 0.1)
            q5, q50, q95 = np.percentile(q, [5, 50, 95])
            rows.append((lo, hi, int(band.sum()), int(s.sum()), q5, q50, q95, float(np.median(dq[s]))))
    return rows


def _vo_config(base: VoConfig, settings: list[str]) -> VoConfig:
    over = {}
    for s in settings:
        key, sep, value = s.partition("=")
        if not sep:
            raise ConfigError(f"--set: expected KEY=VALUE, got {s!r}")
        over[key] = yaml.safe_load(value)
    return load(VoConfig, {**asdict(base), **over}, "vo")


def main(argv: list[str] | None = None) -> int:
    return guarded(lambda: _main(argv), PROG)


def _main(argv: list[str] | None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("scenario", help="scenario name (scenarios/<name>.yaml) or path to a scenario file")
    p.add_argument("--seed", type=int, help="override the scenario's seed")
    p.add_argument("--from", dest="t0", type=float, required=True, help="start of the span, s")
    p.add_argument("--to", dest="t1", type=float, required=True, help="end of the span, s")
    p.add_argument("--window", type=float, default=10.0, help="window length, s (default 10)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a VoConfig key; repeatable")
    p.add_argument("--modes", action="store_true", help="also: the long-range frames' depth per height, by height band")
    args = p.parse_args(argv)
    try:
        if not args.t1 > args.t0 or not args.window > 0:
            raise ConfigError("--from/--to/--window: need --to > --from and --window > 0")
        vo = _vo_config(load_scenario(args.scenario, seed=args.seed).vo, args.set)
        r = run(args.scenario, args.seed, args.t0, args.t1, vo)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_USAGE
    for ta, dist, pct in scale_windows(r["t_s"], r["step_m"], r["along_m"], args.window, args.t0):
        s = (r["t_s"] > ta) & (r["t_s"] <= ta + args.window)
        sig = 100.0 * float(np.median(r["sigma_along_m"][s] / r["step_m"][s]))
        print(f"{ta:7.1f} s  {dist:7.1f} m  along {pct:+6.2f} %  stated sigma/frame {sig:.2f} %")
    total = float(r["step_m"].sum())
    pct = 100.0 * (float(r["along_m"].sum()) - total) / total if total else float("nan")
    print(f"{args.t0:.0f}-{args.t1:.0f} s: {total:.0f} m, along {pct:+.2f} %, {len(r['t_s'])} measurements")
    if args.modes:
        print("height band      frames  long-range  depth quantile / height (5, 50, 95 %)  depth quantile, median")
        for lo, hi, n, n_lr, q5, q50, q95, dq in mode_rows(r):
            print(f"{lo:6.0f}-{hi:<6.0f} m  {n:6d}  {n_lr:10d}  {q5:9.1f} {q50:9.1f} {q95:9.1f}  {dq:14.0f} m")
    return EXIT_OK


if __name__ == "__main__":
    raise SystemExit(main())
