"""Initial alignment (Sec. 5.2) and the initial covariance of Eq. 30."""

from __future__ import annotations

import math

import numpy as np

from estimator.alignment import initial_state, roll_pitch_from_specific_force
from estimator.bench import matching_config
from estimator.config import EkfConfig
from estimator.ekf import Ekf
from estimator.state import IDX
from estimator.synthetic import SyntheticConfig, generate
from measurements import so3
from measurements.config import load, merge, to_dict


def test_roll_pitch_from_gravity() -> None:
    for roll, pitch in [(0.0, 0.0), (0.3, -0.2), (-1.0, 0.7)]:
        R = so3.R_from_euler_zyx(roll, pitch, 1.2)
        f_b = -R.T @ np.array([0.0, 0.0, 9.81])
        r, p = roll_pitch_from_specific_force(f_b)
        assert math.isclose(r, roll, abs_tol=1e-12) and math.isclose(p, pitch, abs_tol=1e-12)


def test_initial_covariance_eq30_and_lever_arm() -> None:
    cfg = matching_config(SyntheticConfig())
    t_bg = np.array([0.1, 0.0, -0.2])
    x, P = initial_state(1.0, np.zeros(3), np.array([0.0, 0.0, -9.81]), t_bg, 2.0, cfg.init)
    np.testing.assert_allclose(x.p_nb + x.R_nb @ t_bg, 0.0, atol=1e-12)  # the antenna is at the nav origin
    np.testing.assert_array_equal(P[IDX.p_nl, IDX.p_nl], P[IDX.p_nb, IDX.p_nb])
    np.testing.assert_array_equal(P[IDX.p_nb, IDX.p_nl], P[IDX.p_nb, IDX.p_nb])
    np.testing.assert_array_equal(P[IDX.theta_nl, IDX.theta_nb], P[IDX.theta_nb, IDX.theta_nb])
    assert math.isclose(P[0, 0], 4.0) and math.isclose(P[2, 2], cfg.init.sigma_p_m**2)
    # heading sigma in nav is mapped into the body-frame error of Eq. 20 (Remark 1)
    P_th_n = x.R_nb @ P[IDX.theta_nb, IDX.theta_nb] @ x.R_nb.T
    assert math.isclose(math.sqrt(P_th_n[2, 2]), math.radians(cfg.init.sigma_yaw_deg), rel_tol=1e-9)
    assert np.linalg.eigvalsh(P).min() > -1e-12


def test_filter_initialises_from_rest_with_configured_heading_error() -> None:
    sc = SyntheticConfig(duration_s=1.5, seed=1)
    flight = generate(sc)
    cfg = load(EkfConfig, merge(to_dict(matching_config(sc)), {"init": {"heading_error_deg": 5.0}}))
    ekf = Ekf(cfg)
    for r in flight.records:
        ekf.process(r)
        if ekf.initialized:
            break
    x = ekf.state
    assert 1.0 <= x.t_s <= 1.01  # after alignment_s of IMU at rest
    roll, pitch, yaw = so3.euler_zyx_from_R(x.R_nb)
    i = np.searchsorted(flight.t_s, x.t_s)
    r_true, p_true, y_true = so3.euler_zyx_from_R(flight.R_nb[i])
    # roll/pitch absorb the accelerometer bias (about b_a / g); heading is the configured one + error
    assert abs(roll - r_true) < 0.01 and abs(pitch - p_true) < 0.01
    assert math.isclose(yaw, y_true + math.radians(5.0), abs_tol=1e-9)
    np.testing.assert_allclose(x.b_g, flight.b_g_rad_s[i], atol=5e-4)  # gyro bias from the rest mean
