"""The built-in estimator variants of DESIGN.md §3, each built from a dataset's records (and rendered frames).

What each variant is (frames, VO settings, ideal VO, alignment, rerun frames) is its row in
``measurements.variants.KINDS``; this module runs them: the EKF variants through ``estimator.dataset_run``
(with the long-range stereo VO where the row has frames), and the VO alone, chained, with a gyro-integration
prior only.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, replace

import numpy as np

from estimator.config import EkfConfig
from estimator.dataset_run import estimate
from estimator.pipeline import EstimatorResult
from estimator.vo.config import VoConfig
from estimator.vo.odometry import LongRangeStereoVO
from estimator.vo.vo_only import gyro_prior, run_vo_only
from measurements import BaroSample, EstimateTrack, ImuSample, RelativePose, StereoFrame
from measurements.atmosphere import height_m_from_pressure_pa
from measurements.euroc.dataset import Dataset
from measurements.variants import KINDS, VariantKind


@dataclass(frozen=True)
class VariantResult:
    name: str
    track: EstimateTrack
    updates: list
    counters: dict[str, int]
    timing: dict[str, float | None]  # ekf_us_per_imu_median, vo_hz (DESIGN.md §3 keys) and more
    nav_origin: tuple[float, float, float] | None = None
    vo_outputs: list[RelativePose] | None = None
    frames: list[StereoFrame] | None = None  # a subsample, with the tracked features, for the rerun recording
    features_px: dict[float, np.ndarray] | None = None


def vo_config_for(kind: VariantKind, vo: VoConfig) -> VoConfig:
    """The scenario's VO settings with the variant's overrides."""
    return replace(vo, **dict(kind.vo_overrides)) if kind.vo_overrides else vo


class _RecordingOdometry:
    """Wraps the VO to keep its outputs (for the logs and rerun) and, every ``keep_every`` frames, the frame
    with the features it tracked (left-image pixels), for the rerun recording."""

    def __init__(self, vo: LongRangeStereoVO, keep_every: int = 0) -> None:
        self.vo = vo
        self.keep_every = keep_every
        self.outputs: list[RelativePose] = []
        self.frames: list[StereoFrame] = []
        self.features_px: dict[float, np.ndarray] = {}

    @property
    def anchor_t_s(self) -> float | None:
        return self.vo.anchor_t_s

    def process(self, frame: StereoFrame, prior: RelativePose | None) -> RelativePose | None:
        out = self.vo.process(frame, prior)
        if out is not None:
            self.outputs.append(out)
        if self.keep_every and self.vo.frames % self.keep_every == 1:
            self.frames.append(frame)
            self.features_px[frame.t_s] = self.vo.map.uv[self.vo.map.alive].copy()
        return out


def run_ekf_variant(
    name: str,
    ds: Dataset,
    ekf: EkfConfig,
    vo: VoConfig,
    frames: Iterable[StereoFrame] | None,
    keep_frames_every: int = 0,
) -> VariantResult:
    """One EKF variant over the dataset; frame variants also consume ``frames`` (time-ordered) and keep every
    ``keep_frames_every``-th of them (0: none) for the rerun recording."""
    kind = KINDS.get(name)
    if kind is None or not kind.is_ekf:
        raise ValueError(f"{name} is not an EKF variant")
    odometry = None
    if kind.frames:
        if frames is None:
            raise ValueError(f"variant {name} needs rendered frames")
        odometry = _RecordingOdometry(LongRangeStereoVO(vo_config_for(kind, vo)), keep_frames_every)
    # the same record assembly as python -m estimator.run
    res: EstimatorResult = estimate(
        ideal_vo_dataset(kind, ds), ekf, frames if odometry else None, odometry, ideal_vo=bool(kind.ideal_vo)
    )
    vo_ms = res.timing.get("vo_ms_per_frame_median")
    timing = {
        "ekf_us_per_imu_median": res.timing.get("us_per_imu_median"),
        "vo_hz": (1000.0 / vo_ms) if vo_ms else None,
        **{k: v for k, v in res.timing.items() if k != "us_per_imu_median"},
    }
    if odometry is None:
        return VariantResult(name, res.track, res.updates, res.counters, timing, res.nav_origin)
    return VariantResult(
        name, res.track, res.updates, res.counters, timing, res.nav_origin, odometry.outputs, odometry.frames,
        odometry.features_px,
    )  # fmt: skip


def ideal_vo_dataset(kind: VariantKind, ds: Dataset) -> Dataset:
    """The dataset as the variant reads it: ``ds.ideal_vo`` is the ideal stream its row names (``ideal_vo0``:
    the records as read; ``ideal_vo1``: the drifting one in its place)."""
    return replace(ds, ideal_vo=ds.relative_poses(kind.ideal_vo)) if kind.ideal_vo else ds


def run_variant(
    name: str,
    ds: Dataset,
    ekf: EkfConfig,
    vo: VoConfig,
    frames: Iterable[StereoFrame] | None,
    T_nc0: np.ndarray | None = None,
    keep_frames_every: int = 0,
) -> VariantResult:
    """Built-in variant ``name`` as its row says: the EKF (:func:`run_ekf_variant`) or the VO alone
    (:func:`run_vo_only_variant`, chained from ``T_nc0``); rerun frames kept only where the row asks."""
    kind = KINDS[name]
    keep = keep_frames_every if kind.rerun_frames else 0
    if kind.vo_alone:
        if frames is None or T_nc0 is None:
            raise ValueError(f"variant {name} needs rendered frames and the initial camera pose")
        return run_vo_only_variant(name, ds, vo, ekf, frames, T_nc0)
    return run_ekf_variant(name, ds, ekf, vo, frames, keep)


def run_vo_only_variant(
    name: str, ds: Dataset, vo: VoConfig, ekf: EkfConfig, frames: Iterable[StereoFrame], T_nc0: np.ndarray
) -> VariantResult:
    """The VO alone (with the row's VO settings), chained from the true initial camera pose in nav ``T_nc0``,
    gyro prior only, with the barometer's height above its first reading (``VoConfig.long_range_min_height_m``)."""
    T_bc = np.asarray(ekf.vo.T_bc)
    tee = _Tee(frames)
    priors = _with_baro_height(_gyro_priors(ds.imu, tee, T_bc, ekf), ds.baro)
    odometry = LongRangeStereoVO(vo_config_for(KINDS[name], vo))  # its row: frame to frame, for the chain
    t0 = time.perf_counter()
    traj = run_vo_only(tee, odometry, T_nc0, priors)
    wall = time.perf_counter() - t0
    T_nb = traj.body_poses(T_bc)
    n = len(traj.t_s)
    z3 = np.zeros((n, 3))
    no_cov = np.zeros((n, 3, 3))  # the VO alone states no absolute covariance
    track = EstimateTrack(traj.t_s, T_nb[:, :3, 3].copy(), T_nb[:, :3, :3].copy(), z3, no_cov)
    counters = {"frames": n, "tracking_lost": int(np.sum(~traj.valid))}
    return VariantResult(
        name, track, [], counters, {"ekf_us_per_imu_median": None, "vo_hz": n / wall if wall else None}
    )


class _Tee:
    """Iterates frames once while remembering the previous frame time (for the gyro prior)."""

    def __init__(self, frames: Iterable[StereoFrame]) -> None:
        self._it = iter(frames)
        self.prev_t: float | None = None
        self.cur_t: float | None = None

    def __iter__(self) -> Iterator[StereoFrame]:
        for f in self._it:
            self.prev_t, self.cur_t = self.cur_t, f.t_s
            yield f


def _with_baro_height(
    priors: Iterator[RelativePose | None], baro: Sequence[BaroSample]
) -> Iterator[RelativePose | None]:
    """``priors`` with ``height_m``: the barometer's height at each prior's end above its first reading
    (interpolated; none without a barometer)."""
    if not baro:
        yield from priors
        return
    t_s = np.array([b.t_s for b in baro])
    h_m = height_m_from_pressure_pa(np.array([b.pressure_pa for b in baro]))
    for prior in priors:
        yield None if prior is None else replace(prior, height_m=float(np.interp(prior.t_to_s, t_s, h_m) - h_m[0]))


def _gyro_priors(
    imu: Sequence[ImuSample], tee: _Tee, T_bc: np.ndarray, ekf: EkfConfig
) -> Iterator[RelativePose | None]:
    """One gyro-integration prior per frame (None for the first), with the gyro bias taken at rest."""
    t_imu = np.array([s.t_s for s in imu])
    rest = t_imu <= t_imu[0] + ekf.init.alignment_s
    bias = np.mean([s.gyro_b_rad_s for s, r in zip(imu, rest, strict=True) if r], axis=0)
    while True:
        if tee.prev_t is None:
            yield None
            continue
        i0 = max(int(np.searchsorted(t_imu, tee.prev_t)) - 1, 0)
        i1 = int(np.searchsorted(t_imu, tee.cur_t)) + 1
        yield gyro_prior(
            imu[i0:i1], tee.prev_t, tee.cur_t, T_bc, ekf.imu.gyroscope_noise_density, ekf.init.sigma_bg_rad_s, bias
        )
