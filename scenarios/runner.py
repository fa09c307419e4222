"""Simulate (or take from the cache), estimate with every variant, score, report: one scenario run.

The variants that need images share one rendering pass: a worker process renders the frames (second
core) and a fan-out hands each frame to every VO variant, each in its own thread. The variants without
frames run meanwhile in a child process (``scenarios.child_variants``), off the VO threads' interpreter lock.
"""

from __future__ import annotations

import shutil
import threading
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import cv2
import numpy as np

from estimator.config import EkfConfig
from estimator.configure import configure
from evaluation.frames import evaluation_origin, gps_fixes_in_nav, ground_truth_in_nav, paper_truth_in_nav
from evaluation.gates import format_gate
from evaluation.metrics import make_windows
from evaluation.pipeline import evaluate_run
from measurements import EstimateTrack, so3
from measurements.euroc.calibration import read_calibration
from measurements.euroc.dataset import Dataset, DatasetError, read_dataset
from measurements.paths import check_name, inside
from measurements.variants import KINDS
from scenarios.child_variants import ChildVariants
from scenarios.cost import cpu_s
from scenarios.external import ExternalVariant, ExternalVariantError, run_external
from scenarios.software import software_versions
from scenarios.spec import Scenario, gps_outages
from scenarios.streams import FanOut
from scenarios.variants import VariantResult, run_variant
from sim_world.export import DEFAULT_CACHE, ensure_dataset, frame_stream_from_truth

RRD_FRAME_EVERY = 10  # with --rerun, every 10th stereo frame (1 Hz) goes into run.rrd with its tracked features


@dataclass(frozen=True)
class RunOptions:
    out_dir: Path | None = None
    variants: tuple[str, ...] | None = None
    rerun: bool = False
    progress: bool = True
    use_cache: bool = True
    cache_root: Path = DEFAULT_CACHE


@dataclass(frozen=True)
class RunResult:
    out_dir: Path
    metrics: dict
    passed: bool
    summary: str


RUNS_ROOT = Path("runs")


def default_out_dir(name: str) -> Path:
    """``runs/<name>/<utc time>/``, checked to lie inside ``runs/`` (the name is a safe slug)."""
    out = RUNS_ROOT / check_name(name) / datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    inside(RUNS_ROOT, out)
    return out


def configure_estimator(scenario: Scenario, ds: Dataset) -> EkfConfig:
    """The EKF for this dataset, as ``python -m estimator.run`` configures it (``estimator.configure``): the
    calibration from the dataset's sensor.yaml files, the initial heading from the truth at take-off (the paper
    aligns it with NED; the scenario may add an error)."""
    return configure(scenario.estimator_data, ds, read_calibration(ds.root))


def run_scenario(scenario: Scenario, options: RunOptions) -> RunResult:
    """One run into ``options.out_dir``; a run folder this call created is removed again if the run does not
    finish (an error, Ctrl-C), so that no half run folder is left."""
    out_dir = Path(options.out_dir) if options.out_dir else default_out_dir(scenario.name)
    existed = out_dir.exists()
    try:
        return _run(scenario, options, out_dir)
    except BaseException:
        if not existed and out_dir.is_dir():
            shutil.rmtree(out_dir, ignore_errors=True)
        raise


def _run(scenario: Scenario, options: RunOptions, out_dir: Path) -> RunResult:
    wall0 = time.perf_counter()
    # A run already uses two cores (the render worker and the estimators) and a campaign one run per core:
    # OpenCV's thread pool would only contend with them (the VO spends 10-25 % more CPU with it, same bytes).
    cv2.setNumThreads(0)
    variants = options.variants or scenario.variants
    stage: dict[str, float] = {}
    own0 = cpu_s(children=False)

    root, _ = ensure_dataset(scenario.sim, options.cache_root, use_cache=options.use_cache, progress=options.progress)
    ds = read_dataset(root)
    stage["dataset_s"] = time.perf_counter() - wall0
    own1, worker1 = cpu_s(children=False), cpu_s(own=False)
    stage["dataset_cpu_s"] = own1 - own0
    est_cfg = configure_estimator(scenario, ds)

    external = [e for e in scenario.external if options.variants is None or e.name in options.variants]
    variants = tuple(v for v in variants if v not in {e.name for e in scenario.external})
    t = time.perf_counter()
    results, child_cpu_s = _run_variants(
        scenario, ds, est_cfg, variants, options.progress, RRD_FRAME_EVERY if options.rerun else 0
    )
    stage["estimation_s"] = time.perf_counter() - t
    # every VO and EKF thread, the frame hand-over, and the child process of the variants without frames
    stage["estimation_cpu_s"] = cpu_s(children=False) - own1 + child_cpu_s
    stage["render_worker_cpu_s"] = cpu_s(own=False) - worker1 - child_cpu_s  # the worker process (joined by now)
    ext_tracks, ext_errors = _run_external(scenario, ds, external, out_dir, options.progress)
    if external:
        stage["external_s"] = time.perf_counter() - t - stage["estimation_s"]

    nav_origin = next((r.nav_origin for r in results.values() if r.nav_origin is not None), None)
    if nav_origin is None:  # no EKF variant ran (vo_only alone): the EKF's origin would be the first fix
        if not (fixes := _finite_fixes(ds)):
            raise DatasetError(f"{root}: the dataset has no GPS fix to put the nav origin at")
        nav_origin = (fixes[0].lat_deg, fixes[0].lon_deg, fixes[0].height_m)
    eval_origin, origin_error_m = evaluation_origin(ds.gps, ds.ground_truth, nav_origin, est_cfg.gps.t_bg_m)
    gt_nav = ground_truth_in_nav(ds.ground_truth, eval_origin)
    paper_gt = None  # the paper's truth needs the receiver's fixes of the outages (mav0/gps0_reference)
    if len(ds.gps_reference) >= 2 and ds.baro:
        paper_gt = paper_truth_in_nav(ds.gps_reference, ds.baro, gt_nav, nav_origin, est_cfg.gps.t_bg_m)
    duration = float(ds.ground_truth.t_s[-1])
    windows = make_windows(duration, gps_outages(scenario.sim))
    scored = (*variants, *ext_tracks)
    # the variant whose VO frames, features and outputs go into run.rrd (its row says so)
    rec = next((r for n, r in results.items() if KINDS[n].rerun_frames), None)
    gates = [g for g in scenario.gates if g.variant in scored and (g.ratio_to is None or g.ratio_to in scored)]
    doc = evaluate_run(
        out_dir,
        scenario.name,
        scenario.sim.seed,
        time.perf_counter() - wall0,
        gt_nav,
        {**{n: r.track for n, r in results.items()}, **ext_tracks},
        windows,
        gates,
        alignments={e.name: e.kind.alignment for e in external},  # the built-in rows' are evaluation's default
        updates={n: r.updates for n, r in results.items()},
        timing={n: _timing(r) for n, r in results.items()},
        rrd=options.rerun,
        gps_fixes_n=gps_fixes_in_nav(ds.gps, eval_origin),
        vo_info=rec.vo_outputs if rec else None,
        frames=rec.frames if rec else None,
        features_px=rec.features_px if rec else None,
        paper_gt=paper_gt,
        counters={n: r.counters for n, r in results.items()},
        extra={
            "nav_origin_fix_error_m": [round(float(v), 3) for v in origin_error_m],
            "controller_tracking": ds.sensor_yaml.get("state_groundtruth_estimate0", {}).get("controller_tracking"),
            "versions": software_versions(),
        },
        stages_s=stage,
        variant_errors=ext_errors,
    )
    return RunResult(out_dir, doc, bool(doc["passed"]), _summary(out_dir, doc, stage))


def _finite_fixes(ds: Dataset) -> list:
    """The GPS fixes with a finite position (a NaN row is the estimator's to reject; it places no origin)."""
    return [f for f in ds.gps if np.isfinite([f.lat_deg, f.lon_deg, f.height_m]).all()]


def _run_variants(
    scenario: Scenario, ds: Dataset, est_cfg, variants: tuple[str, ...], progress: bool, keep_frames_every: int
) -> tuple[dict[str, VariantResult], float]:
    """Every built-in variant's result by name, and the CPU seconds of the child process that ran the variants
    without frames (0 when they ran here)."""
    results: dict[str, VariantResult] = {}
    frame_variants = [v for v in variants if KINDS[v].frames]
    threads: list[threading.Thread] = []
    errors: list[BaseException] = []
    if frame_variants:
        fan = FanOut(
            frame_stream_from_truth(scenario.sim, ds.camera_times_s, ds.ground_truth, progress=progress),
            len(frame_variants),
        )
        T_nc0 = _initial_camera_pose_nav(ds, est_cfg)
        for i, name in enumerate(frame_variants):

            def work(i: int = i, name: str = name) -> None:
                try:
                    frames = fan.consumer(i)
                    results[name] = run_variant(name, ds, est_cfg, scenario.vo, frames, T_nc0, keep_frames_every)
                except BaseException as e:
                    errors.append(e)

            th = threading.Thread(target=work, name=f"variant-{name}", daemon=True)
            th.start()
            threads.append(th)
    plain = tuple(v for v in variants if not KINDS[v].frames)
    child_cpu_s = 0.0
    if threads and plain:  # beside the VO threads: in a child process, off their interpreter lock
        with ChildVariants(plain, ds.root, est_cfg, scenario.vo) as child:
            plain_results, child_cpu_s = child.result()
        results.update(plain_results)
    else:
        for name in plain:
            results[name] = run_variant(name, ds, est_cfg, scenario.vo, None)
    for th in threads:
        th.join()
    if errors:
        raise errors[0]
    return {name: results[name] for name in variants}, child_cpu_s


def _run_external(
    scenario: Scenario, ds: Dataset, external: list[ExternalVariant], out_dir: Path, progress: bool
) -> tuple[dict[str, EstimateTrack], dict[str, str]]:
    """Each external command over the dataset folder (with images where it asks for them): trajectories by
    name, and the errors of those that delivered none (the others go on)."""
    tracks: dict[str, EstimateTrack] = {}
    errors: dict[str, str] = {}
    with_images: Path | None = None
    for e in external:
        dataset_dir = ds.root
        if e.images:
            if with_images is None:
                with_images = _dataset_with_images(scenario, ds, out_dir / "external" / "dataset", progress)
            dataset_dir = with_images
        try:
            tracks[e.name] = run_external(e, dataset_dir, out_dir / "external" / e.name)
        except ExternalVariantError as err:
            errors[e.name] = str(err)
    return tracks, errors


def _dataset_with_images(scenario: Scenario, ds: Dataset, dest: Path, progress: bool) -> Path:
    """A copy of the dataset folder with its stereo PNGs (rendered as the VO variants see them)."""
    from sim_world.render.dataset import write_frames

    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(ds.root, dest)
    frames = frame_stream_from_truth(scenario.sim, ds.camera_times_s, ds.ground_truth, progress=progress)
    write_frames(frames, dest / "mav0", scenario.sim.camera.rate_hz)
    return dest


def _initial_camera_pose_nav(ds: Dataset, est_cfg) -> np.ndarray:
    """True left-camera pose in nav at the first frame (vo_only starts there and is origin-aligned anyway)."""
    gt = ds.ground_truth
    i = int(np.argmin(np.abs(gt.t_s - ds.camera_times_s[0])))
    T_nb = np.eye(4)
    T_nb[:3, :3] = so3.R_NED_ENU @ gt.R_wb[i]
    T_nb[:3, 3] = so3.R_NED_ENU @ gt.p_wb_m[i]
    return T_nb @ np.asarray(est_cfg.vo.T_bc)


def _timing(r: VariantResult) -> dict[str, float | None]:
    """A variant's metrics.json timing block. Thread CPU time beside the wall-clock figures: the variants share
    the interpreter (and the GIL) with the VO threads, so wall-clock per-sample figures include waiting; CPU
    time is the cost."""
    out = {k: r.timing.get(k) for k in ("ekf_us_per_imu_median", "vo_hz")}
    if (cpu := r.timing.get("cpu_s")) is not None:  # the variant's thread: its VO and its EKF apart
        vo_cpu = r.timing.get("vo_cpu_s")
        out["ekf_cpu_s"] = round(cpu - (vo_cpu or 0.0), 2)
        out["vo_cpu_s"] = round(vo_cpu, 2) if vo_cpu is not None else None
    for key in ("cpu_us_per_imu_mean", "cpu_us_per_imu_median"):
        cpu = r.timing.get(key)
        out[f"ekf_{key}"] = round(cpu, 1) if cpu else None
    return out


def _summary(out_dir: Path, doc: dict, stage: dict[str, float]) -> str:
    lines = [f"{doc['scenario']} (seed {doc['seed']}): {doc['wall_s']:.1f} s  ->  {out_dir}"]
    for name, v in doc["variants"].items():
        for wname, w in v["windows"].items():
            r = w["rmse_m"]
            lines.append(
                f"  {name:<14} {wname:<12} RMSE x {r['x']:8.3f}  y {r['y']:8.3f}  z {r['z']:7.3f} m   "
                f"NEES {w['nees_pos_mean'] if w['nees_pos_mean'] is not None else float('nan'):7.2f}"
            )
    for name, v in doc["variants"].items():
        if n_long := (v.get("counters") or {}).get("imu_gap_long"):
            lines.append(f"  WARNING {name}: {n_long} IMU gap(s) over imu.max_gap_s bridged blind (imu_gap_long)")
    for g in doc["gates"]:
        lines.append("  " + format_gate(g))
    for msg in (doc.get("variant_errors") or {}).values():
        lines.append(f"  ERROR {msg}")
    failed = "an external variant gave no result" if doc.get("variant_errors") else "a gate did not pass"
    lines.append("PASSED" if doc["passed"] else f"FAILED: {failed}")
    return "\n".join(lines)
