"""``python -m estimator.vo.bench [DIR]``: VO frames/s on one core, with a per-stage breakdown; ``--drift``:
VO-only drift (% of distance) of both configurations on the synthetic sequences; ``--prior-leak``: how much
of a 1 %-biased IMU prior comes out in the VO's answer (vision only against the Eq. 8 blend, the default);
``--windowed``: NEES of the accumulated relative pose over windows of 1-300 frames (consistent: 3 each; vision
only, the VO's own consistency).

Without DIR the frames are synthetic (``estimator.vo.synthetic``) at 10 m and 150 m; with DIR they are read
from an EuRoC dataset folder (``DIR/mav0/cam0/data/*.png``, ``cam1``, ``cam0/sensor.yaml``).
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np

from estimator.vo.config import VoConfig
from estimator.vo.odometry import STAGES, LongRangeStereoVO
from estimator.vo.synthetic import make_sequence, noisy_prior, relative_pose
from estimator.vo.vo_only import run_vo_only
from measurements import RelativePose, StereoFrame, so3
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
    traj = run_vo_only(seq.frames, LongRangeStereoVO(replace(config, relative_to="previous_frame")), seq.T_wc[0])
    dist = float(np.sum(np.linalg.norm(np.diff(seq.T_wc[:, :3, 3], axis=0), axis=1)))
    err = np.linalg.norm(traj.T_wc[:, :3, 3] - seq.T_wc[:, :3, 3], axis=1)
    return {"distance_m": dist, "final_pct": 100 * err[-1] / dist, "max_pct": 100 * err.max() / dist,
            "invalid_frames": int((~traj.valid).sum())}  # fmt: skip


def prior_leak(
    altitude_m: float, n_frames: int, config: VoConfig, bias: float = 0.01, sigma_m: float = 0.01, seed: int = 3
) -> dict:
    """Fraction of a prior's along-track scale error ``bias`` that the VO's translation takes on.

    The VO runs twice over one synthetic sequence, fed the true relative pose as its prior (stated sigma
    ``sigma_m`` per axis and 2 mrad; 1 cm is a GPS-aided EKF's velocity sigma over a 0.1 s frame), once
    exact and once with the translation scaled by 1 + bias; the leak is the mean along-track difference of
    the two answers over the prior's along-track error. Also the VO's own along-track scale error (exact
    prior) and the mean reported along-track sigma (biased run).
    """
    seq = make_sequence(altitude_m, n_frames, seed=seed)
    cov = np.diag([sigma_m**2] * 3 + [0.002**2] * 3)
    runs = []
    for scale in (1.0, 1.0 + bias):
        vo, outs = LongRangeStereoVO(replace(config, relative_to="previous_frame")), []  # an answer per frame
        for k, f in enumerate(seq.frames):
            T = relative_pose(seq.T_wc, k) if k else None
            prior = None if T is None else RelativePose(
                seq.frames[k - 1].t_s, f.t_s, T[:3, :3], scale * T[:3, 3], cov, mode="ideal"
            )  # fmt: skip
            outs.append(vo.process(f, prior))
        runs.append(outs)
    diff, err, sig, dist = [], [], [], []
    for k, (a, b) in enumerate(zip(*runs, strict=True)):
        if a is None or b is None:
            continue
        t = relative_pose(seq.T_wc, k)[:3, 3]
        u = t / np.linalg.norm(t)
        diff.append(u @ (b.p_c0c1_m - a.p_c0c1_m))
        err.append(u @ (a.p_c0c1_m - t))
        sig.append(np.sqrt(u @ b.cov[:3, :3] @ u))
        dist.append(np.linalg.norm(t))
    total = float(np.sum(dist))
    return {"leak": float(np.sum(diff)) / (bias * total), "scale_err_pct": 100 * float(np.sum(err)) / total,
            "sigma_along_m": float(np.mean(sig)), "frames": len(dist)}  # fmt: skip


def windowed_nees(
    altitude_m: float, n_frames: int, windows: tuple[int, ...], seed: int, config: VoConfig | None = None
) -> dict[int, tuple]:
    """Mean NEES (translation, rotation; 3 each if consistent) of the VO's relative poses chained over windows
    of at least w frames, against the covariance compounded to first order, on one synthetic sequence (prior:
    the truth from the VO's anchor, with 1 cm / 2 mrad noise). A window is a run of consecutive measurements
    (each starting where the last ended) from one measurement's start; windows start at every measurement for
    w = 1 and at every quarter window beyond. Returns {w: (nees_t, nees_r, number of windows, mean frames)}."""
    seq = make_sequence(altitude_m, n_frames, seed=seed)
    vo, rng = LongRangeStereoVO(config or VoConfig(prior_in_estimate=False)), np.random.default_rng(seed)
    index = {f.t_s: k for k, f in enumerate(seq.frames)}
    links: list[tuple[int, int, RelativePose]] = []  # (anchor frame, frame, measurement)
    for k, f in enumerate(seq.frames):
        a = index[vo.anchor_t_s] if vo.anchor_t_s is not None else None
        T_ak = None if a is None else np.linalg.inv(seq.T_wc[a]) @ seq.T_wc[k]
        out = vo.process(f, None if T_ak is None else noisy_prior(T_ak, seq.frames[a].t_s, f.t_s, 0.01, 0.002, rng))
        if out is not None:
            links.append((index[out.t_from_s], k, out))
    res = {}
    for w in (w for w in windows if w < n_frames):
        nees_t, nees_r, spans = [], [], []
        next_start = 0
        for i, (k0, _, _) in enumerate(links):
            if k0 < next_start:
                continue
            R, p, P, k = np.eye(3), np.zeros(3), np.zeros((6, 6)), k0
            for a, k1, o in links[i:]:
                if a != k:  # a tracking loss: the chain is broken
                    break
                F, G = np.eye(6), np.eye(6)  # (p, theta) error with R = R_hat exp(theta), as RelativePose.cov
                F[:3, 3:], F[3:, 3:], G[:3, :3] = -R @ so3.skew(o.p_c0c1_m), o.R_c0c1.T, R
                P = F @ P @ F.T + G @ o.cov @ G.T
                p, R, k = p + R @ o.p_c0c1_m, R @ o.R_c0c1, k1
                if k - k0 >= w:
                    break
            if k - k0 < w:
                continue
            T = np.linalg.inv(seq.T_wc[k0]) @ seq.T_wc[k]
            e_t, e_r = T[:3, 3] - p, so3.log(R.T @ T[:3, :3])
            nees_t.append(e_t @ np.linalg.solve(P[:3, :3], e_t))
            nees_r.append(e_r @ np.linalg.solve(P[3:, 3:], e_r))
            spans.append(k - k0)
            next_start = k0 + (w // 4 if w > 1 else 1)
        res[w] = (float(np.mean(nees_t)), float(np.mean(nees_r)), len(nees_t), float(np.mean(spans)))
    return res


def _print_timing(label: str, r: dict) -> None:
    parts = ", ".join(f"{k} {100 * v:.0f}%" for k, v in r["stages"].items())
    print(f"{label}: median {r['median_ms']:.1f} ms/frame ({r['hz_median']:.1f} Hz), p90 {r['p90_ms']:.1f} ms; {parts}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m estimator.vo.bench", description=__doc__)
    ap.add_argument("dataset", nargs="?", type=Path, help="EuRoC dataset folder with rendered images")
    ap.add_argument("--frames", type=int, default=100, help="frames to time (default 100)")
    ap.add_argument("--static", action="store_true", help="time the static-baseline configuration")
    ap.add_argument("--drift", action="store_true", help="VO-only drift of both configurations, synthetic")
    ap.add_argument("--prior-leak", action="store_true", help="share of a 1 %% prior bias in the VO's answer")
    ap.add_argument("--windowed", action="store_true", help="windowed NEES at 12 m and 130 m, seeds 1 and 2")
    ap.add_argument(
        "--subpixel", choices=("linear", "bspline"), default=VoConfig().subpixel, help="sub-pixel refinement timed"
    )
    ap.add_argument(
        "--relative-to", choices=("keyframe", "previous_frame"), default="keyframe", help="--windowed: measurements"
    )
    args = ap.parse_args(argv)
    if args.frames < 2:
        ap.error(f"--frames must be at least 2, got {args.frames}")
    cv2.setNumThreads(1)
    config = VoConfig(long_range=not args.static, subpixel=args.subpixel)
    if args.drift:
        for alt in (10.0, 150.0):
            for cfg in (VoConfig(), VoConfig(long_range=False)):
                r = drift(alt, args.frames, cfg)
                name = "long_range" if cfg.long_range else "static"
                print(f"drift {alt:.0f} m {name}: {r['final_pct']:.2f}% final, {r['max_pct']:.2f}% max of "
                      f"{r['distance_m']:.0f} m ({r['invalid_frames']} frames without VO)")  # fmt: skip
        return 0
    if args.windowed:
        for alt in (12.0, 130.0):
            for seed in (1, 2):
                cfg = VoConfig(relative_to=args.relative_to, subpixel=args.subpixel, prior_in_estimate=False)
                r = windowed_nees(alt, args.frames, (1, 10, 30, 100, 300), seed, cfg)
                parts = "; ".join(f"{w}: {t:.2f} / {q:.2f} (n {n}, {f:.0f} fr)" for w, (t, q, n, f) in r.items())
                print(f"windowed NEES translation / rotation {alt:.0f} m seed {seed}: {parts}")
        return 0
    if args.prior_leak:
        for alt in (12.0, 130.0):
            for blend in (False, True):
                r = prior_leak(alt, args.frames, VoConfig(prior_in_estimate=blend, reprojection_weight=0.9))
                name = "Eq. 8 blend (w 0.9)" if blend else "vision only"
                print(f"prior leak {alt:.0f} m {name}: {100 * r['leak']:.1f}% of the prior's bias, VO scale error "
                      f"{r['scale_err_pct']:+.2f}%, along-track sigma {100 * r['sigma_along_m']:.1f} cm "
                      f"({r['frames']} frames)")  # fmt: skip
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
