"""Eq. 7 and Eq. 13 Jacobians against numerical derivatives through the Eq. 14 retraction."""

import numpy as np
import pytest

from estimator.vo.camera import (
    StereoCamera,
    pixel_noise_cov,
    residual_jacobian_point,
    residual_jacobian_pose,
    residual_whitening,
)
from estimator.vo.pose_tracking import apply_update
from measurements import so3

CAM = StereoCamera(327.0, 330.0, 319.5, 239.5, 0.41)


def _points(rng: np.random.Generator, n: int = 20) -> np.ndarray:
    return np.column_stack([rng.uniform(-8, 8, n), rng.uniform(-6, 6, n), rng.uniform(4, 60, n)])


def _residual(P_m: np.ndarray, R: np.ndarray, t: np.ndarray, m: np.ndarray) -> np.ndarray:
    return m - CAM.project(P_m @ R.T + t)


def test_projection_matches_disparity_triangulation() -> None:
    P_c = _points(np.random.default_rng(0))
    uvr = CAM.project(P_c)
    back = CAM.triangulate_disparity(uvr[:, :2], uvr[:, 0] - uvr[:, 2])
    np.testing.assert_allclose(back, P_c, rtol=1e-10)


def test_eq7_point_jacobian_numerical() -> None:
    rng = np.random.default_rng(1)
    R, t = so3.exp(rng.normal(0, 0.3, 3)), rng.normal(0, 1, 3)
    P_m = (_points(rng) - t) @ R  # in front of the camera
    m = CAM.project(P_m @ R.T + t) + rng.normal(0, 1, (len(P_m), 3))
    J = residual_jacobian_point(CAM, P_m @ R.T + t, R)
    h = 1e-6
    for k in range(3):
        d = np.zeros(3)
        d[k] = h
        num = (_residual(P_m + d, R, t, m) - _residual(P_m - d, R, t, m)) / (2 * h)
        np.testing.assert_allclose(J[:, :, k], num, rtol=1e-5, atol=1e-6)


def test_eq13_pose_jacobian_numerical() -> None:
    rng = np.random.default_rng(2)
    R, t = so3.exp(rng.normal(0, 0.3, 3)), rng.normal(0, 1, 3)
    P_m = (_points(rng) - t) @ R
    m = CAM.project(P_m @ R.T + t)
    J = residual_jacobian_pose(CAM, P_m @ R.T + t)
    h = 1e-6
    for k in range(6):
        dX = np.zeros(6)
        dX[k] = h
        Rp, tp = apply_update(R, t, dX)
        Rm, tm = apply_update(R, t, -dX)
        num = (_residual(P_m, Rp, tp, m) - _residual(P_m, Rm, tm, m)) / (2 * h)
        np.testing.assert_allclose(J[:, :, k], num, rtol=1e-5, atol=1e-5)


def test_residual_whitening_survives_a_rounding_indefinite_covariance() -> None:
    """A point at the inverse-depth floor (1e18 m^2 along its ray) makes S indefinite by rounding: the
    whitening floors its eigenvalues at the pixel variance instead of failing, and still drops u_r rows."""
    rng = np.random.default_rng(0)
    A = rng.normal(size=(4, 3, 3))
    S = 0.04 * np.eye(3) + A @ np.transpose(A, (0, 2, 1))
    u = np.array([0.6, 0.3, 0.74])
    S_bad = S.copy()
    S_bad[0] = np.outer(u, u) * 1e18 + np.diag([-0.5, 0.0, 0.0])  # indefinite: what rounding left
    has_right = np.array([True, True, False, True])
    for cov, ok in ((S, True), (S_bad, False)):
        W = residual_whitening(cov, has_right, 0.04)
        assert np.all(np.isfinite(W)) and np.all(W[2, :, 2] == 0.0)
        for k in (1, 3):
            np.testing.assert_allclose(W[k].T @ W[k], np.linalg.inv(cov[k]), rtol=1e-9, atol=1e-12)
        sub = np.linalg.inv(cov[2, :2, :2])
        np.testing.assert_allclose(W[2].T @ W[2], np.pad(sub, ((0, 1), (0, 1))), rtol=1e-9, atol=1e-12)
        if not ok:
            assert np.linalg.eigvalsh(W[0].T @ W[0]).max() <= 1.0 / 0.04 + 1e-9


def test_pixel_noise_cov_independent_rows_and_disparity_model() -> None:
    """Independent: sigma_px^2 I. Disparity: u_r = u_l - d, so drawing u_l's error and d's error apart gives the
    model's covariance, whose disparity variance is sigma_d_px^2 alone."""
    np.testing.assert_array_equal(pixel_noise_cov(0.5), 0.25 * np.eye(3))
    S = pixel_noise_cov(0.2, 0.05)
    rng = np.random.default_rng(0)
    e_l = rng.normal(0.0, 0.2, (200_000, 2))
    e_d = rng.normal(0.0, 0.05, 200_000)
    e = np.column_stack([e_l, e_l[:, 0] - e_d])
    np.testing.assert_allclose(np.cov(e.T), S, atol=4e-4)
    a = np.array([1.0, 0.0, -1.0])  # u_l - u_r = d
    assert a @ S @ a == pytest.approx(0.05**2)


def test_pixel_noise_cov_disparity_sigma_grows_with_the_disparity() -> None:
    """Given each observation's disparity, sigma_d^2 = sigma_d_px^2 + (sigma_d_per_px d)^2 in the disparity
    direction and nothing else changes; with no growth it is the constant model's covariance, bit for bit."""
    d = np.array([0.5, 4.0, 12.0])
    S = pixel_noise_cov(0.2, 0.08, 0.013, d)
    a = np.array([1.0, 0.0, -1.0])
    np.testing.assert_allclose(np.einsum("i,nij,j->n", a, S, a), 0.08**2 + (0.013 * d) ** 2, rtol=1e-12)
    np.testing.assert_array_equal(S[:, :2, :], np.broadcast_to(pixel_noise_cov(0.2, 0.08)[:2, :], (3, 2, 3)))
    flat = pixel_noise_cov(0.2, 0.08, 0.0, d)
    assert flat.tobytes() == np.broadcast_to(pixel_noise_cov(0.2, 0.08), (3, 3, 3)).tobytes()
