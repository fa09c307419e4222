"""``python -m estimator.vo.bench [DIR]``: VO frames/s on one core, with a per-stage breakdown; ``--drift``:
VO-only drift (% of distance) of both configurations on the synthetic sequences.

Without DIR the frames are synthetic (``estimator.vo.synthetic``) at 10 m and 150 m; with DIR they are read
from an EuRoC dataset folder (``DIR/mav0/cam0/data/*.png``, ``cam1``, ``cam0/sensor.yaml``).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import cv2
import numpy as np

from estimator.vo.config import VoConfig
from estimator.vo.odometry import STAGES, LongRangeStereoVO
from estimator.vo.synthetic import make_sequence
from estimator.vo.vo_only import run_vo_only
from measurements import StereoFrame
from measurements.euroc.frames import iter_frames


def time_frames(frames: list[StereoFrame], config: VoConfig) -> dict:
    """Per-frame wall time of ``process`` (no prior) and the VO's own stage breakdown."""
    vo = LongRangeStereoVO(config)
    dt = []
    for f in frames:
        t0 = time.perf_counter()
        vo.process(f, None)
        dt.append(time.perf_counter() - t0)
    dt_s = np.array(dt[1:])
    total = float(dt_s.sum() + dt[0])
    stages = {s: vo.timings_s.get(s, 0.0) / total for s in STAGES}
    stages["other"] = 1.0 - sum(stages.values())
    return {"median_ms": 1e3 * float(np.median(dt_s)), "p90_ms": 1e3 * float(np.percentile(dt_s, 90)),
            "hz_median": 1.0 / float(np.median(dt_s)), "stages": stages, "losses": vo.tracking_losses}  # fmt: skip


def drift(altitude_m: float, n_frames: int, config: VoConfig, seed: int = 3) -> dict:
    """Final position error of the chained VO-only trajectory, % of the distance flown (no prior)."""
    seq = make_sequence(altitude_m, n_frames, seed=seed)
    traj = run_vo_only(seq.frames, LongRangeStereoVO(config), seq.T_wc[0])
    dist = float(np.sum(np.linalg.norm(np.diff(seq.T_wc[:, :3, 3], axis=0), axis=1)))
    err = np.linalg.norm(traj.T_wc[:, :3, 3] - seq.T_wc[:, :3, 3], axis=1)
    return {"distance_m": dist, "final_pct": 100 * err[-1] / dist, "max_pct": 100 * err.max() / dist,
            "invalid_frames": int((~traj.valid).sum())}  # fmt: skip


def _print_timing(label: str, r: dict) -> None:
    parts = ", ".join(f"{k} {100 * v:.0f}%" for k, v in r["stages"].items())
    print(f"{label}: median {r['median_ms']:.1f} ms/frame ({r['hz_median']:.1f} Hz), p90 {r['p90_ms']:.1f} ms; {parts}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m estimator.vo.bench", description=__doc__)
    ap.add_argument("dataset", nargs="?", type=Path, help="EuRoC dataset folder with rendered images")
    ap.add_argument("--frames", type=int, default=100, help="frames to time (default 100)")
    ap.add_argument("--static", action="store_true", help="time the static-baseline configuration")
    ap.add_argument("--drift", action="store_true", help="VO-only drift of both configurations, synthetic")
    args = ap.parse_args(argv)
    if args.frames < 2:
        ap.error(f"--frames must be at least 2, got {args.frames}")
    cv2.setNumThreads(1)
    config = VoConfig(long_range=not args.static)
    if args.drift:
        for alt in (10.0, 150.0):
            for cfg in (VoConfig(), VoConfig(long_range=False)):
                r = drift(alt, args.frames, cfg)
                name = "long_range" if cfg.long_range else "static"
                print(f"drift {alt:.0f} m {name}: {r['final_pct']:.2f}% final, {r['max_pct']:.2f}% max of "
                      f"{r['distance_m']:.0f} m ({r['invalid_frames']} frames without VO)")  # fmt: skip
        return 0
    if args.dataset is not None:
        try:
            frames = list(iter_frames(args.dataset, args.frames))
        except (FileNotFoundError, ValueError) as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        _print_timing(str(args.dataset), time_frames(frames, config))
        return 0
    for alt in (10.0, 150.0):
        _print_timing(f"synthetic {alt:.0f} m", time_frames(make_sequence(alt, args.frames, seed=4).frames, config))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
