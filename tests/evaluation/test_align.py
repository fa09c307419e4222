"""Association (interpolation of 200 Hz truth at estimate times) and alignment."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from evaluation.align import Associated, align, associate, interpolate, umeyama
from evaluation.frames import NavTrack
from evaluation.synthetic import random_walk_track
from measurements import EstimateTrack
from measurements.so3 import R_from_euler_zyx


def _est(t: np.ndarray, p: np.ndarray, R: np.ndarray) -> EstimateTrack:
    return EstimateTrack(t, p, R, np.zeros_like(p), np.broadcast_to(np.eye(3), (t.size, 3, 3)).copy())


def test_interpolation_is_exact_for_linear_motion_and_constant_rate_rotation() -> None:
    t = np.arange(0.0, 1.0001, 0.005)
    p = np.column_stack([2.0 * t, -t, 0.5 * t])
    R = Rotation.from_rotvec(np.outer(t, [0.0, 0.0, 0.8])).as_matrix()
    t_q = np.array([0.0012, 0.5003, 0.9999])
    p_q, R_q = interpolate(NavTrack(t, p, R), t_q)
    np.testing.assert_allclose(p_q, np.column_stack([2.0 * t_q, -t_q, 0.5 * t_q]), atol=1e-12)
    np.testing.assert_allclose(R_q, Rotation.from_rotvec(np.outer(t_q, [0.0, 0.0, 0.8])).as_matrix(), atol=1e-12)


def test_associate_drops_samples_outside_truth_and_in_gaps() -> None:
    t_gt = np.concatenate([np.arange(0.0, 1.0, 0.005), np.arange(2.0, 3.0, 0.005)])  # gap (1, 2) s
    gt = NavTrack(t_gt, np.zeros((t_gt.size, 3)), np.broadcast_to(np.eye(3), (t_gt.size, 3, 3)))
    t_est = np.arange(-0.5, 3.5, 0.01)
    a = associate(_est(t_est, np.zeros((t_est.size, 3)), gt.R_nb[: t_est.size]), gt)
    assert a.t_s.min() >= 0.0 and a.t_s.max() <= t_gt[-1]
    assert not np.any((a.t_s > t_gt[199]) & (a.t_s < 2.0))


def test_associate_without_overlap_is_a_clear_error() -> None:
    gt = random_walk_track(1.0, 200.0, seed=1)
    t = np.arange(10.0, 11.0, 0.01)
    with pytest.raises(ValueError, match="ground truth span"):
        associate(_est(t, np.zeros((t.size, 3)), np.broadcast_to(np.eye(3), (t.size, 3, 3))), gt)


def test_umeyama_recovers_a_known_transform() -> None:
    rng = np.random.default_rng(0)
    src = rng.normal(size=(100, 3)) * 10
    R, t = R_from_euler_zyx(0.3, -0.2, 1.1), np.array([5.0, -3.0, 2.0])
    R_hat, t_hat, s = umeyama(src, src @ R.T + t)
    np.testing.assert_allclose(R_hat, R, atol=1e-12)
    np.testing.assert_allclose(t_hat, t, atol=1e-10)
    assert s == 1.0
    _, _, s2 = umeyama(src, 2.5 * src @ R.T + t, with_scale=True)
    assert s2 == pytest.approx(2.5)


def _assoc(p_est: np.ndarray, R_est: np.ndarray, p_gt: np.ndarray, R_gt: np.ndarray) -> Associated:
    n = p_est.shape[0]
    return Associated(np.arange(n) * 0.01, p_est, R_est, np.broadcast_to(np.eye(3), (n, 3, 3)), p_gt, R_gt)


def test_se3_and_origin_alignment_undo_a_rigid_offset() -> None:
    gt = random_walk_track(20.0, 10.0, seed=3)
    R, t = R_from_euler_zyx(0.0, 0.0, 0.7), np.array([100.0, 50.0, -3.0])
    p_est = gt.p_nb_m @ R.T + t
    R_est = np.einsum("ij,njk->nik", R, gt.R_nb)
    a = _assoc(p_est, R_est, gt.p_nb_m, gt.R_nb)
    for mode in ("se3", "origin"):
        b = align(a, mode)
        np.testing.assert_allclose(b.p_est_m, gt.p_nb_m, atol=1e-8)
        np.testing.assert_allclose(b.R_est, gt.R_nb, atol=1e-10)
    assert align(a, "none") is a
    with pytest.raises(ValueError, match="allowed values: none, se3, origin"):
        align(a, "sim3")  # type: ignore[arg-type]
