"""``python -m evaluation.score DATASET_OR_RUN ESTIMATE [--name NAME] [--format tum|euroc]``: any trajectory,
scored as ours are.

DATASET_OR_RUN is a dataset folder (EuRoC layout: its ground truth, and its windows from the ``scenario.yaml``
it was made from) or a run folder of ``python -m scenarios.run`` (its ``ground_truth.tum``, windows, gates
and variants: ESTIMATE is scored beside them, in the same report). ESTIMATE is a TUM file (``t x y z qx qy
qz qw``) or, with ``--format euroc``, a EuRoC ground-truth-style CSV (``timestamp [ns], p xyz, q wxyz, ...``).
A covariance side file (``<stem>.cov.csv`` beside it, or ``--covariance``) enables NEES and the ±3σ bands;
the side file ``<stem>.json`` that ``python -m estimator.run`` writes states the estimate's nav origin, so
that it is scored in our nav frame without alignment (else the estimate is SE(3)-aligned to the truth, as
for any estimator with its own world frame). Writes metrics.json, report.md, plots (and run.rrd with
``--rerun``) into ``--out`` (default: the run folder itself; required for a dataset). Exit codes: 0 every
gate passes, 1 a gate failed, 2 bad usage or bad input.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from evaluation.align import Alignment
from evaluation.frames import NavTrack, evaluation_origin, ground_truth_in_nav
from evaluation.gates import Gate, load_gates
from evaluation.metrics import FULL_WINDOW, make_windows
from evaluation.metrics_json import read_metrics_json
from evaluation.pipeline import evaluate_run, recorded_alignments
from evaluation.trajectory_io import GROUND_TRUTH_NAME, TrajectoryFileError, read_run, write_estimate
from measurements import EstimateTrack, so3
from measurements.euroc.dataset import Dataset, DatasetError, read_dataset
from measurements.trajectory_files import read_covariance, read_tum_poses

FORMATS = ("tum", "euroc")


class ScoreInputError(ValueError):
    """A missing or malformed input of the scoring (the message names the file)."""


@dataclass
class Reference:
    """What an estimate is scored against: truth in nav, windows, gates, and the variants already there."""

    name: str
    seed: int
    wall_s: float
    gt: NavTrack
    windows: dict[str, tuple[float, float]]
    gates: list[Gate] = field(default_factory=list)
    estimates: dict[str, EstimateTrack] = field(default_factory=dict)
    previous: dict[str, Any] | None = None


def read_estimate_file(path: str | Path, fmt: str = "tum", covariance: str | Path | None = None) -> EstimateTrack:
    """An estimate from a TUM file or a EuRoC-style CSV; the position covariance from ``covariance`` or the
    ``<stem>.cov.csv`` beside the file (zero, i.e. unknown, without either)."""
    path = Path(path)
    if fmt not in FORMATS:
        raise ScoreInputError(f"--format: {fmt!r} is not allowed; allowed: {', '.join(FORMATS)}")
    if not path.is_file():
        raise ScoreInputError(f"{path}: no such estimate file")
    if fmt == "tum":
        t, p, R = read_tum_poses(path)
    else:
        t, p, R = _read_euroc_poses(path)
    cov_path = Path(covariance) if covariance else path.with_name(path.stem + ".cov.csv")
    P = np.zeros((t.size, 3, 3))
    if covariance or cov_path.is_file():
        t_cov, P = read_covariance(cov_path)
        if t_cov.shape != t.shape or np.max(np.abs(t_cov - t), initial=0.0) > 1e-6:
            raise ScoreInputError(f"{cov_path}: timestamps do not match {path.name}")
    v = np.gradient(p, t, axis=0) if t.size >= 2 else np.zeros_like(p)
    return EstimateTrack(t_s=t, p_nb_m=p, R_nb=R, v_n_m_s=v, P_p_nb_m2=P)


def _read_euroc_poses(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``timestamp [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z[, ...]`` (EuRoC's ground-truth columns)."""
    rows = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    try:
        t_ns = np.array([int(r.split(",", 1)[0]) for r in rows], dtype=np.int64)
        data = np.array([[float(v) for v in r.split(",")[1:8]] for r in rows]).reshape(-1, 7)
    except ValueError as e:
        raise ScoreInputError(f"{path}: not a EuRoC pose CSV ({e})") from None
    if t_ns.size == 0 or np.any(np.diff(t_ns) <= 0):
        raise ScoreInputError(f"{path}: no rows, or timestamps not strictly increasing")
    q_xyzw = np.column_stack([data[:, 4:7], data[:, 3]])
    return t_ns / 1e9, data[:, :3], so3.R_from_quat_xyzw(q_xyzw).reshape(-1, 3, 3)


def estimate_meta(path: str | Path) -> dict[str, Any]:
    """The ``<stem>.json`` side file of ``python -m estimator.run`` (``{}`` without one)."""
    meta = Path(path).with_name(Path(path).stem + ".json")
    return json.loads(meta.read_text()) if meta.is_file() else {}


def reference_from_run(run_dir: Path) -> Reference:
    """A run folder: its ground truth and variants, windows and gates from its metrics.json."""
    old = read_metrics_json(run_dir / "metrics.json")
    first = next(iter(old["variants"].values()))
    windows = {name: (w["t0"], w["t1"]) for name, w in first["windows"].items()}
    keys = ("variant", "window", "metric", "threshold", "comparison", "ratio_to")
    gates = load_gates([{k: g[k] for k in keys if k in g} for g in old["gates"]], "metrics.json gates")
    gt, estimates = read_run(run_dir)
    return Reference(old["scenario"], old["seed"], old["wall_s"], gt, windows, gates, estimates, old)


def reference_from_dataset(root: Path, meta: dict[str, Any]) -> Reference:
    """A dataset folder: its truth in nav, and the windows of the scenario it was made from."""
    ds = read_dataset(root)
    if ds.ground_truth is None:
        raise ScoreInputError(f"{root}: no state_groundtruth_estimate0 to score against")
    scenario = _scenario_yaml(root)
    name = str(scenario.get("name", root.name))
    t = ds.ground_truth.t_s
    events = scenario.get("timeline") or []
    outages = [(float(e["t0_s"]), e.get("t1_s")) for e in events if e.get("type") == "gps_outage"]
    windows = make_windows(float(t[-1]), outages) if scenario else {FULL_WINDOW: (float(t[0]), float(t[-1]))}
    return Reference(name, int(scenario.get("seed", 0)), 0.0, truth_in_nav(ds, meta), windows)


def truth_in_nav(ds: Dataset, meta: dict[str, Any]) -> NavTrack:
    """The ground truth in the estimate's nav frame where the side file names it (as the runner scores: origin
    at the antenna's true position at the first fix), else NED at the truth's own origin."""
    gt = ds.ground_truth
    geodetic = "origin" in ds.sensor_yaml.get("state_groundtruth_estimate0", {})
    if meta.get("nav_origin") and ds.gps and geodetic:
        origin, _ = evaluation_origin(ds.gps, gt, tuple(meta["nav_origin"]), meta.get("t_bg_m", (0.0, 0.0, 0.0)))
        return ground_truth_in_nav(gt, origin)
    if geodetic:
        return ground_truth_in_nav(gt, (gt.origin_lat_deg, gt.origin_lon_deg, gt.origin_height_m))
    R = so3.R_NED_ENU  # a truth frame without a geodetic origin (EuRoC's): z up, taken as ENU
    return NavTrack(gt.t_s, gt.p_wb_m @ R.T, np.einsum("ij,njk->nik", R, gt.R_wb), gt.v_w_m_s @ R.T)


def _scenario_yaml(root: Path) -> dict[str, Any]:
    path = root / "scenario.yaml"
    if not path.is_file():
        return {}
    data = yaml.safe_load(path.read_text()) or {}
    if not isinstance(data, dict):
        raise ScoreInputError(f"{path}: expected a mapping")
    return data


def score_estimate(
    source: str | Path,
    estimate: EstimateTrack,
    name: str,
    out_dir: str | Path | None = None,
    alignment: Alignment = "se3",
    meta: dict[str, Any] | None = None,
    rrd: bool = False,
) -> dict:
    """Score ``estimate`` as variant ``name`` against a dataset or run folder; writes the run folder ``out_dir``
    (default: the run folder itself) and returns its metrics.json document."""
    source = Path(source)
    is_run = (source / "metrics.json").is_file() and (source / f"{GROUND_TRUTH_NAME}.tum").is_file()
    if not is_run and not (source / "mav0").is_dir():
        raise ScoreInputError(f"{source}: neither a run folder (metrics.json) nor a dataset folder (mav0/)")
    ref = reference_from_run(source) if is_run else reference_from_dataset(source, meta or {})
    out = Path(out_dir) if out_dir is not None else source if is_run else None
    if out is None:
        raise ScoreInputError("--out: required when scoring against a dataset folder")
    out.mkdir(parents=True, exist_ok=True)
    estimates = {**ref.estimates, name: estimate}
    in_place = is_run and out.resolve() == source.resolve()
    if in_place:
        write_estimate(out, name, estimate)  # the run's own files stay as they are
    return evaluate_run(
        out, ref.name, ref.seed, ref.wall_s, ref.gt, estimates, ref.windows, ref.gates,
        alignments={**recorded_alignments(ref.previous), name: alignment}, write_trajectories=not in_place, rrd=rrd,
        previous=ref.previous,
    )  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m evaluation.score", description=__doc__.split("\n")[0])
    p.add_argument("source", type=Path, help="dataset folder (mav0/...) or run folder (metrics.json)")
    p.add_argument("estimate", type=Path, help="the trajectory to score")
    p.add_argument("--name", help="variant name in the report (default: the file's stem)")
    p.add_argument("--format", default="tum", choices=FORMATS)
    p.add_argument("--covariance", type=Path, help="position covariance side file (default: <stem>.cov.csv)")
    p.add_argument("--alignment", choices=("none", "se3", "origin"), help="default: none for a file of "
                   "estimator.run (it states its nav origin), else se3")  # fmt: skip
    p.add_argument("--out", type=Path, help="run folder to write (default: the run folder scored against)")
    p.add_argument("--rerun", action="store_true", help="also write run.rrd")
    args = p.parse_args(argv)
    try:
        meta = estimate_meta(args.estimate)
        alignment = args.alignment or ("none" if meta.get("nav_origin") else "se3")
        est = read_estimate_file(args.estimate, args.format, args.covariance)
        doc = score_estimate(args.source, est, args.name or args.estimate.stem, args.out, alignment, meta, args.rerun)
    except (ScoreInputError, DatasetError, TrajectoryFileError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    for vname, v in doc["variants"].items():
        for wname, w in v["windows"].items():
            r = w["rmse_m"]
            print(f"  {vname:<14} {wname:<12} RMSE x {r['x']:8.3f}  y {r['y']:8.3f}  z {r['z']:7.3f} m")
    return 0 if doc["passed"] else 1


if __name__ == "__main__":
    sys.exit(main())
