"""Score a run and write its folder (DESIGN.md §3): trajectories, metrics.json, report.md, plots, run.rrd.

The scenario runner calls :func:`evaluate_run` with in-memory tracks; :func:`rescore_run` re-scores a run
folder from its files alone (windows and gates are read back from its metrics.json; update records are
not stored in files, so a re-scored report has no NIS statistics).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from evaluation.align import Alignment
from evaluation.frames import NavTrack
from evaluation.gates import Gate, check_gates, load_gates
from evaluation.metrics import score, score_paper_truth
from evaluation.metrics_json import build_metrics, read_metrics_json, variant_entry, write_metrics_json
from evaluation.plots import write_plots
from evaluation.report import write_report
from evaluation.trajectory_io import read_paper_truth, read_run, write_estimate, write_ground_truth, write_paper_truth
from evaluation.visualization import write_rrd
from measurements import EstimateTrack, RelativePose, StereoFrame, UpdateRecord
from measurements.config import merge
from measurements.variants import kind_of


def evaluate_run(
    out_dir: str | Path,
    scenario: str,
    seed: int,
    wall_s: float,
    gt: NavTrack,
    estimates: Mapping[str, EstimateTrack],
    windows: Mapping[str, tuple[float, float]],
    gates: Iterable[Gate],
    updates: Mapping[str, list[UpdateRecord]] | None = None,
    timing: Mapping[str, Mapping[str, float | None]] | None = None,
    alignments: Mapping[str, Alignment] | None = None,
    segment_lengths_m: Sequence[float] | None = None,
    write_trajectories: bool = True,
    rrd: bool = False,
    gps_fixes_n: tuple[np.ndarray, np.ndarray] | None = None,
    frames: Iterable[StereoFrame] | None = None,
    vo_info: Iterable[RelativePose] | None = None,
    features_px: Mapping[float, np.ndarray] | None = None,
    counters: Mapping[str, Mapping[str, int]] | None = None,
    paper_gt: NavTrack | None = None,
    extra: Mapping[str, Any] | None = None,
    stages_s: Mapping[str, float] | None = None,
    previous: Mapping[str, Any] | None = None,
    variant_errors: Mapping[str, str] | None = None,
) -> dict:
    """Score every variant per window, check gates, write the run folder; returns the metrics.json document.

    The one writer of ``metrics.json`` (written last, once, when the folder is complete). ``timing[variant]``
    is the variant's timing block: ``ekf_us_per_imu_median`` and ``vo_hz`` (missing: null) and any further
    timings (``ekf_cpu_us_per_imu_mean|median``); ``counters[variant]`` its update counters; ``extra``
    top-level keys (``nav_origin_fix_error_m``, ``controller_tracking``, ...). With ``stages_s`` (the stages
    before scoring) this scoring is timed as ``stages_s.scoring_s`` and added to ``wall_s`` (the time so far).
    ``previous``: the folder's earlier metrics.json (re-scoring), whose keys this scoring cannot recompute
    (counters, stage times, update statistics, ...) are kept: keys are added, never removed.
    ``variant_errors``: variants that delivered no trajectory (an external command that failed), by name: the
    reason. They are recorded as ``variant_errors`` and fail the run (``passed`` false); the others are scored.
    ``alignments`` defaults to each variant's row of ``measurements.variants`` (origin alignment for the VO
    alone, none for the EKF variants: they share the nav frame); each variant's ``alignment`` is recorded in
    its entry, so that a re-scoring aligns it the same way. ``segment_lengths_m``: fixed RPE segment lengths
    (default 10..50 % of each window's path length).
    ``paper_gt``: the paper's truth (:func:`evaluation.frames.paper_truth_in_nav`); when given, every window
    also gets ``truth.paper`` (the accuracy keys against it) and ``paper_truth.tum`` is written.
    The runner's exit code is 0 when ``doc["passed"]``, else 1.
    """
    t_start, cpu_start = time.perf_counter(), time.process_time()
    out_dir = Path(out_dir)
    alignments = {name: (alignments or {}).get(name, kind_of(name).alignment) for name in estimates}
    updates = updates or {}
    timing = timing or {}
    if write_trajectories:
        write_ground_truth(out_dir, gt)
        for name, est in estimates.items():
            write_estimate(out_dir, name, est)
        if paper_gt is not None:
            write_paper_truth(out_dir, paper_gt)
    variants = {}
    for name, est in estimates.items():
        align = alignments[name]
        entry = variant_entry(score(est, gt, windows, align, updates.get(name), segment_lengths_m), alignment=align)
        entry["timing"].update(timing.get(name, {}))
        if counters is not None and name in counters:
            entry["counters"] = dict(counters[name])
        if paper_gt is not None:
            paper = score_paper_truth(est, paper_gt, windows, align)
            for wname, w in entry["windows"].items():
                w["truth"] = {"paper": paper[wname]}
        variants[name] = entry
    doc = {**build_metrics(scenario, seed, wall_s, variants, check_gates(variants, gates)), **(extra or {})}
    if previous is not None:
        doc = merge(dict(previous), doc)
    if variant_errors:
        doc["variant_errors"] = dict(variant_errors)
        doc["passed"] = False
    plots = write_plots(out_dir / "plots", gt, estimates, windows, updates or None, alignments)
    if rrd:
        write_rrd(
            out_dir / "run.rrd",
            gt,
            estimates,
            gps_fixes_n,
            updates,
            windows,
            frames=frames,
            vo_info=vo_info,
            features_px=features_px,
            alignments=alignments,
        )
    if stages_s is not None:
        scoring_s = time.perf_counter() - t_start
        doc["wall_s"] = round(wall_s + scoring_s, 2)
        scoring = {"scoring_s": scoring_s, "scoring_cpu_s": time.process_time() - cpu_start}
        doc["stages_s"] = {k: round(v, 2) for k, v in {**stages_s, **scoring}.items()}
    write_report(out_dir / "report.md", doc, plots)
    write_metrics_json(out_dir / "metrics.json", doc)
    return doc


def rescore_run(run_dir: str | Path, gates: Iterable[Gate] | None = None) -> dict:
    """Re-score a run folder from its TUM and covariance files, with the windows and gates of its metrics.json."""
    run_dir = Path(run_dir)
    old = read_metrics_json(run_dir / "metrics.json")
    first = next(iter(old["variants"].values()), None)
    if first is None:
        raise ValueError(f"{run_dir / 'metrics.json'}: no variants to take the windows from")
    windows = {name: (w["t0"], w["t1"]) for name, w in first["windows"].items()}
    if gates is None:
        keys = ("variant", "window", "metric", "threshold", "comparison", "ratio_to", "truth")
        gates = load_gates([{k: g[k] for k in keys if k in g} for g in old["gates"]], "metrics.json gates")
    timing = {name: v["timing"] for name, v in old["variants"].items()}
    gt, estimates = read_run(run_dir)
    return evaluate_run(
        run_dir,
        old["scenario"],
        old["seed"],
        old["wall_s"],
        gt,
        estimates,
        windows,
        gates,
        timing=timing,
        alignments=recorded_alignments(old),
        write_trajectories=False,
        paper_gt=read_paper_truth(run_dir),
        previous=old,
    )


def recorded_alignments(doc: Mapping[str, Any] | None) -> dict[str, Alignment]:
    """The alignment each variant of a metrics.json document was scored with (none recorded, in a document
    written before they were: the variant's row of ``measurements.variants`` decides)."""
    return {name: v["alignment"] for name, v in (doc or {}).get("variants", {}).items() if "alignment" in v}
