"""The EKF state: nominal values (``NavState``) and the named error-state layout of Eq. 19, 20 and 26.

Names (the frame convention of ``measurements``): a pose quantity names both frames, ``p_nb`` the body
(IMU) origin in nav (NED), ``R_nb`` body -> nav; a free vector names the frame it is expressed in, so
``v_b`` is the body's velocity relative to nav expressed in body (``v_n = R_nb @ v_b``, Eq. 19). ``l`` is the
cloned (delayed) body frame: ``p_nl``/``R_nl``. An ``IDX`` slot is named after the field it perturbs, a
rotation ``R_ab`` by its error ``theta_ab``, without the unit suffix (``IDX.b_baro`` for ``b_baro_m``).

Error state (21, Eq. 26): ``(p_nb, theta_nb, v_b, b_g, b_a, p_nl, theta_nl)``, plus three optional slots beyond
the paper, each inert (zero covariance) unless switched on: the barometer bias ``b_baro`` (``baro.bias_state``),
the north/east GPS position error ``b_gps`` (``gps.bias_state``, first-order Gauss-Markov) and the VO's
translation scale error ``s_vo`` (``vo.scale_state``, a random walk: the VO measures (1 + s_vo) times the
true translation). ``theta_nb`` is the body-frame rotation error, R_nb = R_nb_hat exp([theta_nb]x) (Eq. 20), and
likewise ``theta_nl``; ``b_g``/``b_a`` are the bias errors. Slice through ``IDX`` only, never with raw indices.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from estimator.rotation import exp_so3
from measurements import so3


class _Index:
    """Named slices of the error state: Eq. 26 (21) plus the optional baro-bias, GPS-error and VO-scale slots."""

    __slots__ = ()
    p_nb = slice(0, 3)
    theta_nb = slice(3, 6)
    v_b = slice(6, 9)
    b_g = slice(9, 12)
    b_a = slice(12, 15)
    p_nl = slice(15, 18)
    theta_nl = slice(18, 21)
    b_baro = slice(21, 22)  # optional barometer height bias (beyond the paper)
    b_gps = slice(22, 24)  # optional GPS position error, north/east (beyond the paper)
    s_vo = slice(24, 25)  # optional VO translation scale error (beyond the paper)
    core = slice(0, 15)  # S of Eq. 19
    clone = slice(15, 21)  # (p_nl, theta_nl)
    pose = np.r_[0:6]  # (p_nb, theta_nb): the block that is cloned
    dim = 25
    core_dim = 15


IDX = _Index()


def _read_only(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


# The default of NavState.b_gps_m: a NamedTuple default is one object shared by every state, so it is read-only
# (an in-place change raises instead of changing every state's estimate).
_ZERO_NE_M = _read_only(np.zeros(2))


class NavPose(NamedTuple):
    """A body pose in nav: position (3,) m and attitude (3, 3) body -> nav (the pseudo-absolute VO chain)."""

    p_nb: np.ndarray
    R_nb: np.ndarray


class GpsRecovery(NamedTuple):
    """Book-keeping of the GPS recovery policy (part of the state, so that re-integration replays it)."""

    rejections: int = 0  # consecutive chi-square rejections of trusted fixes
    last_accept_t_s: float = -np.inf  # time of the last accepted fix (or of initialisation)
    armed: bool = False  # the streak began after an outage: it may end in a reset


class NavState(NamedTuple):
    """Nominal state at ``t_s`` (arrays are never modified in place: a new NavState per step)."""

    t_s: float
    p_nb: np.ndarray  # (3,) body (IMU) origin in nav, m
    R_nb: np.ndarray  # (3, 3) body -> nav
    v_b: np.ndarray  # (3,) velocity of the body in nav, expressed in body, m/s
    b_g: np.ndarray  # (3,) gyro bias estimate, rad/s
    b_a: np.ndarray  # (3,) accelerometer bias estimate, m/s^2
    p_nl: np.ndarray  # (3,) cloned body origin in nav, m
    R_nl: np.ndarray  # (3, 3) cloned body -> nav
    t_clone_s: float  # time of the clone
    omega_b: np.ndarray  # (3,) bias-corrected angular rate of the last IMU sample, rad/s
    T_vo: NavPose | None = None  # body pose of the pseudo-absolute VO chain (vo.mode pseudo_absolute)
    gps: GpsRecovery = GpsRecovery()  # GPS recovery policy book-keeping
    b_baro_m: float = 0.0  # barometer height bias estimate (optional state)
    b_gps_m: np.ndarray = _ZERO_NE_M  # (2,) GPS position error estimate north/east, m (optional state)
    s_vo: float = 0.0  # VO translation scale error (optional state): measured = (1 + s_vo) true

    @property
    def height_m(self) -> float:
        """Height of the body above the nav origin (the first GPS fix), m: minus the NED down coordinate."""
        return -float(self.p_nb[2])

    @property
    def v_n(self) -> np.ndarray:
        return self.R_nb @ self.v_b


def retract(x: NavState, dx: np.ndarray) -> NavState:
    """x [+] dx: additive for vectors, right-multiplied for rotations (Eq. 20); biases absorb their errors."""
    d = dx.tolist()
    return NavState(
        x.t_s,
        x.p_nb + dx[IDX.p_nb],
        x.R_nb.dot(exp_so3(*d[IDX.theta_nb])),  # ndarray.dot: @'s BLAS call, less overhead
        x.v_b + dx[IDX.v_b],
        x.b_g + dx[IDX.b_g],
        x.b_a + dx[IDX.b_a],
        x.p_nl + dx[IDX.p_nl],
        x.R_nl.dot(exp_so3(*d[IDX.theta_nl])),
        x.t_clone_s,
        x.omega_b - dx[IDX.b_g],  # the last rate, re-corrected with the new gyro bias
        x.T_vo,
        x.gps,
        x.b_baro_m + d[IDX.b_baro.start],
        x.b_gps_m + dx[IDX.b_gps],
        x.s_vo + d[IDX.s_vo.start],
    )


def local(x: NavState, y: NavState) -> np.ndarray:
    """y [-] x, the inverse of :func:`retract` (used by the numerical-Jacobian tests)."""
    dx = np.empty(IDX.dim)
    dx[IDX.p_nb] = y.p_nb - x.p_nb
    dx[IDX.theta_nb] = so3.log(x.R_nb.T @ y.R_nb)
    dx[IDX.v_b] = y.v_b - x.v_b
    dx[IDX.b_g] = y.b_g - x.b_g
    dx[IDX.b_a] = y.b_a - x.b_a
    dx[IDX.p_nl] = y.p_nl - x.p_nl
    dx[IDX.theta_nl] = so3.log(x.R_nl.T @ y.R_nl)
    dx[IDX.b_baro] = y.b_baro_m - x.b_baro_m
    dx[IDX.b_gps] = y.b_gps_m - x.b_gps_m
    dx[IDX.s_vo] = y.s_vo - x.s_vo
    return dx
