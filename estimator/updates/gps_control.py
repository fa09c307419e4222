"""GPS control: whether and how a fix is fused (PX4 EKF2's ``gps_control`` beside ``gps_fusion``).

Health (Sec. 4.4): a fix with too few satellites is not used; the reported accuracies, floored, are inflated
by good_sats/num_sats. Recovery policy, beyond the paper: after an outage a drifted state makes the returning
fixes fail the gate for ever, so a streak of rejected trusted fixes ends in a reset to GPS (timeouts
``recovery_min_outage_s``, ``recovery_lockout_s``). The measurement model, the gated update and the reset's
arithmetic are ``gps_fusion``'s.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from estimator.config import GpsConfig
from estimator.state import GpsRecovery, NavState
from estimator.state_helper import StateHelper
from estimator.updates.gps_fusion import GpsObservation, antenna_observation, fuse_gps, reset_to_gps
from measurements import GpsFix, UpdateRecord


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


def gps_observation(
    fix: GpsFix, origin: tuple[float, float, float], sigmas: tuple[float, float], cfg: GpsConfig
) -> GpsObservation:
    """The fix in nav (``gps_fusion.antenna_observation``), marked trusted when it is good enough to count
    towards the recovery reset (``recovery_max_h_acc_m``, ``good_sats``)."""
    trusted = fix.h_acc_m <= cfg.recovery_max_h_acc_m and fix.num_sats >= cfg.good_sats
    return antenna_observation(fix, origin, sigmas, trusted)


def update_gps(
    helper: StateHelper, x: NavState, P: np.ndarray, obs: GpsObservation, cfg: GpsConfig, gate: float
) -> tuple[NavState, np.ndarray, UpdateRecord]:
    """Gated GPS update (``gps_fusion.fuse_gps``), with the recovery reset of ``GpsConfig`` (beyond the paper).

    A drifted state after a long outage makes the returning fixes fail the 0.95 gate for ever. A streak of
    ``recovery_rejections`` trusted fixes that began ``recovery_min_outage_s`` or more after the last accepted
    one ends in a reset to GPS; a multipath jump, which starts right after accepted fixes, is only rejected,
    unless the rejections last ``recovery_lockout_s``: then the state, not GPS, is what went wrong.
    """
    t_bg = np.asarray(cfg.t_bg_m, float)
    x_new, P_new, rec = fuse_gps(helper, x, P, obs, t_bg, gate)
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
