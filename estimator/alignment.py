"""Initial state: roll and pitch from the IMU at rest (Sec. 5.2), heading from the config, position from
the first GPS fix (the nav origin is that fix, so the IMU starts at -R t_bg), and P(0) of Eq. 30."""

from __future__ import annotations

import math

import numpy as np

from estimator.config import InitConfig
from estimator.state import IDX, GpsRecovery, NavState
from measurements import so3

_P_NE = slice(IDX.p_nb.start, IDX.p_nb.start + 2)  # north/east position


def roll_pitch_from_specific_force(f_b: np.ndarray) -> tuple[float, float]:
    """At rest f_b = -R^T g_n (FRD, NED): roll = atan2(-f_y, -f_z), pitch = atan2(f_x, |f_yz|)."""
    fx, fy, fz = (float(v) for v in f_b)
    return math.atan2(-fy, -fz), math.atan2(fx, math.hypot(fy, fz))


def initial_state(
    t_s: float,
    gyro_mean_b: np.ndarray,
    accel_mean_b: np.ndarray,
    t_bg_m: np.ndarray,
    h_acc_m: float,
    cfg: InitConfig,
    baro_bias_sigma_m: float = 0.0,
    gps_bias_sigma_m: float = 0.0,
    vo_scale_sigma: float = 0.0,
) -> tuple[NavState, np.ndarray]:
    """NavState at rest at ``t_s`` and its covariance P(0) (Eq. 30: the clone is the current pose).

    ``baro_bias_sigma_m`` > 0 switches the optional barometer-bias slot on (zero: inert). ``gps_bias_sigma_m`` > 0
    switches the GPS-error slot on: the first fix is the nav origin, so with fix = antenna + b + w the position
    error is -(b + w): b starts at 0 with its stationary variance and covariance -sigma_b^2 with p (north/east),
    and the horizontal position sigma is at least sigma_b. ``vo_scale_sigma`` > 0 switches the VO-scale slot on
    (the scale error starts at 0 with that sigma)."""
    roll, pitch = roll_pitch_from_specific_force(accel_mean_b)
    yaw = math.radians(cfg.heading_deg + cfg.heading_error_deg)
    R = so3.R_from_euler_zyx(roll, pitch, yaw)
    p = -R @ t_bg_m
    b_g = np.asarray(gyro_mean_b, float).copy() if cfg.gyro_bias_from_rest else np.zeros(3)
    x = NavState(t_s, p, R, np.zeros(3), b_g, np.zeros(3), p.copy(), R.copy(), t_s, np.zeros(3))
    x = x._replace(gps=GpsRecovery(last_accept_t_s=t_s))  # the first fix made the nav origin
    P = np.zeros((IDX.dim, IDX.dim))
    s_h = max(cfg.sigma_p_m, h_acc_m, gps_bias_sigma_m)
    P[IDX.p_nb, IDX.p_nb] = np.diag([s_h**2, s_h**2, cfg.sigma_p_m**2])
    b2 = gps_bias_sigma_m**2 * np.eye(2)
    P[IDX.b_gps, IDX.b_gps] = b2
    P[IDX.b_gps, _P_NE] = P[_P_NE, IDX.b_gps] = -b2
    rp, yw = math.radians(cfg.sigma_roll_pitch_deg), math.radians(cfg.sigma_yaw_deg)
    P[IDX.theta_nb, IDX.theta_nb] = R.T @ np.diag([rp**2, rp**2, yw**2]) @ R  # nav-frame sigmas -> body (Remark 1)
    P[IDX.v_b, IDX.v_b] = cfg.sigma_v_m_s**2 * np.eye(3)
    P[IDX.b_g, IDX.b_g] = cfg.sigma_bg_rad_s**2 * np.eye(3)
    P[IDX.b_a, IDX.b_a] = cfg.sigma_ba_m_s2**2 * np.eye(3)
    P[IDX.b_baro, IDX.b_baro] = baro_bias_sigma_m**2
    P[IDX.s_vo, IDX.s_vo] = vo_scale_sigma**2
    P[IDX.clone, :] = P[IDX.pose, :]
    P[:, IDX.clone] = P[:, IDX.pose]
    return x, P
