"""The EKF state: nominal values (``NavState``) and the named error-state layout of Eq. 19, 20 and 26.

Error state (21, Eq. 26): ``(p, dtheta, v_b, dbg, dba, p_l, dtheta_l)``, plus three optional slots beyond the
paper, each inert (zero covariance) unless switched on: the barometer bias ``b_baro`` (``baro.bias_state``),
the north/east GPS position error ``b_gps`` (``gps.bias_state``, first-order Gauss-Markov) and the VO's
translation scale error ``s_vo`` (``vo.scale_state``, a random walk: the VO measures (1 + s_vo) times the
true translation).
Position ``p`` is the body (IMU) origin in nav (NED), ``dtheta`` the body-frame rotation error with
R = R_hat exp([dtheta]x) (Eq. 20), ``v_b`` the body-frame velocity (Eq. 19), ``dbg``/``dba`` the bias errors,
``p_l``/``dtheta_l`` the cloned delayed pose. Slice through ``IDX`` only, never with raw indices.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from estimator.rotation import exp_so3
from measurements import so3


class _Index:
    """Named slices of the error state: Eq. 26 (21) plus the optional baro-bias, GPS-error and VO-scale slots."""

    __slots__ = ()
    p = slice(0, 3)
    theta = slice(3, 6)
    v = slice(6, 9)
    bg = slice(9, 12)
    ba = slice(12, 15)
    p_l = slice(15, 18)
    theta_l = slice(18, 21)
    b_baro = slice(21, 22)  # optional barometer height bias (beyond the paper)
    b_gps = slice(22, 24)  # optional GPS position error, north/east (beyond the paper)
    s_vo = slice(24, 25)  # optional VO translation scale error (beyond the paper)
    core = slice(0, 15)  # S of Eq. 19
    clone = slice(15, 21)  # (p_l, dtheta_l)
    pose = np.r_[0:6]  # (p, dtheta): the block that is cloned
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

    p_n: np.ndarray
    R_nb: np.ndarray


class GpsRecovery(NamedTuple):
    """Book-keeping of the GPS recovery policy (part of the state, so that re-integration replays it)."""

    rejections: int = 0  # consecutive chi-square rejections of trusted fixes
    last_accept_t_s: float = -np.inf  # time of the last accepted fix (or of initialisation)
    armed: bool = False  # the streak began after an outage: it may end in a reset


class NavState(NamedTuple):
    """Nominal state at ``t_s`` (arrays are never modified in place: a new NavState per step)."""

    t_s: float
    p_n: np.ndarray  # (3,) IMU position in nav, m
    R_nb: np.ndarray  # (3, 3) body -> nav
    v_b: np.ndarray  # (3,) velocity in body, m/s
    b_g: np.ndarray  # (3,) gyro bias estimate, rad/s
    b_a: np.ndarray  # (3,) accelerometer bias estimate, m/s^2
    p_l: np.ndarray  # (3,) cloned position
    R_l: np.ndarray  # (3, 3) cloned attitude
    t_clone_s: float  # time of the clone
    omega_b: np.ndarray  # (3,) bias-corrected angular rate of the last IMU sample, rad/s
    T_vo: NavPose | None = None  # body pose of the pseudo-absolute VO chain (vo.mode pseudo_absolute)
    gps: GpsRecovery = GpsRecovery()  # GPS recovery policy book-keeping
    b_baro_m: float = 0.0  # barometer height bias estimate (optional state)
    b_gps_m: np.ndarray = _ZERO_NE_M  # (2,) GPS position error estimate north/east, m (optional state)
    s_vo: float = 0.0  # VO translation scale error (optional state): measured = (1 + s_vo) true

    @property
    def v_n(self) -> np.ndarray:
        return self.R_nb @ self.v_b


def retract(x: NavState, dx: np.ndarray) -> NavState:
    """x [+] dx: additive for vectors, right-multiplied for rotations (Eq. 20); biases absorb their errors."""
    d = dx.tolist()
    return NavState(
        x.t_s,
        x.p_n + dx[IDX.p],
        x.R_nb @ exp_so3(*d[IDX.theta]),
        x.v_b + dx[IDX.v],
        x.b_g + dx[IDX.bg],
        x.b_a + dx[IDX.ba],
        x.p_l + dx[IDX.p_l],
        x.R_l @ exp_so3(*d[IDX.theta_l]),
        x.t_clone_s,
        x.omega_b - dx[IDX.bg],  # the last rate, re-corrected with the new gyro bias
        x.T_vo,
        x.gps,
        x.b_baro_m + d[IDX.b_baro.start],
        x.b_gps_m + dx[IDX.b_gps],
        x.s_vo + d[IDX.s_vo.start],
    )


def local(x: NavState, y: NavState) -> np.ndarray:
    """y [-] x, the inverse of :func:`retract` (used by the numerical-Jacobian tests)."""
    dx = np.empty(IDX.dim)
    dx[IDX.p] = y.p_n - x.p_n
    dx[IDX.theta] = so3.log(x.R_nb.T @ y.R_nb)
    dx[IDX.v] = y.v_b - x.v_b
    dx[IDX.bg] = y.b_g - x.b_g
    dx[IDX.ba] = y.b_a - x.b_a
    dx[IDX.p_l] = y.p_l - x.p_l
    dx[IDX.theta_l] = so3.log(x.R_l.T @ y.R_l)
    dx[IDX.b_baro] = y.b_baro_m - x.b_baro_m
    dx[IDX.b_gps] = y.b_gps_m - x.b_gps_m
    dx[IDX.s_vo] = y.s_vo - x.s_vo
    return dx
