"""Ground truth track: the IMU's true pose, velocity, rates, specific force and biases at truth rate."""

from __future__ import annotations

import numpy as np

from measurements import GroundTruthTrack
from sim_world.sensors.geodetic import GeodeticOrigin
from sim_world.sensors.imu import ImuStream
from sim_world.sensors.sampling import clock_times, kinematics_at
from sim_world.truth import PhysicsTrace


def make_ground_truth(
    trace: PhysicsTrace, imu_stream: ImuStream, rate_hz: float = 200.0, origin: GeodeticOrigin | None = None
) -> GroundTruthTrack:
    """Truth at times k / rate_hz (world ENU, body FRD); biases interpolated from the IMU times.

    Before the first IMU sample the biases are held at their first value.
    """
    if rate_hz <= 0:
        raise ValueError(f"ground truth rate_hz: {rate_hz} must be positive")
    origin = GeodeticOrigin() if origin is None else origin
    t = clock_times(trace, rate_hz)
    kin = kinematics_at(trace, t)

    def bias_at(b: np.ndarray) -> np.ndarray:
        return np.column_stack([np.interp(t, imu_stream.t_s, b[:, j]) for j in range(3)])

    return GroundTruthTrack(
        t_s=t,
        p_wb_m=kin.p_w_m,
        R_wb=kin.R_wb,
        v_w_m_s=kin.v_w_m_s,
        omega_b_rad_s=kin.omega_b_rad_s,
        f_b_m_s2=kin.f_b_m_s2,
        b_g_rad_s=bias_at(imu_stream.b_g_rad_s),
        b_a_m_s2=bias_at(imu_stream.b_a_m_s2),
        origin_lat_deg=origin.lat_deg,
        origin_lon_deg=origin.lon_deg,
        origin_height_m=origin.height_m,
    )
