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


def integrate(
    x: NavState, gyro_b: np.ndarray, accel_b: np.ndarray, dt: float, g_n: np.ndarray, t_new: float | None = None
) -> tuple[NavState, np.ndarray]:
    """One IMU step of the nominal state (Eq. 18 as corrected above) to ``t_new`` (default t + dt).

    Returns (state, exp([w dt]x)).
    """
    w = gyro_b - x.b_g
    f = accel_b - x.b_a
    h = 0.5 * dt
    wx, wy, wz = w.tolist()
    E_half = exp_so3(wx * h, wy * h, wz * h)
    E = E_half @ E_half
    R = x.R_nb
    R_new = R @ E
    a_n = (R @ E_half) @ f + g_n
    v_n = R @ x.v_b
    p_new = x.p_n + (v_n + a_n * h) * dt
    v_b_new = (v_n + a_n * dt) @ R_new  # R_new^T (v_n + a_n dt)
    x_new = NavState(
        x.t_s + dt if t_new is None else t_new,
        p_new,
        R_new,
        v_b_new,
        x.b_g,
        x.b_a,
        x.p_l,
        x.R_l,
        x.t_clone_s,
        w,
        x.T_vo,
        x.gps,
        x.b_baro_m,
    )
    return x_new, E


class ErrorJacobians:
    """Preallocated J_S (21x21, Eq. 22, 25, 27) and L = J_W sqrt(Q) (21x12, Eq. 24, 25, 28).

    ``fill`` writes only the entries that change, so that Eq. 29 becomes P' = J P J^T + L L^T. With
    Q(k) = diag(sigma^2) / dt (continuous densities sampled at dt), L = (dS/dW) dt sqrt(Q) = dS/dW sqrt(dt) sigma.
    The skew-symmetric blocks are written as 18 (J) and 6 (L) scattered entries in one assignment each.
    """

    def __init__(
        self, sigma_g: float, sigma_a: float, sigma_bg: float, sigma_ba: float, sigma_baro_rw: float = 0.0
    ) -> None:
        self.J = np.eye(IDX.dim)
        self.L = np.zeros((IDX.dim, 13))  # W of Eq. 23, plus the optional baro-bias random walk
        self._sigma_g = sigma_g
        self._dt = -1.0
        self._rdt = 0.0
        d = np.arange(3)
        self._J_rows = np.concatenate([IDX.theta.start + d, IDX.v.start + d])
        self._J_cols = np.concatenate([IDX.bg.start + d, IDX.ba.start + d])
        self._L_rows = np.concatenate(
            [IDX.theta.start + d, IDX.v.start + d, IDX.bg.start + d, IDX.ba.start + d, [IDX.b_baro.start]]
        )
        self._L_cols = np.arange(13)
        self._L_sig = np.append(np.repeat([-sigma_g, -sigma_a, sigma_bg, sigma_ba], 3), sigma_baro_rw)
        # off-diagonal entries (0,1), (0,2), (1,0), (1,2), (2,0), (2,1) of the blocks J[v, bg], J[v, theta], J[v, v]
        off_r, off_c = np.array([0, 0, 1, 1, 2, 2]), np.array([1, 2, 0, 2, 0, 1])
        v0 = IDX.v.start
        rows = np.concatenate([v0 + off_r] * 3)
        cols = np.concatenate([IDX.bg.start + off_c, IDX.theta.start + off_c, IDX.v.start + off_c])
        self._skew_J = rows * IDX.dim + cols  # flat indices (ndarray.put is the cheapest scatter)
        self._skew_L = (v0 + off_r) * 13 + off_c

    def fill(
        self, R_nb: np.ndarray, v_b: np.ndarray, w_b: np.ndarray, E: np.ndarray, dt: float, g_n: np.ndarray
    ) -> None:
        """Jacobians at the start of a step (R_nb, v_b), rate ``w_b`` over it and ``E = exp([w_b dt]x)``."""
        J = self.J
        if abs(dt - self._dt) > 1e-12 * dt:
            self._fill_constant(dt)
        vx, vy, vz = (v_b * dt).tolist()
        gx, gy, gz = (g_n @ R_nb * dt).tolist()  # R^T g dt
        wx, wy, wz = (w_b * dt).tolist()
        S = np.array([[0.0, -vz, vy], [vz, 0.0, -vx], [-vy, vx, 0.0]])  # [v_b]x dt
        J[IDX.p, IDX.theta] = -(R_nb @ S)  # -R [v_b]x dt
        J[IDX.p, IDX.v] = R_nb * dt
        J[IDX.theta, IDX.theta] = E.T  # exp(-[w dt]x) ~= I - [w]x dt
        # J[v, bg] = -[v_b]x dt, J[v, theta] = [R^T g]x dt, J[v, v] = I - [w]x dt (off-diagonal entries)
        J.put(self._skew_J, (vz, -vy, -vz, vx, vy, -vx, -gz, gy, gz, -gx, -gy, gx, wz, -wy, -wz, wx, wy, -wx))
        c = -self._sigma_g * self._rdt / dt  # L[v, n_g] = -[v_b]x sigma_g sqrt(dt)
        self.L.put(self._skew_L, (-vz * c, vy * c, vz * c, -vx * c, -vy * c, vx * c))

    def _fill_constant(self, dt: float) -> None:
        """The diagonal blocks that depend on dt only (written element-wise: this runs on every partial step)."""
        rdt = math.sqrt(dt)
        self.J[self._J_rows, self._J_cols] = -dt  # J[theta, bg] = J[v, ba] = -I dt
        self.L[self._L_rows, self._L_cols] = self._L_sig * rdt  # n_g, n_a, r_g, r_a blocks
        self._dt, self._rdt = dt, rdt
