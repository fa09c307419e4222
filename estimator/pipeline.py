"""``run_estimator``: records in arrival order -> EKF -> an IMU-rate ``EstimateTrack`` and the update log."""

from __future__ import annotations

import math
import time
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from estimator.config import EkfConfig
from estimator.ekf import Ekf
from estimator.odometry import FrameOdometry
from estimator.state import IDX, NavState
from measurements import (
    BaroSample,
    EstimateTrack,
    GpsFix,
    ImuSample,
    Measurement,
    RelativePose,
    StereoFrame,
    UpdateRecord,
)


@dataclass(frozen=True)
class EstimatorResult:
    """The estimate (nav frame NED, origin ``nav_origin`` = first GPS fix (lat_deg, lon_deg, height_m))."""

    track: EstimateTrack
    updates: list[UpdateRecord]  # final records, sorted by measurement time
    counters: dict[str, int]  # rejections and update outcomes by "<sensor>_<reason>", IMU gaps, re-integration
    timing: dict[str, float]  # see run_estimator
    nav_origin: tuple[float, float, float] | None
    P_diag: np.ndarray  # (N, IDX.dim) diagonal of the error-state covariance per track sample (order of IDX)


class _TrackLog:
    """Collects the newest state after every IMU sample."""

    # flat indices into P: its diagonal (order of IDX), then the position block row by row
    _p = np.arange(IDX.p_nb.start, IDX.p_nb.stop)
    _P_TAKE = np.concatenate([np.arange(IDX.dim) * (IDX.dim + 1), (_p[:, None] * IDX.dim + _p).ravel()])

    def __init__(self) -> None:
        self.x: list[NavState] = []
        self.P: list[np.ndarray] = []  # P.take(_P_TAKE) per sample

    def add(self, ekf: Ekf) -> None:
        """Log the newest state if it is newer than the last one logged (a rejected sample adds nothing)."""
        x = ekf.state
        if self.x and x.t_s <= self.x[-1].t_s:
            return
        self.x.append(x)
        self.P.append(ekf.covariance.take(self._P_TAKE))

    def track(self) -> tuple[EstimateTrack, np.ndarray]:
        if not self.x:
            z3, z33 = np.zeros((0, 3)), np.zeros((0, 3, 3))
            return EstimateTrack(np.zeros(0), z3, z33, z3, z33, z3, z3), np.zeros((0, IDX.dim))
        xs = self.x
        R = np.array([x.R_nb for x in xs])
        v_n = np.einsum("nij,nj->ni", R, np.array([x.v_b for x in xs]))
        P = np.array(self.P)
        P_p = P[:, IDX.dim :].reshape(-1, 3, 3)
        t, p = np.array([x.t_s for x in xs]), np.array([x.p_nb for x in xs])
        track = EstimateTrack(t, p, R, v_n, P_p, np.array([x.b_g for x in xs]), np.array([x.b_a for x in xs]))
        return track, P[:, : IDX.dim].copy()


def run_estimator(
    records: Iterable[Measurement],
    config: EkfConfig,
    odometry: FrameOdometry | None = None,
    progress: bool = False,
) -> EstimatorResult:
    """Run the EKF over ``records`` (arrival order; IMU by t_s).

    ImuSample -> propagate; GpsFix, BaroSample -> updates (delayed path when older than the newest state);
    RelativePose -> VO update at t_to_s, then clone there; StereoFrame -> with an ``odometry`` only:
    ``prior = ekf.predict_relative_pose(odometry.anchor_t_s, t_frame)``, ``meas = odometry.process(frame,
    prior)``, VO update (then the clone re-set there), and the clone also re-set where the odometry takes a
    new anchor without a measurement, so the clone is always at the odometry's anchor.

    ``timing`` (µs unless named _ms): ``imu_us_median`` (propagation of one sample),
    ``us_per_imu_median`` / ``us_per_imu_mean`` (all EKF work incl. updates and re-integration per IMU
    sample, median over 1 s windows / overall), ``<sensor>_update_us_median`` (one record incl. its
    re-integration), ``vo_ms_per_frame_median`` (odometry.process), ``wall_s``; ``cpu_us_per_imu_mean`` /
    ``cpu_us_per_imu_median``: this thread's CPU time (EKF and bookkeeping, odometry excluded) per IMU sample
    over the whole run / median over 1 s windows of data time (work is counted in the window where its record
    arrives), which does not count time spent waiting for a core on a loaded machine.
    """
    ekf = Ekf(config)
    log = _TrackLog()
    cost: dict[str, list[float]] = {"imu": [], "gps": [], "baro": [], "vo": [], "frame": []}
    t_imu: list[float] = []
    t_other: list[tuple[float, float]] = []  # (data time, seconds) of non-IMU EKF work
    prev_frame_t: float | None = None
    clock, cpu_clock = time.perf_counter, time.thread_time
    cpu_marks: list[tuple[int, float]] = []  # (IMU samples before, thread CPU less odometry) per data second
    cpu_vo, t_start, t_next = 0.0, 0.0, -math.inf
    wall0, cpu0 = clock(), cpu_clock()
    for rec in tqdm(records, disable=not progress, unit="rec", mininterval=1.0):
        t0 = clock()
        if isinstance(rec, ImuSample):
            if rec.t_s >= t_next:  # the first sample of a new data second closes the CPU window before it
                cpu_marks.append((len(t_imu), cpu_clock() - cpu_vo))
                t_start = t_start if t_imu else rec.t_s
                t_next = t_start + math.floor(rec.t_s - t_start) + 1.0
            ekf.process_imu(rec)
            cost["imu"].append(clock() - t0)
            t_imu.append(rec.t_s)
            if ekf.initialized:
                log.add(ekf)
            continue
        if isinstance(rec, GpsFix | BaroSample | RelativePose):
            ekf.process(rec)
            sensor = "gps" if isinstance(rec, GpsFix) else "baro" if isinstance(rec, BaroSample) else "vo"
        elif isinstance(rec, StereoFrame):
            if odometry is None:
                ekf.count("frame_ignored_no_odometry")
                continue
            if not math.isfinite(rec.t_s) or (prev_frame_t is not None and rec.t_s <= prev_frame_t):
                ekf.count("frame_nan" if not math.isfinite(rec.t_s) else "frame_out_of_order")
                continue
            anchor_t = odometry.anchor_t_s
            prior = ekf.predict_relative_pose(anchor_t, rec.t_s) if anchor_t is not None else None
            t_vo, c_vo = clock(), cpu_clock()
            meas = odometry.process(rec, prior)
            cpu_vo += cpu_clock() - c_vo
            cost["frame"].append(clock() - t_vo)
            t0 += clock() - t_vo  # EKF time only
            if meas is not None:
                ekf.process_relative_pose(meas)  # re-clones at meas.t_to_s
            if odometry.anchor_t_s == rec.t_s and (meas is None or meas.t_to_s != rec.t_s):
                ekf.clone_at(rec.t_s)  # a new anchor without a measurement (first frame, tracking re-started)
            prev_frame_t = rec.t_s
            sensor = "vo"
        else:
            ekf.count("unknown_record")
            continue
        dt = clock() - t0
        cost[sensor].append(dt)
        t_other.append((getattr(rec, "t_s", np.nan) if not isinstance(rec, RelativePose) else rec.t_to_s, dt))
    ekf.flush()
    cpu_marks.append((len(t_imu), cpu_clock() - cpu_vo))
    cpu_s = cpu_clock() - cpu0
    ekf.counters["covariance_repairs"] = ekf.helper.repairs
    track, P_diag = log.track()
    updates = sorted(ekf.updates, key=lambda u: u.t_s)
    timing = _timing(cost, t_imu, t_other, clock() - wall0)
    timing["cpu_s"] = cpu_s
    if odometry is not None:
        timing["vo_cpu_s"] = cpu_vo
    if t_imu:
        timing["cpu_us_per_imu_mean"] = (cpu_s - cpu_vo) / len(t_imu) * 1e6
        n, c = np.diff(np.array(cpu_marks), axis=0).T
        timing["cpu_us_per_imu_median"] = float(np.median(c[n > 0] / n[n > 0]) * 1e6)
    return EstimatorResult(track, updates, dict(sorted(ekf.counters.items())), timing, ekf.nav_origin, P_diag)


def _timing(
    cost: dict[str, list[float]], t_imu: list[float], t_other: list[tuple[float, float]], wall_s: float
) -> dict[str, float]:
    out: dict[str, float] = {"wall_s": wall_s}
    imu = np.array(cost["imu"])
    if imu.size:
        out["imu_us_median"] = float(np.median(imu) * 1e6)
        # Amortised: all EKF work within each second of data time, per IMU sample of that second.
        t = np.array(t_imu)
        sec = np.floor(t - t[0]).astype(int)
        work = np.bincount(sec, weights=imu)
        n = np.bincount(sec)
        if t_other:
            to, co = np.array(t_other).T
            so = np.clip(np.floor(to - t[0]).astype(int), 0, sec[-1])
            work += np.bincount(so[np.isfinite(to)], weights=co[np.isfinite(to)], minlength=work.size)
        ok = n > 0
        out["us_per_imu_median"] = float(np.median(work[ok] / n[ok]) * 1e6)
        out["us_per_imu_mean"] = float(work.sum() / n.sum() * 1e6)
    for sensor in ("gps", "baro", "vo"):
        if cost[sensor]:
            out[f"{sensor}_update_us_median"] = float(np.median(cost[sensor]) * 1e6)
    if cost["frame"]:
        out["vo_ms_per_frame_median"] = float(np.median(cost["frame"]) * 1e3)
    return out
