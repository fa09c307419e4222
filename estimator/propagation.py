"""IMU propagation of the nominal state (Eq. 18, 21) and the error-state Jacobians (Eq. 22, 24, 25).

Deviations from the printed equations (DESIGN.md §5):
- Eq. 18 integrates position with body-frame quantities and omits gravity. We integrate the model of
  Eq. 21 (p' = R v_b, v_b' = -[w]x v_b + R^T g + a) in the nav frame with a mid-point attitude
  (second order): a_n = R exp(w dt/2) f + g_n, p += v_n dt + a_n dt^2/2, v_n += a_n dt, v_b = R'^T v_n.
- Gravity sign: g_n = (0, 0, +g) in NED and the accelerometer measures f_b = a_b - R^T g_n (Eq. 15 has the
  opposite sign), so v_b' contains + R^T g_n.
- The attitude block of J_S uses exp(-[w dt]x) instead of its first-order form I - [w dt]x (Eq. 25).

Beyond the paper, the optional GPS position error b (north/east) is first-order Gauss-Markov,
db/dt = -b / tau + w: b' = phi b with phi = exp(-dt / tau), and Q_b = sigma^2 (1 - phi^2) keeps its
stationary variance sigma^2 (phi = 1, Q_b = 0 when the state is off).

The 3x3 arithmetic runs on python floats (``estimator.rotation``): one step is a few hundred float operations,
where numpy would spend more time in per-call overhead than in arithmetic.
"""

from __future__ import annotations

import math

import numpy as np

from estimator.rotation import Mat3, Vec3, exp_rows, matmul, matvec, matvec_t
from estimator.state import IDX, NavState


class _NoiseIndex:
    """Named slices of the process-noise vector W (the columns of L): Eq. 23's (n_g, n_a, r_g, r_a), then the
    optional barometer-bias random walk, the GPS-error driving noise (north, east) and the VO-scale random walk."""

    __slots__ = ()
    n_g = slice(0, 3)  # gyro white noise
    n_a = slice(3, 6)  # accelerometer white noise
    r_g = slice(6, 9)  # gyro bias random walk
    r_a = slice(9, 12)  # accelerometer bias random walk
    baro = slice(12, 13)  # barometer bias random walk (beyond the paper)
    gps = slice(13, 15)  # GPS-error driving noise, north/east (beyond the paper)
    vo_scale = slice(15, 16)  # VO translation-scale random walk (beyond the paper)
    dim = 16


W_IDX = _NoiseIndex()
_CONST_CACHE = 64  # distinct step lengths whose dt-only Jacobian entries are kept (IMU rate, partial steps)
# the diagonal blocks of L: each state slot with the noise that drives it (Eq. 24, 25, 28)
_DIAGONAL = (
    (IDX.theta_nb, W_IDX.n_g),
    (IDX.v_b, W_IDX.n_a),
    (IDX.b_g, W_IDX.r_g),
    (IDX.b_a, W_IDX.r_a),
    (IDX.b_baro, W_IDX.baro),
    (IDX.s_vo, W_IDX.vo_scale),
)


def _step(
    x: NavState,
    gyro_b: np.ndarray,
    accel_b: np.ndarray,
    dt: float,
    g_n: np.ndarray,
    t_new: float | None,
    gps_decay: float,
) -> tuple[NavState, Mat3, Mat3, Vec3, Vec3]:
    """Eq. 18 as corrected above, GPS error decayed by ``gps_decay`` = exp(-dt / tau); returns
    (state, E = exp([w dt]x), R_nb, v_b, w) with the last four as floats."""
    w_arr = gyro_b - x.b_g
    wx, wy, wz = w = w_arr.tolist()
    fx, fy, fz = (accel_b - x.b_a).tolist()
    R: Mat3 = tuple(x.R_nb.ravel().tolist())
    v: Vec3 = tuple(x.v_b.tolist())
    px, py, pz = x.p_nb.tolist()
    gx, gy, gz = g_n.tolist()
    h = 0.5 * dt
    E_half = exp_rows(wx * h, wy * h, wz * h)
    E = matmul(E_half, E_half)
    R_new = matmul(R, E)
    ax, ay, az = matvec(R, *matvec(E_half, fx, fy, fz))
    ax, ay, az = ax + gx, ay + gy, az + gz  # a_n
    vx, vy, vz = matvec(R, *v)  # v_n
    p_new = (px + (vx + ax * h) * dt, py + (vy + ay * h) * dt, pz + (vz + az * h) * dt)
    v_b_new = matvec_t(R_new, vx + ax * dt, vy + ay * dt, vz + az * dt)  # R_new^T (v_n + a_n dt)
    x_new = NavState(
        x.t_s + dt if t_new is None else t_new,
        np.array(p_new),
        np.array(R_new).reshape(3, 3),
        np.array(v_b_new),
        x.b_g,
        x.b_a,
        x.p_nl,
        x.R_nl,
        x.t_clone_s,
        w_arr,
        x.T_vo,
        x.gps,
        x.b_baro_m,
        x.b_gps_m if gps_decay == 1.0 else x.b_gps_m * gps_decay,
        x.s_vo,
    )
    return x_new, E, R, v, tuple(w)


def integrate(
    x: NavState,
    gyro_b: np.ndarray,
    accel_b: np.ndarray,
    dt: float,
    g_n: np.ndarray,
    t_new: float | None = None,
    gps_tau_s: float = math.inf,
) -> tuple[NavState, np.ndarray]:
    """One IMU step of the nominal state (Eq. 18 as corrected above) to ``t_new`` (default t + dt).

    ``gps_tau_s``: correlation time of the GPS-error state (inf: constant). Returns (state, exp([w dt]x)).
    """
    x_new, E, *_ = _step(x, gyro_b, accel_b, dt, g_n, t_new, math.exp(-dt / gps_tau_s))
    return x_new, np.array(E).reshape(3, 3)


class ErrorJacobians:
    """Preallocated J_S (IDX.dim square, Eq. 22, 25, 27) and L = J_W sqrt(Q) (IDX.dim x 15, Eq. 24, 25, 28).

    J and L are views of one buffer ``JL = [J L]``, so the entries that change are written in one scatter;
    Eq. 29 becomes P' = J P J^T + L L^T = JL diag(P, I) JL^T. With Q(k) = diag(sigma^2) / dt (continuous
    densities sampled at dt), L = (dS/dW) dt sqrt(Q) = dS/dW sqrt(dt) sigma. The GPS-error block is the exact
    discrete Gauss-Markov step: J_b = phi I, L_b = sigma_gps sqrt(1 - phi^2) I.
    """

    def __init__(
        self,
        sigma_g: float,
        sigma_a: float,
        sigma_bg: float,
        sigma_ba: float,
        sigma_baro_rw: float = 0.0,
        sigma_gps_m: float = 0.0,
        tau_gps_s: float = math.inf,
        sigma_vo_scale_rw: float = 0.0,
    ) -> None:
        n_w = W_IDX.dim  # W of Eq. 23 and the optional states' driving noises
        self.JL = np.zeros((IDX.dim, IDX.dim + n_w))
        self.J = self.JL[:, : IDX.dim]
        self.L = self.JL[:, IDX.dim :]
        self.J[...] = np.eye(IDX.dim)
        self._sigma_g = sigma_g
        self._sigma_gps, self._tau_gps = sigma_gps_m, tau_gps_s
        self._dt = -1.0
        self._rdt = 0.0
        self._gps_decay = 1.0
        sigmas = (-sigma_g, -sigma_a, sigma_bg, sigma_ba, sigma_baro_rw, sigma_vo_scale_rw)  # in _DIAGONAL's order
        self._L_sig = np.concatenate(
            [np.full(slot.stop - slot.start, s) for (slot, _), s in zip(_DIAGONAL, sigmas, strict=True)]
        )

        def flat(rows: slice, cols: slice, r: np.ndarray, c: np.ndarray, col0: int = 0) -> np.ndarray:
            return (rows.start + r) * (IDX.dim + n_w) + col0 + cols.start + c

        def diagonal(rows: slice, cols: slice, col0: int = 0) -> np.ndarray:
            d = np.arange(rows.stop - rows.start)
            return flat(rows, cols, d, d, col0)

        # the entries that depend on dt only, in the order of _constant's values: the diagonals of J[theta_nb, b_g]
        # and J[v_b, b_a], L's diagonal blocks, then (GPS-error state on) J_b and L_b
        const = [diagonal(IDX.theta_nb, IDX.b_g), diagonal(IDX.v_b, IDX.b_a)]
        const += [diagonal(slot, w, IDX.dim) for slot, w in _DIAGONAL]
        if tau_gps_s != math.inf:
            const += [diagonal(IDX.b_gps, IDX.b_gps), diagonal(IDX.b_gps, W_IDX.gps, IDX.dim)]
        self._const_idx = np.concatenate(const)
        self._const: dict[float, tuple[np.ndarray, float, float]] = {}  # dt -> (values, sqrt(dt), phi)
        d = np.arange(3)
        # full blocks J[p_nb, theta_nb], J[p_nb, v_b], J[theta_nb, theta_nb] (row-major), then the off-diagonal
        # entries (0,1), (0,2), (1,0), (1,2), (2,0), (2,1) of J[v_b, b_g], J[v_b, theta_nb], J[v_b, v_b], L[v_b, n_g]
        full_r, full_c = np.repeat(d, 3), np.tile(d, 3)
        off_r, off_c = np.array([0, 0, 1, 1, 2, 2]), np.array([1, 2, 0, 2, 0, 1])
        self._idx = np.concatenate(
            [
                flat(IDX.p_nb, IDX.theta_nb, full_r, full_c),
                flat(IDX.p_nb, IDX.v_b, full_r, full_c),
                flat(IDX.theta_nb, IDX.theta_nb, full_r, full_c),
                flat(IDX.v_b, IDX.b_g, off_r, off_c),
                flat(IDX.v_b, IDX.theta_nb, off_r, off_c),
                flat(IDX.v_b, IDX.v_b, off_r, off_c),
                flat(IDX.v_b, W_IDX.n_g, off_r, off_c, IDX.dim),
            ]
        )

    def fill(
        self, R_nb: np.ndarray, v_b: np.ndarray, w_b: np.ndarray, E: np.ndarray, dt: float, g_n: np.ndarray
    ) -> None:
        """Jacobians at the start of a step (R_nb, v_b), rate ``w_b`` over it and ``E = exp([w_b dt]x)``."""
        self._ensure_dt(dt)
        self._write(tuple(R_nb.ravel().tolist()), v_b.tolist(), w_b.tolist(), tuple(E.ravel().tolist()), dt, g_n)

    def propagate(
        self, x: NavState, gyro_b: np.ndarray, accel_b: np.ndarray, dt: float, g_n: np.ndarray, t_new: float | None
    ) -> NavState:
        """``integrate`` and ``fill`` in one pass (sharing the float intermediates); returns the new state."""
        self._ensure_dt(dt)
        x_new, E, R, v, w = _step(x, gyro_b, accel_b, dt, g_n, t_new, self._gps_decay)
        self._write(R, v, w, E, dt, g_n)
        return x_new

    def _ensure_dt(self, dt: float) -> None:
        if abs(dt - self._dt) > 1e-12 * dt:
            self._fill_constant(dt)

    def _write(self, R: Mat3, v: Vec3, w: Vec3, E: Mat3, dt: float, g_n: np.ndarray) -> None:
        vx, vy, vz = v[0] * dt, v[1] * dt, v[2] * dt
        gx, gy, gz = matvec_t(R, *g_n.tolist())  # R^T g
        gx, gy, gz = gx * dt, gy * dt, gz * dt
        wx, wy, wz = w[0] * dt, w[1] * dt, w[2] * dt
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = R
        c = -self._sigma_g * self._rdt / dt  # L[v_b, n_g] = -[v_b]x sigma_g sqrt(dt)
        # fmt: off
        values = (

            # J[p_nb, theta_nb] = -R [v_b]x dt
            r2 * vy - r1 * vz, r0 * vz - r2 * vx, r1 * vx - r0 * vy,
            r5 * vy - r4 * vz, r3 * vz - r5 * vx, r4 * vx - r3 * vy,
            r8 * vy - r7 * vz, r6 * vz - r8 * vx, r7 * vx - r6 * vy,
            # J[p_nb, v_b] = R dt
            r0 * dt, r1 * dt, r2 * dt, r3 * dt, r4 * dt, r5 * dt, r6 * dt, r7 * dt, r8 * dt,
            # J[theta_nb, theta_nb] = E^T = exp(-[w dt]x) ~= I - [w]x dt
            E[0], E[3], E[6], E[1], E[4], E[7], E[2], E[5], E[8],
            # J[v_b, b_g] = -[v_b]x dt, J[v_b, theta_nb] = [R^T g]x dt, J[v_b, v_b] = I - [w]x dt (off-diagonals)
            vz, -vy, -vz, vx, vy, -vx, -gz, gy, gz, -gx, -gy, gx, wz, -wy, -wz, wx, wy, -wx,
            -vz * c, vy * c, vz * c, -vx * c, -vy * c, vx * c,
        )
        # fmt: on
        self.JL.put(self._idx, np.fromiter(values, float, len(values)))

    def _fill_constant(self, dt: float) -> None:
        """Write the diagonal blocks that depend on dt only, computed once per distinct dt (this runs on
        every partial step, and a re-integration repeats the same partial steps)."""
        entry = self._const.get(dt)
        if entry is None:
            if len(self._const) >= _CONST_CACHE:
                self._const.clear()
            entry = self._const[dt] = self._constant(dt)
        values, self._rdt, self._gps_decay = entry
        self.JL.put(self._const_idx, values)
        self._dt = dt

    def _constant(self, dt: float) -> tuple[np.ndarray, float, float]:
        """(values at ``_const_idx``, sqrt(dt), phi): J[theta_nb, b_g] = J[v_b, b_a] = -I dt, the n_g, n_a,
        r_g, r_a (and baro, VO-scale) blocks of L, and where the GPS-error state is on, J_b and L_b (off or
        constant: J_b = I, L_b = 0 as allocated, phi = 1)."""
        rdt = math.sqrt(dt)
        parts = [np.full(6, -dt), self._L_sig * rdt]
        phi = 1.0
        if self._tau_gps != math.inf:
            phi = math.exp(-dt / self._tau_gps)
            parts += [np.full(2, phi), np.full(2, self._sigma_gps * math.sqrt(1.0 - phi * phi))]
        return np.concatenate(parts), rdt, phi
