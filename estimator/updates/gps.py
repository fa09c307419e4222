"""GPS update on north/east position and velocity of the antenna (Eq. 39-40), GPS health (Sec. 4.4) and
the recovery reset after an outage (beyond the paper).

Deviation from Eq. 40: the velocity row's attitude block is -R [v_b + w x t_bg]x (Eq. 40 drops the lever
arm term), and its gyro-bias block is R [t_bg]x (Eq. 40 prints [t_ig]x without R; DESIGN.md §5).

Beyond the paper, the optional GPS-error state b (north/east, ``gps.bias_state``) enters the position rows:
z_p = p + R t_bg + b (Eq. 39 + b, H_b = I). With it off, b and its covariance stay zero and nothing changes.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np
import pymap3d

from estimator.config import GpsConfig
from estimator.rotation import cross
from estimator.state import IDX, GpsRecovery, NavState
from estimator.state_helper import MeasurementModel, StateHelper
from measurements import GpsFix, UpdateRecord
from measurements.so3 import skew

_NE = slice(0, 2)


class GpsObservation(NamedTuple):
    """A fix turned into nav-frame antenna position/velocity with its 1-sigmas (built once, on arrival)."""

    t_s: float
    p_ant_n: np.ndarray  # (3,) antenna in nav, m
    v_n: np.ndarray  # (3,) m/s
    sigma_p_m: float  # per horizontal axis
    sigma_v_m_s: float  # per horizontal axis
    trusted: bool  # good enough to count towards the recovery reset


def gps_sigmas(fix: GpsFix, cfg: GpsConfig) -> tuple[float, float] | None:
    """Sec. 4.4 "GPS health": reported accuracies (floored), inflated by good_sats/num_sats; None if unhealthy.

    With the GPS-error state on, the position sigma is the white part only: sqrt(sigma^2 - bias_sigma_m^2),
    at least ``bias_white_floor_m`` (the state carries the time-correlated rest).
    """
    if fix.num_sats < cfg.min_sats:
        return None
    health = max(1.0, cfg.good_sats / max(fix.num_sats, 1))
    sigma_p = max(fix.h_acc_m, cfg.sigma_pos_floor_m) * health
    if cfg.bias_state:
        sigma_p = math.sqrt(max(sigma_p * sigma_p - cfg.bias_sigma_m**2, cfg.bias_white_floor_m**2))
    return sigma_p, max(fix.speed_acc_m_s, cfg.sigma_vel_floor_m_s) * health


def gps_observation(fix: GpsFix, origin: tuple[float, float, float], sigmas: tuple[float, float], cfg: GpsConfig):
    """Antenna position in nav NED about ``origin`` (lat, lon, h) via pymap3d (WGS84)."""
    n, e, d = pymap3d.geodetic2ned(fix.lat_deg, fix.lon_deg, fix.height_m, *origin)
    trusted = fix.h_acc_m <= cfg.recovery_max_h_acc_m and fix.num_sats >= cfg.good_sats
    return GpsObservation(fix.t_s, np.array([n, e, d]), np.asarray(fix.v_ned_m_s, float), *sigmas, trusted)


def predict_antenna(x: NavState, t_bg_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 39 (+ b): measured antenna position p + R t_bg + (b_n, b_e, 0) and velocity R (v_b + w x t_bg) in nav."""
    R = x.R_nb
    z_p = x.p_n + R @ t_bg_m
    z_p[_NE] += x.b_gps_m
    return z_p, R @ _antenna_velocity_b(x, t_bg_m)


def _antenna_velocity_b(x: NavState, t_bg_m: np.ndarray) -> np.ndarray:
    return x.v_b + cross(x.omega_b, t_bg_m)


def gps_model(x: NavState, obs: GpsObservation, t_bg_m: np.ndarray, gate: float) -> MeasurementModel:
    """Residual z - h(x) and H of Eq. 40 (plus H_b = I for the GPS-error state), rows (p_n, p_e, v_n, v_e)."""
    R = x.R_nb
    z_p, z_v = predict_antenna(x, t_bg_m)
    H = np.zeros((4, IDX.dim))
    H[0:2, IDX.p] = np.eye(3)[_NE]
    H[0:2, IDX.b_gps] = np.eye(2)
    H[0:2, IDX.theta] = -(R @ skew(t_bg_m))[_NE]
    H[2:4, IDX.theta] = -(R @ skew(_antenna_velocity_b(x, t_bg_m)))[_NE]
    H[2:4, IDX.v] = R[_NE]
    H[2:4, IDX.bg] = (R @ skew(t_bg_m))[_NE]
    r = np.concatenate([obs.p_ant_n[_NE] - z_p[_NE], obs.v_n[_NE] - z_v[_NE]])
    Rm = np.diag([obs.sigma_p_m**2] * 2 + [obs.sigma_v_m_s**2] * 2)
    return MeasurementModel("gps", obs.t_s, r, H, Rm, gate)


def update_gps(
    helper: StateHelper, x: NavState, P: np.ndarray, obs: GpsObservation, cfg: GpsConfig, gate: float
) -> tuple[NavState, np.ndarray, UpdateRecord]:
    """Gated GPS update, with the recovery reset of ``GpsConfig`` (beyond the paper).

    A drifted state after a long outage makes the returning fixes fail the 0.95 gate for ever. A streak of
    ``recovery_rejections`` trusted fixes that began ``recovery_min_outage_s`` or more after the last accepted
    one ends in a reset to GPS; a multipath jump, which starts right after accepted fixes, is only rejected,
    unless the rejections last ``recovery_lockout_s``: then the state, not GPS, is what went wrong.
    """
    t_bg = np.asarray(cfg.t_bg_m, float)
    x_new, P_new, rec = helper.update(x, P, gps_model(x, obs, t_bg, gate))
    if rec.accepted:
        return x_new._replace(gps=GpsRecovery(0, obs.t_s, False)), P_new, rec
    if rec.reason != "chi2" or not obs.trusted or cfg.recovery_rejections == 0:
        return x, P, rec
    g = x.gps
    armed = g.armed if g.rejections else obs.t_s - g.last_accept_t_s >= cfg.recovery_min_outage_s
    locked_out = obs.t_s - g.last_accept_t_s >= cfg.recovery_lockout_s
    if not (armed or locked_out) or g.rejections + 1 < cfg.recovery_rejections:
        return x._replace(gps=GpsRecovery(g.rejections + 1, g.last_accept_t_s, armed)), P, rec
    x_reset, P_reset = reset_to_gps(helper, x._replace(gps=GpsRecovery(0, obs.t_s, False)), P, obs, t_bg)
    return x_reset, P_reset, dataclasses.replace(rec, accepted=True, reason="reset")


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
    p_new = x.p_n.copy()
    p_new[_NE] += obs.p_ant_n[_NE] - z_p[_NE]
    v_n = R @ x.v_b
    v_n[_NE] += obs.v_n[_NE] - z_v[_NE]
    U = np.zeros((IDX.dim, 4))
    U[IDX.p, 0:2] = np.eye(3)[:, _NE]
    U[IDX.v, 2:4] = R.T[:, _NE]
    cov = np.diag([obs.sigma_p_m**2] * 2 + [obs.sigma_v_m_s**2] * 2)
    G = np.zeros((4, IDX.dim))
    G[0:2, IDX.b_gps] = -np.eye(2)
    x_reset, P_reset = helper.reset(x._replace(p_n=p_new, v_b=R.T @ v_n), P, U, cov, G)
    return helper.clone(x_reset, P_reset)
