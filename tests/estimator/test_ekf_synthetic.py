"""The synthetic stream used by the EKF tests and bench: exact kinematics and noise at its parameters."""

from __future__ import annotations

import numpy as np
import pymap3d

from estimator.synthetic import SyntheticConfig, generate, kinematics
from measurements import BaroSample, GpsFix, ImuSample, RelativePose, atmosphere, so3

SC = SyntheticConfig(duration_s=40.0, seed=11, rest_s=40.0)  # at rest: IMU error = bias + noise


def test_kinematics_are_consistent() -> None:
    sc = SyntheticConfig()
    t = np.linspace(3.0, 30.0, 200)
    h = 1e-4
    k, kp, km = kinematics(t, sc), kinematics(t + h, sc), kinematics(t - h, sc)
    np.testing.assert_allclose((kp["p"] - km["p"]) / (2 * h), k["v"], atol=1e-5)
    np.testing.assert_allclose((kp["v"] - km["v"]) / (2 * h), k["a"], atol=1e-5)
    omega = np.array([so3.log(a.T @ b) / (2 * h) for a, b in zip(km["R"], kp["R"], strict=True)])
    np.testing.assert_allclose(omega, k["omega"], atol=1e-6)
    rest = kinematics(np.array([0.5]), sc)
    np.testing.assert_allclose(rest["f"][0], -rest["R"][0].T @ [0, 0, atmosphere.G0_M_S2], atol=1e-12)


def test_imu_noise_matches_densities() -> None:
    flight = generate(SC)
    imu = [r for r in flight.records if isinstance(r, ImuSample)]
    gyro = np.array([r.gyro_b_rad_s for r in imu]) - flight.b_g_rad_s
    dt = 1.0 / SC.imu_rate_hz
    k = kinematics(flight.t_s, SC)
    accel = np.array([r.accel_b_m_s2 for r in imu]) - flight.b_a_m_s2 - k["f"]
    np.testing.assert_allclose(gyro.std(axis=0), SC.gyroscope_noise_density / np.sqrt(dt), rtol=0.05)
    np.testing.assert_allclose(accel.std(axis=0), SC.accelerometer_noise_density / np.sqrt(dt), rtol=0.05)
    # bias random walk: increments over 1 s have std = random walk density
    inc = flight.b_a_m_s2[200::200] - flight.b_a_m_s2[:-200:200]
    np.testing.assert_allclose(inc.std(), SC.accelerometer_random_walk, rtol=0.2)


def test_gps_baro_vo_noise_match_parameters() -> None:
    sc = SyntheticConfig(duration_s=200.0, seed=12, imu_rate_hz=50.0)
    flight = generate(sc)
    fixes = [r for r in flight.records if isinstance(r, GpsFix)]
    t = np.array([f.t_s for f in fixes])
    k = kinematics(t, sc)
    t_bg = np.asarray(sc.t_bg_m)
    ned = np.array([pymap3d.geodetic2ned(f.lat_deg, f.lon_deg, f.height_m, *sc.origin) for f in fixes])
    e = ned - (k["p"] + k["R"] @ t_bg)
    np.testing.assert_allclose(e.std(axis=0), [sc.gps_h_acc_m, sc.gps_h_acc_m, sc.gps_v_acc_m], rtol=0.1)
    assert np.all(np.isclose([f.t_arrival_s - f.t_s for f in fixes], sc.gps_latency_s))
    baro = [r for r in flight.records if isinstance(r, BaroSample)]
    tb = np.array([b.t_s for b in baro])
    h = atmosphere.height_m_from_pressure_pa(np.array([b.pressure_pa for b in baro]))
    eh = h - (sc.origin[2] - kinematics(tb, sc)["p"][:, 2])
    assert abs(eh.std() - sc.baro_sigma_m) < 0.05 * sc.baro_sigma_m and abs(eh.mean()) < 0.02
    rel = [r for r in flight.records if isinstance(r, RelativePose)]
    T_bc = np.asarray(sc.T_bc)
    errs = []
    for r in rel[::4]:
        k = kinematics(np.array([r.t_from_s, r.t_to_s]), sc)
        R_c = k["R"] @ T_bc[:3, :3]
        p_c = k["p"] + k["R"] @ T_bc[:3, 3]
        errs.append(
            np.concatenate([r.p_c0c1_m - R_c[0].T @ (p_c[1] - p_c[0]), so3.log((R_c[0].T @ R_c[1]).T @ r.R_c0c1)])
        )
    errs = np.array(errs)
    expected = [sc.vo_sigma_t_m] * 3 + [sc.vo_sigma_r_rad] * 3
    np.testing.assert_allclose(errs.std(axis=0), expected, rtol=0.12)
