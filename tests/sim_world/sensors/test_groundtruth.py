"""Ground truth: rate, interpolation of the trace and of the IMU's true biases."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation
from sensor_traces import R_WB_LEVEL_NORTH, circle_trace

from sim_world.rng import stream
from sim_world.sensors.geodetic import GeodeticOrigin
from sim_world.sensors.groundtruth import make_ground_truth
from sim_world.sensors.imu import ImuModel
from sim_world.sensors.presets import load_sensor_config


def test_ground_truth_at_200_hz_matches_the_analytic_motion_and_the_imu_biases() -> None:
    radius, speed = 50.0, 10.0
    trace = circle_trace(10.0, 500.0, radius_m=radius, speed_m_s=speed)
    imu = ImuModel(load_sensor_config("imu", "consumer_mems")).simulate(trace, stream(1, "imu"))
    origin = GeodeticOrigin(lat_deg=47.0, lon_deg=8.0, height_m=500.0)
    gt = make_ground_truth(trace, imu, rate_hz=200.0, origin=origin)

    np.testing.assert_allclose(gt.t_s, np.arange(2001) * 0.005, atol=1e-12)
    th = speed / radius * gt.t_s
    np.testing.assert_allclose(gt.p_wb_m[:, :2], radius * np.column_stack([np.cos(th), np.sin(th)]), atol=1e-3)
    R_true = Rotation.from_rotvec(np.outer(th, [0.0, 0.0, 1.0])).as_matrix() @ R_WB_LEVEL_NORTH
    np.testing.assert_allclose(gt.R_wb, R_true, atol=1e-9)
    np.testing.assert_allclose(gt.f_b_m_s2[:, 2], -9.80665, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(gt.v_w_m_s, axis=1), speed, rtol=1e-4)
    # biases: equal to the IMU's at the IMU times, in between interpolated
    at_imu = np.searchsorted(gt.t_s, imu.t_s[imu.t_s <= gt.t_s[-1]] - 1e-9)
    np.testing.assert_allclose(gt.b_g_rad_s[at_imu], imu.b_g_rad_s[: at_imu.shape[0]], atol=1e-15)
    np.testing.assert_allclose(gt.b_a_m_s2[at_imu], imu.b_a_m_s2[: at_imu.shape[0]], atol=1e-15)
    assert (gt.origin_lat_deg, gt.origin_lon_deg, gt.origin_height_m) == (47.0, 8.0, 500.0)
