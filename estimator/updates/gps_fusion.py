"""GPS fusion: north/east position and velocity of the antenna (Eq. 39-40), the gated update and the reset to a
fix. When to fuse, reject or reset (health, the recovery policy, its timeouts) is ``gps_control``'s
(PX4 EKF2's ``gps_fusion`` / ``gps_control`` split).

Deviation from Eq. 40: the velocity row's attitude block is -R [v_b + w x t_bg]x (Eq. 40 drops the lever
arm term), and its gyro-bias block is R [t_bg]x (Eq. 40 prints [t_ig]x without R; DESIGN.md §5).

Beyond the paper, the optional GPS-error state b (north/east, ``gps.bias_state``) enters the position rows:
z_p = p + R t_bg + b (Eq. 39 + b, H_b = I). With it off, b and its covariance stay zero and nothing changes.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pymap3d

from estimator.rotation import cross
from estimator.state import IDX, NavState
from estimator.state_helper import MeasurementModel, StateHelper
from measurements import GpsFix, UpdateRecord
from measurements.so3 import skew

_NE = slice(0, 2)


class GpsObservation(NamedTuple):
    """A fix turned into nav-frame antenna position/velocity with its 1-sigmas (built once, on arrival)."""

    t_s: float
    p_ng: np.ndarray  # (3,) GPS antenna (g, as in t_bg) in nav, m
    v_n: np.ndarray  # (3,) antenna velocity, nav, m/s
    sigma_p_m: float  # per horizontal axis
    sigma_v_m_s: float  # per horizontal axis
    trusted: bool  # good enough to count towards the recovery reset (gps_control decides)


def antenna_observation(
    fix: GpsFix, origin: tuple[float, float, float], sigmas: tuple[float, float], trusted: bool
) -> GpsObservation:
    """Antenna position in nav NED about ``origin`` (lat, lon, h) via pymap3d (WGS84)."""
    n, e, d = pymap3d.geodetic2ned(fix.lat_deg, fix.lon_deg, fix.height_m, *origin)
    return GpsObservation(fix.t_s, np.array([n, e, d]), np.asarray(fix.v_ned_m_s, float), *sigmas, trusted)


def predict_antenna(x: NavState, t_bg_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 39 (+ b): measured antenna position p + R t_bg + (b_n, b_e, 0) and velocity R (v_b + w x t_bg) in nav."""
    R = x.R_nb
    z_p = x.p_nb + R.dot(t_bg_m)  # ndarray.dot: the BLAS calls of @ with less per-call overhead
    z_p[_NE] += x.b_gps_m
    return z_p, R.dot(_antenna_velocity_b(x, t_bg_m))


def _antenna_velocity_b(x: NavState, t_bg_m: np.ndarray) -> np.ndarray:
    return x.v_b + cross(x.omega_b, t_bg_m)


def gps_model(x: NavState, obs: GpsObservation, t_bg_m: np.ndarray, gate: float) -> MeasurementModel:
    """Residual z - h(x) and H of Eq. 40 (plus H_b = I for the GPS-error state), rows (p_n, p_e, v_n, v_e)."""
    R = x.R_nb
    z_p, z_v = predict_antenna(x, t_bg_m)
    H = np.zeros((4, IDX.dim))
    H[0:2, IDX.p_nb] = np.eye(3)[_NE]
    H[0:2, IDX.b_gps] = np.eye(2)
    H[0:2, IDX.theta_nb] = -R.dot(skew(t_bg_m))[_NE]
    H[2:4, IDX.theta_nb] = -R.dot(skew(_antenna_velocity_b(x, t_bg_m)))[_NE]
    H[2:4, IDX.v_b] = R[_NE]
    H[2:4, IDX.b_g] = R.dot(skew(t_bg_m))[_NE]
    r = np.concatenate([obs.p_ng[_NE] - z_p[_NE], obs.v_n[_NE] - z_v[_NE]])
    Rm = np.diag([obs.sigma_p_m**2] * 2 + [obs.sigma_v_m_s**2] * 2)
    return MeasurementModel("gps", obs.t_s, r, H, Rm, gate)


def fuse_gps(
    helper: StateHelper, x: NavState, P: np.ndarray, obs: GpsObservation, t_bg_m: np.ndarray, gate: float
) -> tuple[NavState, np.ndarray, UpdateRecord]:
    """The gated update with ``obs`` (Eq. 39-40 through the state helper's chi-square gate ``gate``)."""
    return helper.update(x, P, gps_model(x, obs, t_bg_m, gate))


def reset_to_gps(
    helper: StateHelper, x: NavState, P: np.ndarray, obs: GpsObservation, t_bg_m: np.ndarray
) -> tuple[NavState, np.ndarray]:
    """PX4-style reset: north/east position and velocity taken from the fix, with the fix's covariance.

    The reset directions are p_n, p_e and the body-frame velocity directions R^T e_n, R^T e_e; the
    clone is re-set afterwards (the jump is not a relative motion), so one VO frame is lost. The position is
    the fix minus the GPS-error estimate b, so its new error is -(db + white): covariance P_bb + sigma^2 and
    correlation -P_b. with everything b is correlated with (zero when the GPS-error state is off).
    """
    R = x.R_nb
    z_p, z_v = predict_antenna(x, t_bg_m)
    p_new = x.p_nb.copy()
    p_new[_NE] += obs.p_ng[_NE] - z_p[_NE]
    v_n = R @ x.v_b
    v_n[_NE] += obs.v_n[_NE] - z_v[_NE]
    U = np.zeros((IDX.dim, 4))
    U[IDX.p_nb, 0:2] = np.eye(3)[:, _NE]
    U[IDX.v_b, 2:4] = R.T[:, _NE]
    cov = np.diag([obs.sigma_p_m**2] * 2 + [obs.sigma_v_m_s**2] * 2)
    G = np.zeros((4, IDX.dim))
    G[0:2, IDX.b_gps] = -np.eye(2)
    x_reset, P_reset = helper.reset(x._replace(p_nb=p_new, v_b=R.T @ v_n), P, U, cov, G)
    return helper.clone(x_reset, P_reset)
