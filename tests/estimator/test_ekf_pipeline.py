"""run_estimator end to end: the FrameOdometry protocol and clone rule, the result contract, determinism,
and the pseudo-absolute VO mode's overconfidence (Sec. 5.3, Fig. 16)."""

from __future__ import annotations

import numpy as np
import pytest

from estimator.bench import matching_config
from estimator.config import EkfConfig
from estimator.pipeline import EstimatorResult, run_estimator
from estimator.state import IDX
from estimator.synthetic import SyntheticConfig, generate, kinematics, position_error_n
from measurements import RelativePose, StereoCalibration, StereoFrame, UpdateRecord, so3
from measurements.config import load, merge, to_dict


class TruthOdometry:
    """An ideal VO (FrameOdometry): the true camera motion since its anchor, lost every 7th frame.

    ``every`` = 1: frame to frame (the anchor is the previous frame); ``every`` = k: a keyframe odometry that
    answers at every k-th frame, relative to the last answered (or re-started) frame.
    """

    def __init__(self, sc: SyntheticConfig, every: int = 1) -> None:
        self.sc, self.every = sc, every
        T_bc = np.asarray(sc.T_bc)
        self.R_bc, self.t_bc = T_bc[:3, :3], T_bc[:3, 3]
        self.calls: list[tuple[float, RelativePose | None]] = []
        self.anchors: list[float | None] = []  # anchor_t_s when each frame came
        self._anchor: float | None = None

    @property
    def anchor_t_s(self) -> float | None:
        return self._anchor

    def camera_pose(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        k = kinematics(np.array([t]), self.sc)
        return k["R"][0] @ self.R_bc, k["p"][0] + k["R"][0] @ self.t_bc

    def process(self, frame: StereoFrame, prior: RelativePose | None) -> RelativePose | None:
        self.calls.append((frame.t_s, prior))
        self.anchors.append(self._anchor)
        n, anchor = len(self.calls), self._anchor
        if anchor is None or n % 7 == 0:
            self._anchor = frame.t_s  # (re-)start here
            return None
        if n % self.every:
            return None
        self._anchor = frame.t_s
        (R0, p0), (R1, p1) = self.camera_pose(anchor), self.camera_pose(frame.t_s)
        cov = np.diag([0.01**2] * 3 + [1e-3**2] * 3)
        return RelativePose(anchor, frame.t_s, R0.T @ R1, R0.T @ (p1 - p0), cov, mode="ideal")


def _key(r) -> tuple[float, int]:
    if isinstance(r, StereoFrame):
        return r.arrival_s, 2
    return getattr(r, "t_arrival_s", r.t_s), 0 if not hasattr(r, "t_arrival_s") else 1


@pytest.mark.parametrize("every", [1, 3])
def test_stereo_frames_go_through_odometry_with_prior_and_clone_rule(every: int) -> None:
    sc = SyntheticConfig(duration_s=10.0, seed=5, with_vo=False)
    flight = generate(sc)
    calib = StereoCalibration(4, 2, 100.0, 100.0, 2.0, 1.0, 0.4, np.asarray(sc.T_bc))
    img = np.zeros((2, 4), np.uint8)
    frames = [StereoFrame(float(t), img, img, calib) for t in np.arange(1, 100) / 10.0]
    records = sorted([*flight.records, *frames], key=_key)
    i = next(k for k, r in enumerate(records) if isinstance(r, StereoFrame) and r.t_s > 5.0)
    records.insert(i + 1, records[i])  # a repeated frame is refused before it reaches the odometry
    odo = TruthOdometry(sc, every)
    result = run_estimator(records, matching_config(sc), odometry=odo)
    priors = [(t, p, a) for (t, p), a in zip(odo.calls, odo.anchors, strict=True) if p is not None]
    assert len(priors) > 80
    for t, prior, anchor in priors:
        # the prior covers anchor -> this frame: the clone is kept at the odometry's anchor
        assert prior.t_to_s == t and prior.t_from_s == anchor
        R_true, p_true = odo.camera_pose(prior.t_from_s)
        R1, p1 = odo.camera_pose(t)
        d = np.concatenate([prior.p_c0c1_m - R_true.T @ (p1 - p_true), so3.log((R_true.T @ R1).T @ prior.R_c0c1)])
        assert float(d @ np.linalg.solve(prior.cov, d)) < 50.0  # the IMU prior is consistent with the truth
    if every > 1:
        assert any(a != odo.calls[k - 1][0] for k, (_, _, a) in enumerate(priors) if k)  # anchors held over frames
    # the prior carries the EKF's height above the nav origin (NED: minus down), that of the estimate at its time
    # up to the updates that came after the prior
    t_track, p_track = result.track.t_s, result.track.p_nb_m
    heights = np.array([prior.height_m for _, prior, _ in priors])
    k = np.minimum(np.searchsorted(t_track, [t for t, _, _ in priors]), len(t_track) - 1)
    assert np.abs(heights + p_track[k, 2]).max() < 0.3
    assert np.ptp(heights) > 1.0
    vo = [u for u in result.updates if u.sensor == "vo"]
    assert sum(u.accepted for u in vo) > 60 // every
    assert not any(u.reason == "clone_mismatch" for u in vo[2:])
    assert result.timing["vo_ms_per_frame_median"] > 0
    assert result.counters["frame_out_of_order"] == 1
    err = position_error_n(flight, result.track.t_s, result.track.p_nb_m, result.nav_origin)
    assert np.abs(err[-100:]).max() < 1.0


def test_result_contract_and_determinism() -> None:
    sc = SyntheticConfig(duration_s=6.0, seed=6)
    flight = generate(sc)
    a = run_estimator(flight.records, matching_config(sc))
    b = run_estimator(generate(sc).records, matching_config(sc))
    assert isinstance(a, EstimatorResult)
    n = a.track.t_s.size
    assert a.track.p_nb_m.shape == (n, 3) and a.track.R_nb.shape == (n, 3, 3) and a.track.P_p_nb_m2.shape == (n, 3, 3)
    assert a.track.b_g_rad_s.shape == (n, 3) and a.P_diag.shape == (n, IDX.dim)
    assert np.all(np.diff(a.track.t_s) > 0)
    assert all(isinstance(u, UpdateRecord) for u in a.updates)
    assert [u.t_s for u in a.updates] == sorted(u.t_s for u in a.updates)
    lat, lon, h = a.nav_origin
    assert abs(lat - sc.origin[0]) < 1e-4 and abs(lon - sc.origin[1]) < 1e-4 and abs(h - sc.origin[2]) < 10.0
    for key in ("imu_us_median", "us_per_imu_median", "us_per_imu_mean", "gps_update_us_median"):
        assert a.timing[key] > 0
    # same input, same bytes
    assert a.track.p_nb_m.tobytes() == b.track.p_nb_m.tobytes()
    assert a.track.P_p_nb_m2.tobytes() == b.track.P_p_nb_m2.tobytes()
    assert a.counters == b.counters


def test_pseudo_absolute_vo_is_overconfident() -> None:
    """With a 5 deg initial heading error, pseudo-absolute VO (first 25 s) is inconsistent and rejects
    more GPS than the relative VO; after the switch to relative mode it behaves again (Fig. 16)."""
    sc = SyntheticConfig(duration_s=35.0, seed=0)
    flight = generate(sc)
    stats = {}
    for mode in ("relative", "pseudo_absolute"):
        overrides = {"vo": {"vo_mode": mode, "pseudo_absolute_until_s": 25.0}, "init": {"heading_error_deg": 5.0}}
        cfg = load(EkfConfig, merge(to_dict(matching_config(sc)), overrides))
        res = run_estimator(flight.records, cfg)
        e = position_error_n(flight, res.track.t_s, res.track.p_nb_m, res.nav_origin)
        nees = np.einsum("ni,nij,nj->n", e, np.linalg.inv(res.track.P_p_nb_m2), e)
        phase = (res.track.t_s > 5.0) & (res.track.t_s < 25.0)
        gps = [u for u in res.updates if u.sensor == "gps" and 5.0 < u.t_s < 25.0]
        stats[mode] = (nees[phase].mean(), np.mean([not u.accepted for u in gps]))
    assert stats["pseudo_absolute"][0] > 3.0 * stats["relative"][0]
    assert stats["pseudo_absolute"][1] > stats["relative"][1]
