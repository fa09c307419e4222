"""The one owner of the covariance P (OpenVINS ``StateHelper`` style): propagate, update, clone, reset.

Updates elsewhere only build a :class:`MeasurementModel` (residual, H, R); this module gates it with the
chi-square test (Sec. 4.4), applies the Kalman update in Joseph form (Eq. 37-38) and keeps P symmetric
positive (semi-)definite (checked after every update; repaired by eigenvalue clipping, counted).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from estimator.config import ImuNoiseConfig
from estimator.propagation import ErrorJacobians
from estimator.state import IDX, NavState, retract
from measurements import UpdateRecord

_I = np.eye(IDX.dim)
# The matrix products of propagate and update are ndarray.dot: the same BLAS calls as ``@`` (the same bits,
# checked), at about half its per-call overhead on these small matrices.


class MeasurementModel(NamedTuple):
    """A linearised measurement: r ~= H dx + n, n ~ N(0, R); ``gate`` is the chi-square threshold on NIS."""

    sensor: str
    t_s: float
    residual: np.ndarray  # (k,)
    H: np.ndarray  # (k, IDX.dim)
    R: np.ndarray  # (k, k)
    gate: float


def rejected(sensor: str, t_s: float, reason: str, k: int = 0, gate: float = float("nan")) -> UpdateRecord:
    """Record of a measurement refused before any innovation was formed."""
    return UpdateRecord(sensor, t_s, False, reason, np.full(k, np.nan), np.full((k, k), np.nan), float("nan"), gate)


class StateHelper:
    """Propagates, updates, clones and resets (x, P); counts covariance repairs in ``repairs``."""

    def __init__(
        self,
        imu: ImuNoiseConfig,
        min_eigenvalue: float,
        baro_bias_random_walk: float = 0.0,
        gps_bias_sigma_m: float = 0.0,
        gps_bias_tau_s: float = math.inf,
        vo_scale_random_walk: float = 0.0,
    ) -> None:
        """``gps_bias_sigma_m``/``gps_bias_tau_s``: the GPS-error state's Gauss-Markov process (0/inf: off);
        ``vo_scale_random_walk``: 1/sqrt(s) of the VO-scale state (0: constant)."""
        self.g_n = np.array([0.0, 0.0, imu.gravity_m_s2])
        self._jac = ErrorJacobians(
            imu.gyroscope_noise_density,
            imu.accelerometer_noise_density,
            imu.gyroscope_random_walk,
            imu.accelerometer_random_walk,
            baro_bias_random_walk,
            gps_bias_sigma_m,
            gps_bias_tau_s,
            vo_scale_random_walk,
        )
        self._P_I = np.eye(self._jac.JL.shape[1])  # diag(P, I): the top-left block is overwritten per step
        self._P_top = self._P_I[: IDX.dim, : IDX.dim]
        self._JL_T = self._jac.JL.T
        self._min_eig = min_eigenvalue
        self.repairs = 0

    def propagate(
        self,
        x: NavState,
        P: np.ndarray,
        gyro_b: np.ndarray,
        accel_b: np.ndarray,
        dt: float,
        t_new: float | None = None,
    ) -> tuple[NavState, np.ndarray]:
        """Nominal step (Eq. 18) and P' = J P J^T + J_W Q J_W^T (Eq. 22-25, 27-29); the clone stays put."""
        jac = self._jac
        x_new = jac.propagate(x, gyro_b, accel_b, dt, self.g_n, t_new)
        self._P_top[...] = P
        return x_new, jac.JL.dot(self._P_I).dot(self._JL_T)  # J P J^T + L L^T in two products

    def update(self, x: NavState, P: np.ndarray, m: MeasurementModel) -> tuple[NavState, np.ndarray, UpdateRecord]:
        """Chi-square gate, then K = P H^T S^-1, x [+] K r (Eq. 37) and Joseph-form P (Eq. 38)."""
        r, H, R = m.residual, m.H, m.R
        k = r.shape[0]
        if not (np.isfinite(r).all() and np.isfinite(H).all() and np.isfinite(R).all()):
            return x, P, rejected(m.sensor, m.t_s, "nan", k, m.gate)
        PHt = P.dot(H.T)
        S = H.dot(PHt) + R
        S = 0.5 * (S + S.T)
        try:
            S_inv = np.linalg.inv(S)
        except np.linalg.LinAlgError:
            return x, P, UpdateRecord(m.sensor, m.t_s, False, "singular", r, S, float("nan"), m.gate)
        nis = float(r @ S_inv @ r)
        if not (nis >= 0.0 and min(S.diagonal().tolist()) > 0.0):  # S = H P H^T + R must be positive definite
            return x, P, UpdateRecord(m.sensor, m.t_s, False, "singular", r, S, nis, m.gate)
        if not nis <= m.gate:
            return x, P, UpdateRecord(m.sensor, m.t_s, False, "chi2", r, S, nis, m.gate)
        K = PHt.dot(S_inv)
        x_new = retract(x, K.dot(r))
        IKH = _I - K.dot(H)
        P_new = IKH.dot(P).dot(IKH.T) + K.dot(R).dot(K.T)
        return x_new, self.ensure_spd(P_new), UpdateRecord(m.sensor, m.t_s, True, "ok", r, S, nis, m.gate)

    def clone(self, x: NavState, P: np.ndarray) -> tuple[NavState, np.ndarray]:
        """Stochastic cloning (Sec. 4.3): (p_nl, theta_nl) := (p_nb, theta_nb), covariance blocks copied."""
        P_new = P.copy()
        P_new[IDX.clone, :] = P_new[IDX.pose, :]
        P_new[:, IDX.clone] = P_new[:, IDX.pose]
        return x._replace(p_nl=x.p_nb.copy(), R_nl=x.R_nb.copy(), t_clone_s=x.t_s), P_new

    def reset(
        self, x_new: NavState, P: np.ndarray, U: np.ndarray, cov: np.ndarray, G: np.ndarray | None = None
    ) -> tuple[NavState, np.ndarray]:
        """Reset the error-state directions ``U`` (IDX.dim x k, orthonormal columns) to fresh covariance ``cov``.

        The reset error along U is G dx + n, n ~ N(0, cov) (G: k x IDX.dim, default 0): P' = A P A^T +
        U cov U^T with A = I - U U^T + U G. With G = 0 the reset directions lose all correlation and carry
        ``cov``; everything orthogonal to them is untouched.
        """
        A = _I - U @ U.T
        if G is not None:
            A = A + U @ G
        return x_new, self.ensure_spd(A @ P @ A.T + U @ cov @ U.T)

    def ensure_spd(self, P: np.ndarray) -> np.ndarray:
        """Symmetrise and check positive semi-definiteness; clip bad eigenvalues to the floor (counted).

        P is singular right after cloning by construction (Eq. 30), so the test factorises P + eps I with
        eps = 1e-9 max(diag P): it fails only for eigenvalues clearly below zero.
        """
        P = 0.5 * (P + P.T)
        eps = 1e-9 * float(P.diagonal().max())
        try:
            np.linalg.cholesky(P + eps * _I)
            return P
        except np.linalg.LinAlgError:
            self.repairs += 1
        vals, vecs = np.linalg.eigh(P)
        return (vecs * np.maximum(vals, self._min_eig)) @ vecs.T
