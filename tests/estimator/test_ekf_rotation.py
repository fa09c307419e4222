"""The hot loop's float rotation maths equals ``measurements.so3``; the fused propagation step equals its parts."""

from __future__ import annotations

import numpy as np
import pytest

from estimator import rotation
from estimator.propagation import W_IDX, ErrorJacobians, integrate
from estimator.state import IDX, NavState
from measurements import so3

G_N = np.array([0.0, 0.0, 9.80665])
ANGLES = [0.0, 1e-9, 1e-6, 1e-3, 0.3, 2.0, np.pi - 1e-3, np.pi - 1e-7]


def _phis(seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    out = []
    for angle in ANGLES:
        for _ in range(5):
            axis = rng.normal(size=3)
            out.append(angle * axis / np.linalg.norm(axis))
    return out


def test_exp_log_right_jacobian_inv_match_so3() -> None:
    for phi in _phis():
        R = so3.exp(phi)
        np.testing.assert_allclose(rotation.exp_so3(*phi), R, atol=1e-15)
        np.testing.assert_allclose(rotation.log_vec(R), so3.log(R), atol=1e-12)  # near pi: so3.log itself
        np.testing.assert_allclose(rotation.right_jacobian_inv(phi), so3.right_jacobian_inv(phi), atol=1e-12)


def test_float_products_match_numpy() -> None:
    rng = np.random.default_rng(1)
    A, B, v = rng.normal(size=(3, 3)), rng.normal(size=(3, 3)), rng.normal(size=3)
    a, b = tuple(A.ravel()), tuple(B.ravel())
    np.testing.assert_allclose(np.reshape(rotation.matmul(a, b), (3, 3)), A @ B, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(rotation.matvec(a, *v), A @ v, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(rotation.matvec_t(a, *v), A.T @ v, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(rotation.cross(v, A[0]), np.cross(v, A[0]), rtol=1e-15, atol=1e-15)


@pytest.mark.parametrize("dt", [0.01, 0.005, 0.0123])
def test_fused_step_equals_integrate_and_fill(dt: float) -> None:
    rng = np.random.default_rng(2)
    R = so3.exp(rng.normal(size=3))
    x = NavState(1.0, *rng.normal(size=(1, 3)), R, rng.normal(size=3), rng.normal(0, 0.01, 3),
                 rng.normal(0, 0.1, 3), rng.normal(size=3), R.copy(), 0.5, np.zeros(3))  # fmt: skip
    gyro, accel = rng.normal(0, 0.5, 3), rng.normal(0, 2, 3) + np.array([0.0, 0.0, -9.8])
    x1, E = integrate(x, gyro, accel, dt, G_N)
    separate = ErrorJacobians(1e-3, 1e-2, 1e-4, 1e-3, 0.05)
    separate.fill(x.R_nb, x.v_b, x1.omega_b, E, dt, G_N)
    fused = ErrorJacobians(1e-3, 1e-2, 1e-4, 1e-3, 0.05)
    x2 = fused.propagate(x, gyro, accel, dt, G_N, None)
    for a, b in zip(x1, x2, strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(fused.J, separate.J)
    np.testing.assert_array_equal(fused.L, separate.L)
    np.testing.assert_array_equal(fused.JL, np.hstack([fused.J, fused.L]))
    assert fused.L[IDX.b_baro.start, W_IDX.baro.start] == pytest.approx(0.05 * np.sqrt(dt))


def _reference_step(x: NavState, gyro: np.ndarray, accel: np.ndarray, dt: float) -> tuple[NavState, np.ndarray]:
    """The numpy implementation the float kernels replaced (Eq. 18 as corrected, Eq. 22/25): state and J_S."""
    w, f, h = gyro - x.b_g, accel - x.b_a, 0.5 * dt
    E_half = so3.exp(w * h)
    E = E_half @ E_half
    R = x.R_nb
    a_n = (R @ E_half) @ f + G_N
    v_n = R @ x.v_b
    x1 = x._replace(t_s=x.t_s + dt, p_nb=x.p_nb + (v_n + a_n * h) * dt, R_nb=R @ E, omega_b=w)
    x1 = x1._replace(v_b=(v_n + a_n * dt) @ x1.R_nb)
    J = np.eye(IDX.dim)
    J[IDX.p_nb, IDX.theta_nb] = -R @ so3.skew(x.v_b) * dt
    J[IDX.p_nb, IDX.v_b] = R * dt
    J[IDX.theta_nb, IDX.theta_nb] = E.T
    J[IDX.theta_nb, IDX.b_g] = -np.eye(3) * dt
    J[IDX.v_b, IDX.theta_nb] = so3.skew(R.T @ G_N) * dt
    J[IDX.v_b, IDX.v_b] = np.eye(3) - so3.skew(w) * dt
    J[IDX.v_b, IDX.b_g] = -so3.skew(x.v_b) * dt
    J[IDX.v_b, IDX.b_a] = -np.eye(3) * dt
    return x1, J


def test_float_step_matches_numpy_reference_to_rounding() -> None:
    """Per step the float kernels agree with the numpy formulas to a few ulp (they only sum in another order)."""
    rng = np.random.default_rng(3)
    jac = ErrorJacobians(1e-3, 1e-2, 1e-4, 1e-3)
    for _ in range(200):
        R = so3.exp(rng.normal(size=3))
        x = NavState(1.0, rng.normal(0, 100, 3), R, rng.normal(0, 5, 3), rng.normal(0, 0.01, 3),
                     rng.normal(0, 0.1, 3), rng.normal(size=3), R, 0.5, np.zeros(3))  # fmt: skip
        gyro, accel = rng.normal(0, 0.5, 3), rng.normal(0, 2, 3) + np.array([0.0, 0.0, -9.8])
        dt = float(rng.uniform(0.002, 0.02))
        want, J_want = _reference_step(x, gyro, accel, dt)
        got = jac.propagate(x, gyro, accel, dt, G_N, None)
        for name in ("p_nb", "R_nb", "v_b", "omega_b"):
            a, b = getattr(got, name), getattr(want, name)
            np.testing.assert_allclose(a, b, rtol=0, atol=4e-16 * max(1.0, np.abs(b).max()), err_msg=name)
        np.testing.assert_allclose(jac.J, J_want, rtol=0, atol=1e-15)
