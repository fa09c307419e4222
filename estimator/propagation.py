"""IMU propagation of the nominal state (Eq. 18, 21) and the error-state Jacobians (Eq. 22, 24, 25).

Deviations from the printed equations (DESIGN.md §5):
- Eq. 18 integrates position with body-frame quantities and omits gravity. We integrate the model of
  Eq. 21 (p' = R v_b, v_b' = -[w]x v_b + R^T g + a) in the nav frame with a mid-point attitude
  (second order): a_n = R exp(w dt/2) f + g_n, p += v_n dt + a_n dt^2/2, v_n += a_n dt, v_b = R'^T v_n.
- Gravity sign: g_n = (0, 0, +g) in NED and the accelerometer measures f_b = a_b - R^T g_n (Eq. 15 has the
  opposite sign), so v_b' contains + R^T g_n.
- The attitude block of J_S uses exp(-[w dt]x) instead of its first-order form I - [w dt]x (Eq. 25).
"""

from __future__ import annotations

import math

import numpy as np

from estimator.rotation import exp_so3
from estimator.state import IDX, NavState


def _skew_into(M: np.ndarray, v: np.ndarray, scale: float) -> None:
    """M[:] = scale * [v]x (in place)."""
    x, y, z = scale * v[0], scale * v[1], scale * v[2]
    M[0, 0] = M[1, 1] = M[2, 2] = 0.0
    M[0, 1], M[0, 2], M[1, 0], M[1, 2], M[2, 0], M[2, 1] = -z, y, z, -x, -y, x


def integrate(
    x: NavState, gyro_b: np.ndarray, accel_b: np.ndarray, dt: float, g_n: np.ndarray
) -> tuple[NavState, np.ndarray]:
    """One IMU step of the nominal state (Eq. 18 as corrected above); returns (state, exp([w dt]x))."""
    w = gyro_b - x.b_g
    f = accel_b - x.b_a
    h = 0.5 * dt
    E_half = exp_so3(w[0] * h, w[1] * h, w[2] * h)
    R = x.R_nb
    R_mid = R @ E_half
    R_new = R_mid @ E_half
    a_n = R_mid @ f + g_n
    v_n = R @ x.v_b
    p_new = x.p_n + v_n * dt + a_n * (h * dt)
    v_b_new = R_new.T @ (v_n + a_n * dt)
    x_new = NavState(
        x.t_s + dt, p_new, R_new, v_b_new, x.b_g, x.b_a, x.p_l, x.R_l, x.t_clone_s, w, x.T_vo, x.gps_rejections
    )
    return x_new, E_half @ E_half


class ErrorJacobians:
    """Preallocated J_S (21x21, Eq. 22, 25, 27) and L = J_W sqrt(Q) (21x12, Eq. 24, 25, 28).

    ``fill`` writes only the blocks that change, so that Eq. 29 becomes P' = J P J^T + L L^T. With
    Q(k) = diag(sigma^2) / dt (continuous densities sampled at dt), L = (dS/dW) dt sqrt(Q) = dS/dW sqrt(dt) sigma.
    """

    def __init__(self, sigma_g: float, sigma_a: float, sigma_bg: float, sigma_ba: float) -> None:
        self.J = np.eye(IDX.dim)
        self.L = np.zeros((IDX.dim, 12))
        self._sigma_g = sigma_g
        self._S = np.zeros((3, 3))
        self._dt = -1.0
        self._rdt = 0.0
        d = np.arange(3)
        self._J_rows = np.concatenate([IDX.theta.start + d, IDX.v.start + d])
        self._J_cols = np.concatenate([IDX.bg.start + d, IDX.ba.start + d])
        self._L_rows = np.concatenate([IDX.theta.start + d, IDX.v.start + d, IDX.bg.start + d, IDX.ba.start + d])
        self._L_cols = np.arange(12)
        self._L_sig = np.repeat([-sigma_g, -sigma_a, sigma_bg, sigma_ba], 3)

    def fill(
        self, R_nb: np.ndarray, v_b: np.ndarray, w_b: np.ndarray, E: np.ndarray, dt: float, g_n: np.ndarray
    ) -> None:
        """Jacobians at the start of a step (R_nb, v_b), rate ``w_b`` over it and ``E = exp([w_b dt]x)``."""
        J, L, S = self.J, self.L, self._S
        p, th, vv = IDX.p, IDX.theta, IDX.v
        if abs(dt - self._dt) > 1e-12 * dt:
            self._fill_constant(dt)
        _skew_into(S, v_b, dt)  # [v_b]x dt
        J[p, th] = -(R_nb @ S)  # -R [v_b]x dt
        J[p, vv] = R_nb * dt
        J[th, th] = E.T  # exp(-[w dt]x) ~= I - [w]x dt
        J[vv, IDX.bg] = -S  # -[v_b]x dt
        _skew_into(J[vv, th], R_nb.T @ g_n, dt)  # [R^T g]x dt
        _skew_into(J[vv, vv], w_b, -dt)  # I - [w]x dt
        J[6, 6] = J[7, 7] = J[8, 8] = 1.0
        _skew_into(L[vv, 0:3], v_b, -self._sigma_g * self._rdt)  # -[v_b]x n_g

    def _fill_constant(self, dt: float) -> None:
        """The diagonal blocks that depend on dt only (written element-wise: this runs on every partial step)."""
        rdt = math.sqrt(dt)
        self.J[self._J_rows, self._J_cols] = -dt  # J[theta, bg] = J[v, ba] = -I dt
        self.L[self._L_rows, self._L_cols] = self._L_sig * rdt  # n_g, n_a, r_g, r_a blocks
        self._dt, self._rdt = dt, rdt
