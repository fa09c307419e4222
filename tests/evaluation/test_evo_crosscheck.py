"""Our ATE and RPE against evo (the field's reference) on the same random-walk trajectories."""

from __future__ import annotations

import numpy as np
import pytest
from evo.core import filters, sync
from evo.core import metrics as evo_metrics
from evo.core.trajectory import PoseTrajectory3D
from hypothesis import given, settings
from hypothesis import strategies as st

from evaluation.align import align, associate
from evaluation.frames import NavTrack
from evaluation.metrics import ate_rmse, rpe_pairs, rpe_translation_m
from evaluation.synthetic import estimate_from_truth, random_walk_track
from measurements import EstimateTrack
from measurements.so3 import R_from_euler_zyx


def _evo(t: np.ndarray, p: np.ndarray, R: np.ndarray) -> PoseTrajectory3D:
    T = np.tile(np.eye(4), (t.size, 1, 1))
    T[:, :3, :3], T[:, :3, 3] = R, p
    return PoseTrajectory3D(poses_se3=list(T), timestamps=t)


@pytest.fixture(scope="module", params=[31, 32])
def pair(request: pytest.FixtureRequest) -> tuple[NavTrack, EstimateTrack]:
    """200 Hz truth; 100 Hz estimate with drifting error, then moved by a rigid transform."""
    gt = random_walk_track(60.0, 200.0, seed=request.param)
    est = estimate_from_truth(gt, 100.0, (2.0, 3.0, 1.0), seed=request.param + 100, tau_s=5.0)
    R, t = R_from_euler_zyx(0.02, -0.01, 0.4), np.array([20.0, -10.0, 3.0])
    return gt, EstimateTrack(
        est.t_s, est.p_nb_m @ R.T + t, np.einsum("ij,njk->nik", R, est.R_nb), est.v_n_m_s, est.P_p_nb_m2
    )


def _evo_pair(gt: NavTrack, est: EstimateTrack) -> tuple[PoseTrajectory3D, PoseTrajectory3D]:
    return sync.associate_trajectories(
        _evo(gt.t_s, gt.p_nb_m, gt.R_nb), _evo(est.t_s, est.p_nb_m, est.R_nb), max_diff=1e-4
    )


@pytest.mark.parametrize("mode", ["none", "se3"])
def test_ate_matches_evo_ape(pair: tuple[NavTrack, EstimateTrack], mode: str) -> None:
    gt, est = pair
    a = align(associate(est, gt), mode)  # type: ignore[arg-type]
    ref, est_evo = _evo_pair(gt, est)
    assert ref.num_poses == a.t_s.size
    if mode == "se3":
        est_evo.align(ref, correct_scale=False)
    ape = evo_metrics.APE(evo_metrics.PoseRelation.translation_part)
    ape.process_data((ref, est_evo))
    ours = ate_rmse(a.p_est_m - a.p_gt_m)
    assert ours == pytest.approx(ape.get_statistic(evo_metrics.StatisticsType.rmse), rel=1e-9)


@pytest.mark.parametrize("delta_m", [5.0, 20.0, 60.0])
def test_rpe_matches_evo_all_pairs_from_reference(pair: tuple[NavTrack, EstimateTrack], delta_m: float) -> None:
    gt, est = pair
    a = associate(est, gt)
    ref, est_evo = _evo_pair(gt, est)
    rpe = evo_metrics.RPE(
        evo_metrics.PoseRelation.translation_part,
        delta=delta_m,
        delta_unit=evo_metrics.Unit.meters,
        rel_delta_tol=0.1,
        all_pairs=True,
        pairs_from_reference=True,
    )
    rpe.process_data((ref, est_evo))
    ours, _ = rpe_translation_m(a, delta_m, rel_tol=0.1)
    assert ours.size == rpe.error.size
    np.testing.assert_allclose(ours, rpe.error, rtol=1e-9, atol=1e-12)
    assert np.sqrt(np.mean(ours**2)) == pytest.approx(rpe.get_statistic(evo_metrics.StatisticsType.rmse), rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(
    steps=st.lists(st.sampled_from([0.0, 0.0, 0.5, 1.0, 1.5, 2.0]), min_size=2, max_size=60),
    delta_m=st.floats(0.5, 20.0),
    rel_tol=st.sampled_from([0.0, 0.05, 0.1, 0.5]),
)
def test_rpe_pairs_match_evo_filter_with_hovering(steps: list[float], delta_m: float, rel_tol: float) -> None:
    # Zero steps (hover) make repeated path distances: the tie-breaking must match evo's argmin.
    p = np.column_stack([np.cumsum([0.0, *steps]), np.zeros(len(steps) + 1), np.zeros(len(steps) + 1)])
    T = np.tile(np.eye(4), (p.shape[0], 1, 1))
    T[:, :3, 3] = p
    expected = filters.filter_pairs_by_path(list(T), delta_m, delta_m * rel_tol, all_pairs=True)
    i, j = rpe_pairs(p, delta_m, rel_tol)
    assert list(zip(i.tolist(), j.tolist(), strict=True)) == expected
