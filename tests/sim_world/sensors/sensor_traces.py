"""Physics traces for the sensor tests: at rest on the ground, and an analytic level circle."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from measurements.so3 import R_NED_ENU
from sim_world.truth import PhysicsTrace

R_WB_LEVEL_NORTH = R_NED_ENU  # FRD body level, nose north: x_b -> north, y_b -> east, z_b -> down


def static_trace(duration_s: float, rate_hz: float, rotor_speed_rad_s: float = 0.0) -> PhysicsTrace:
    """At rest, level, nose north, at the world origin; all rotors at ``rotor_speed_rad_s``."""
    n = round(duration_s * rate_hz) + 1
    zeros = np.zeros((n, 3))
    return PhysicsTrace(
        dt_s=1.0 / rate_hz,
        t_s=np.arange(n) / rate_hz,
        p_w_m=zeros.copy(),
        R_wb=np.broadcast_to(R_WB_LEVEL_NORTH, (n, 3, 3)),
        v_w_m_s=zeros.copy(),
        a_w_m_s2=zeros.copy(),
        omega_b_rad_s=zeros.copy(),
        rotor_speed_rad_s=np.full((n, 4), float(rotor_speed_rad_s)),
    )


def circle_trace(
    duration_s: float,
    rate_hz: float,
    radius_m: float = 50.0,
    speed_m_s: float = 10.0,
    height_m: float = 30.0,
    rotor_speed_rad_s: float = 500.0,
) -> PhysicsTrace:
    """Level counter-clockwise circle about the origin, nose along the velocity; exact derivatives."""
    n = round(duration_s * rate_hz) + 1
    t = np.arange(n) / rate_hz
    w = speed_m_s / radius_m
    th = w * t
    c, s = np.cos(th), np.sin(th)
    p = np.column_stack([radius_m * c, radius_m * s, np.full(n, height_m)])
    v = np.column_stack([-speed_m_s * s, speed_m_s * c, np.zeros(n)])
    a = np.column_stack([-radius_m * w * w * c, -radius_m * w * w * s, np.zeros(n)])
    # Heading: yaw about world up by th, starting nose north (the velocity direction at t = 0).
    R_wb = Rotation.from_rotvec(np.outer(th, [0.0, 0.0, 1.0])).as_matrix() @ R_WB_LEVEL_NORTH
    omega_b = np.einsum("nji,j->ni", R_wb, np.array([0.0, 0.0, w]))
    return PhysicsTrace(
        dt_s=1.0 / rate_hz,
        t_s=t,
        p_w_m=p,
        R_wb=R_wb,
        v_w_m_s=v,
        a_w_m_s2=a,
        omega_b_rad_s=omega_b,
        rotor_speed_rad_s=np.full((n, 4), float(rotor_speed_rad_s)),
    )
