"""Numerical-derivative checks (central differences through the error-state retraction) of every
analytic Jacobian: Eq. 22/25 (J_S), Eq. 24 (J_W), Eq. 32-34 (VO relative), pseudo-absolute VO,
Eq. 40 (GPS), Eq. 42 (baro) and the covariance of the Eq. 36 camera -> body conjugation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from estimator.config import ImuNoiseConfig
from estimator.propagation import ErrorJacobians, integrate
from estimator.state import IDX, NavState, local, retract
from estimator.updates import frames
from estimator.updates.baro import BaroReference, baro_model
from estimator.updates.gps_fusion import GpsObservation, gps_model
from estimator.updates.vo_pseudo_absolute import vo_pseudo_absolute_model
from estimator.updates.vo_relative import vo_relative_model
from measurements import so3

G_N = np.array([0.0, 0.0, 9.80665])


def _numerical_jacobian(f, dim: int, h: float = 1e-6) -> np.ndarray:
    cols = []
    for i in range(dim):
        d = np.zeros(dim)
        d[i] = h
        cols.append((f(d) - f(-d)) / (2 * h))
    return np.stack(cols, axis=1)


def _state(seed: int = 0) -> NavState:
    rng = np.random.default_rng(seed)
    R = so3.exp(rng.normal(0, 0.8, 3))
    R_nl = R @ so3.exp(rng.normal(0, 0.3, 3))
    return NavState(
        t_s=1.0,
        p_nb=rng.normal(0, 5, 3),
        R_nb=R,
        v_b=rng.normal(0, 3, 3),
        b_g=rng.normal(0, 0.01, 3),
        b_a=rng.normal(0, 0.1, 3),
        p_nl=rng.normal(0, 5, 3),
        R_nl=R_nl,
        t_clone_s=0.9,
        omega_b=rng.normal(0, 0.5, 3),
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_state_transition_jacobian_eq22_eq25(seed: int) -> None:
    x = _state(seed)
    rng = np.random.default_rng(10 + seed)
    gyro, accel = rng.normal(0, 0.7, 3), rng.normal(0, 3, 3) + np.array([0.0, 0.0, -9.8])
    dt = 1e-3
    x1, E = integrate(x, gyro, accel, dt, G_N)
    jac = ErrorJacobians(1e-3, 1e-2, 1e-4, 1e-3)
    jac.fill(x.R_nb, x.v_b, x1.omega_b, E, dt, G_N)
    J_num = _numerical_jacobian(lambda d: local(x1, integrate(retract(x, d), gyro, accel, dt, G_N)[0]), IDX.dim)
    # J_S = I + F dt (Eq. 25) is first order: compare F = (J - I) / dt, whose error is O(dt) (|F| ~ 10 here).
    F_num = (J_num - np.eye(IDX.dim)) / dt
    F = (jac.J - np.eye(IDX.dim)) / dt
    np.testing.assert_allclose(F, F_num, atol=20.0 * dt)
    # Eq. 27: the clone does not move
    np.testing.assert_array_equal(jac.J[IDX.clone, :], np.eye(IDX.dim)[IDX.clone, :])


def test_state_transition_jacobian_is_exact_to_second_order() -> None:
    """Halving dt halves the error of (J - I)/dt: the analytic F is the true derivative."""
    x = _state(3)
    gyro, accel = np.array([0.3, -0.5, 0.8]), np.array([1.0, -2.0, -9.0])
    errs = []
    for dt in (2e-3, 1e-3):
        x1, E = integrate(x, gyro, accel, dt, G_N)
        jac = ErrorJacobians(1e-3, 1e-2, 1e-4, 1e-3)
        jac.fill(x.R_nb, x.v_b, x1.omega_b, E, dt, G_N)
        J_num = _numerical_jacobian(
            lambda d, x1=x1, dt=dt: local(x1, integrate(retract(x, d), gyro, accel, dt, G_N)[0]), IDX.dim
        )
        errs.append(np.abs(J_num - jac.J).max() / dt)
    assert errs[1] < 0.6 * errs[0]


def test_noise_jacobian_eq24() -> None:
    """n_g, n_a act like a change of the measured rate / specific force: x' depends on -n through them."""
    x = _state(4)
    gyro, accel = np.array([0.2, 0.1, -0.4]), np.array([0.5, 0.3, -9.7])
    dt = 1e-3
    sig = ImuNoiseConfig(
        gyroscope_noise_density=1.7e-4,
        gyroscope_random_walk=2.0e-5,
        accelerometer_noise_density=2.0e-3,
        accelerometer_random_walk=3.0e-4,
    )
    sg, sa = sig.gyroscope_noise_density, sig.accelerometer_noise_density
    x1, E = integrate(x, gyro, accel, dt, G_N)
    jac = ErrorJacobians(sg, sa, sig.gyroscope_random_walk, sig.accelerometer_random_walk)
    jac.fill(x.R_nb, x.v_b, x1.omega_b, E, dt, G_N)
    J_W = (
        jac.L[:, :12] * math.sqrt(dt) / np.repeat([sg, sa, sig.gyroscope_random_walk, sig.accelerometer_random_walk], 3)
    )
    num_g = _numerical_jacobian(lambda n: local(x1, integrate(x, gyro - n, accel, dt, G_N)[0]), 3)
    num_a = _numerical_jacobian(lambda n: local(x1, integrate(x, gyro, accel - n, dt, G_N)[0]), 3)
    np.testing.assert_allclose(J_W[:, 0:3] / dt, num_g / dt, atol=2e-2)
    np.testing.assert_allclose(J_W[:, 3:6] / dt, num_a / dt, atol=2e-2)
    np.testing.assert_allclose(J_W[IDX.b_g, 6:9], dt * np.eye(3))  # bias random walks integrate over dt
    np.testing.assert_allclose(J_W[IDX.b_a, 9:12], dt * np.eye(3))


@pytest.mark.parametrize("s_vo", [0.0, 0.013])
def test_vo_relative_jacobian_eq32_34(s_vo: float) -> None:
    """Eq. 32-34, and with the optional VO-scale state (s_vo != 0) its (1 + s) rows and the s column."""
    x = _state(5)._replace(s_vo=s_vo)
    rng = np.random.default_rng(5)
    z_R = x.R_nl.T @ x.R_nb @ so3.exp(np.array([0.2, -0.3, 0.25]))  # far from the prediction: J_r matters
    z_p = x.R_nl.T @ (x.p_nb - x.p_nl) + rng.normal(0, 0.5, 3)
    m = vo_relative_model(x, z_R, z_p, np.eye(6), 0.0, 1e9)

    def residual(d: np.ndarray) -> np.ndarray:
        return vo_relative_model(retract(x, d), z_R, z_p, np.eye(6), 0.0, 1e9).residual

    np.testing.assert_allclose(m.H, -_numerical_jacobian(residual, IDX.dim), atol=1e-6)
    assert np.abs(m.H[:3, IDX.s_vo.start]).max() > 0.1  # the scale column is live


def test_vo_scale_random_walk_enters_the_noise_jacobian() -> None:
    """The VO-scale slot is constant in J_S and driven by its random walk in L (0: inert)."""
    x = _state(6)
    gyro, accel, dt = np.array([0.2, 0.1, -0.4]), np.array([0.5, 0.3, -9.7]), 1e-2
    x1, E = integrate(x._replace(s_vo=0.02), gyro, accel, dt, G_N)
    assert x1.s_vo == 0.02
    for rw in (0.0, 3e-4):
        jac = ErrorJacobians(1e-3, 1e-2, 1e-4, 1e-3, sigma_vo_scale_rw=rw)
        jac.fill(x.R_nb, x.v_b, x1.omega_b, E, dt, G_N)
        assert jac.J[IDX.s_vo, IDX.s_vo] == 1.0 and np.count_nonzero(jac.J[IDX.s_vo]) == 1
        np.testing.assert_allclose((jac.L @ jac.L.T)[IDX.s_vo, IDX.s_vo], rw**2 * dt)


def test_vo_pseudo_absolute_jacobian() -> None:
    x = _state(6)
    R_vo = x.R_nb @ so3.exp(np.array([-0.3, 0.1, 0.2]))
    p_vo = x.p_nb + np.array([1.0, -2.0, 0.5])
    m = vo_pseudo_absolute_model(x, p_vo, R_vo, np.eye(6), 0.0, 1e9)

    def residual(d: np.ndarray) -> np.ndarray:
        return vo_pseudo_absolute_model(retract(x, d), p_vo, R_vo, np.eye(6), 0.0, 1e9).residual

    np.testing.assert_allclose(m.H, -_numerical_jacobian(residual, IDX.dim), atol=1e-6)


def test_gps_jacobian_eq40_with_lever_arm() -> None:
    x = _state(7)
    t_bg = np.array([0.3, -0.2, -0.5])
    obs = GpsObservation(0.0, np.array([1.0, 2.0, 3.0]), np.array([0.5, -0.5, 0.1]), 1.0, 0.1, True)
    m = gps_model(x, obs, t_bg, 1e9)

    def residual(d: np.ndarray) -> np.ndarray:
        return gps_model(retract(x, d), obs, t_bg, 1e9).residual

    np.testing.assert_allclose(m.H, -_numerical_jacobian(residual, IDX.dim), atol=1e-6)


def test_baro_jacobian_eq42() -> None:
    x = _state(8)
    ref = BaroReference(150.0, 0.1)
    m = baro_model(x, 160.0, ref, 0.5, 0.0, 1e9)
    num = -_numerical_jacobian(lambda d: baro_model(retract(x, d), 160.0, ref, 0.5, 0.0, 1e9).residual, IDX.dim)
    np.testing.assert_allclose(m.H, num, atol=1e-8)
    expected = np.zeros((1, IDX.dim))
    expected[0, IDX.p_nb.start + 2] = -1.0  # Eq. 42
    expected[0, IDX.b_baro.start] = 1.0  # the optional bias slot (beyond the paper)
    np.testing.assert_array_equal(m.H, expected)


def test_camera_to_body_conjugation_eq36_covariance() -> None:
    rng = np.random.default_rng(9)
    R_x, t_x = so3.exp(rng.normal(0, 1, 3)), rng.normal(0, 0.3, 3)
    R, p = so3.exp(rng.normal(0, 0.3, 3)), rng.normal(0, 1, 3)
    R0, p0, _ = frames.conjugate(R_x, t_x, R, p, np.eye(6))

    def body_error(d: np.ndarray) -> np.ndarray:
        R1, p1, _ = frames.conjugate(R_x, t_x, R @ so3.exp(d[3:]), p + d[:3], np.eye(6))
        return np.concatenate([p1 - p0, so3.log(R0.T @ R1)])

    A = _numerical_jacobian(body_error, 6)
    cov = np.diag(rng.uniform(0.1, 1, 6))
    _, _, cov_b = frames.conjugate(R_x, t_x, R, p, cov)
    np.testing.assert_allclose(cov_b, A @ cov @ A.T, atol=1e-7)
    # Eq. 36 itself: T_bc Z T_bc^-1
    T_x, Z = np.eye(4), np.eye(4)
    T_x[:3, :3], T_x[:3, 3], Z[:3, :3], Z[:3, 3] = R_x, t_x, R, p
    T = T_x @ Z @ np.linalg.inv(T_x)
    np.testing.assert_allclose(T[:3, :3], R0, atol=1e-12)
    np.testing.assert_allclose(T[:3, 3], p0, atol=1e-12)
