"""IMU model: noise statistics (Allan deviation), vibration, axis errors, saturation, sampling."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from sensor_stats import allan_deviation, has_peak_at, spectrum
from sensor_traces import circle_trace, static_trace

from sim_world.rng import stream
from sim_world.sensors.imu import ImuModel
from sim_world.sensors.presets import load_sensor_config
from sim_world.sensors.vibration import VibrationConfig, simulate_vibration
from sim_world.truth import PhysicsTrace

NO_VIBRATION = {"vibration": {"accel_rms_m_s2": 0.0, "gyro_rms_rad_s": 0.0}}
NOISE_ONLY = {
    "gyroscope_random_walk": 0.0,
    "accelerometer_random_walk": 0.0,
    "gyroscope_turn_on_bias_sigma_rad_s": 0.0,
    "accelerometer_turn_on_bias_sigma_m_s2": 0.0,
}
PERFECT = {
    **NO_VIBRATION,
    **NOISE_ONLY,
    "gyroscope_noise_density": 0.0,
    "accelerometer_noise_density": 0.0,
    "gyroscope_scale_factor_sigma": 0.0,
    "accelerometer_scale_factor_sigma": 0.0,
    "gyroscope_misalignment_sigma_rad": 0.0,
    "accelerometer_misalignment_sigma_rad": 0.0,
}


DETUNED_ROTORS_RAD_S = (480.0, 495.0, 505.0, 520.0)  # hover, rotors a few percent apart as in flight


def _with_rotors(trace: PhysicsTrace, speeds_rad_s: np.ndarray) -> PhysicsTrace:
    return dataclasses.replace(trace, rotor_speed_rad_s=np.tile(speeds_rad_s, (len(trace), 1)))


def _imu(overrides: dict, preset: str = "microstrain_3dm_gx3_35") -> ImuModel:
    return ImuModel(load_sensor_config("imu", preset, overrides))


@pytest.mark.parametrize("preset", ["microstrain_3dm_gx3_35", "consumer_mems"])
@pytest.mark.parametrize(("physics_hz", "duration_s"), [(100.0, 7200.0), (500.0, 1200.0)])
def test_allan_deviation_at_1s_matches_noise_density(preset: str, physics_hz: float, duration_s: float) -> None:
    """Static, rotors stopped, vibration off: ADEV(1 s) = noise density (also through the averaging)."""
    model = _imu(NO_VIBRATION, preset)
    out = model.simulate(static_trace(duration_s, physics_hz), stream(1, "imu"))
    dt = 1.0 / model.config.rate_hz
    for data, density, walk in [
        (out.gyro_b_rad_s, model.config.gyroscope_noise_density, model.config.gyroscope_random_walk),
        (out.accel_b_m_s2, model.config.accelerometer_noise_density, model.config.accelerometer_random_walk),
    ]:
        for axis in range(3):
            adev = allan_deviation(data[:, axis], dt, np.array([1.0]))[0]
            expected = np.sqrt(density**2 + walk**2 / 3.0)  # white N^2/tau + random walk K^2 tau/3 at tau = 1 s
            assert adev == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize("preset", ["microstrain_3dm_gx3_35", "consumer_mems"])
def test_allan_deviation_slope_matches_bias_random_walk(preset: str) -> None:
    """100 h at 1 Hz (the cheap path): the +1/2 slope gives K within 15% (fit of N^2/tau + K^2 tau/3)."""
    model = _imu({**NO_VIBRATION, "rate_hz": 1.0}, preset)
    out = model.simulate(static_trace(100 * 3600.0, 1.0), stream(2, "imu"))
    tau = np.array([1000.0, 2000.0, 3000.0, 5000.0])
    for data, density, walk in [
        (out.gyro_b_rad_s, model.config.gyroscope_noise_density, model.config.gyroscope_random_walk),
        (out.accel_b_m_s2, model.config.accelerometer_noise_density, model.config.accelerometer_random_walk),
    ]:
        adev2 = np.mean([allan_deviation(data[:, a], 1.0, tau) ** 2 for a in range(3)], axis=0)
        k_est = np.sqrt(np.mean(3.0 * (adev2 - density**2 / tau) / tau))
        assert k_est == pytest.approx(walk, rel=0.15)


def test_true_bias_is_the_output_offset_at_rest() -> None:
    model = _imu({**NO_VIBRATION, "gyroscope_noise_density": 0.0, "accelerometer_noise_density": 0.0})
    model = ImuModel(dataclasses.replace(model.config, gyroscope_scale_factor_sigma=0.0))
    out = model.simulate(static_trace(60.0, 500.0), stream(3, "imu"))
    np.testing.assert_allclose(out.gyro_b_rad_s, out.b_g_rad_s, atol=1e-12)
    f_true = out.errors.T_accel @ np.array([0.0, 0.0, -9.80665])
    np.testing.assert_allclose(out.accel_b_m_s2, f_true + out.b_a_m_s2, atol=1e-9)
    np.testing.assert_allclose(out.b_g_rad_s[0], out.errors.b_g0_rad_s, atol=1e-5)


def test_constant_errors_follow_their_sigmas() -> None:
    """Turn-on bias, scale factor and misalignment drawn over many flights have the configured spread."""
    model = _imu({}, "consumer_mems")
    cfg = model.config
    trace = static_trace(0.1, 500.0)
    draws = [model.simulate(trace, stream(s, "imu")).errors for s in range(400)]
    T_g = np.array([e.T_gyro for e in draws])
    off = ~np.eye(3, dtype=bool)
    assert np.std(np.diagonal(T_g, axis1=1, axis2=2)) == pytest.approx(cfg.gyroscope_scale_factor_sigma, rel=0.15)
    assert np.std(T_g[:, off]) == pytest.approx(cfg.gyroscope_misalignment_sigma_rad, rel=0.15)
    b_a0 = np.array([e.b_a0_m_s2 for e in draws])
    assert np.std(b_a0) == pytest.approx(cfg.accelerometer_turn_on_bias_sigma_m_s2, rel=0.15)
    assert np.abs(np.mean(b_a0)) < 4 * cfg.accelerometer_turn_on_bias_sigma_m_s2 / np.sqrt(b_a0.size)


def test_scale_and_misalignment_act_on_the_true_signal() -> None:
    model = _imu({**PERFECT, "gyroscope_scale_factor_sigma": 0.01, "gyroscope_misalignment_sigma_rad": 0.01})
    trace = circle_trace(5.0, 500.0, radius_m=10.0, speed_m_s=10.0)
    out = model.simulate(trace, stream(4, "imu"))
    expected = trace.omega_b_rad_s[5::5] @ out.errors.T_gyro.T
    np.testing.assert_allclose(out.gyro_b_rad_s, expected, atol=1e-12)
    assert not np.allclose(out.errors.T_gyro, np.eye(3))


def test_saturation_clips_at_the_range() -> None:
    model = _imu(PERFECT)
    trace = circle_trace(2.0, 500.0, radius_m=1.0, speed_m_s=10.0)  # 10 rad/s yaw > 300 deg/s; 100 m/s^2
    out = model.simulate(trace, stream(5, "imu"))
    rng_g, rng_a = model.config.gyroscope_range_rad_s, model.config.accelerometer_range_m_s2
    assert np.abs(out.gyro_b_rad_s).max() == pytest.approx(rng_g)
    assert np.abs(out.accel_b_m_s2).max() == pytest.approx(rng_a)
    assert np.all(np.abs(out.gyro_b_rad_s) <= rng_g + 1e-12)


def test_samples_average_the_interval_ending_at_their_time() -> None:
    """A ramp omega_z = t at 500 Hz: the 100 Hz sample at t_k is the mean over (t_k - 10 ms, t_k]."""
    trace = static_trace(1.0, 500.0)
    omega = np.zeros((len(trace), 3))
    omega[:, 2] = trace.t_s
    trace = dataclasses.replace(trace, omega_b_rad_s=omega)
    out = _imu(PERFECT).simulate(trace, stream(6, "imu"))
    np.testing.assert_allclose(out.t_s, np.arange(1, 101) * 0.01, atol=1e-12)
    np.testing.assert_allclose(out.gyro_b_rad_s[:, 2], out.t_s - 0.004, atol=1e-12)
    assert len(out.samples) == 100 and out.samples[0].t_s == pytest.approx(0.01)


def test_physics_rate_must_be_a_multiple_of_the_imu_rate() -> None:
    with pytest.raises(ValueError, match=r"imu\.rate_hz"):
        _imu({"rate_hz": 300.0}).simulate(static_trace(1.0, 500.0), stream(0, "imu"))


def test_vibration_peaks_at_rotor_harmonics_before_averaging() -> None:
    """Rotors a few percent apart (as in flight): lines at 1x and 2x each rotor's rate, RMS as configured."""
    speeds = np.array(DETUNED_ROTORS_RAD_S)
    trace = _with_rotors(static_trace(20.0, 2000.0), speeds)
    cfg = VibrationConfig()
    gyro, accel = simulate_vibration(trace.rotor_speed_rad_s, trace.dt_s, cfg, stream(7, "imu"))
    gain = np.sqrt(np.mean((speeds / cfg.hover_rotor_speed_rad_s) ** 4))
    for sig, rms in [(gyro, cfg.gyro_rms_rad_s), (accel, cfg.accel_rms_m_s2)]:
        np.testing.assert_allclose(np.sqrt(np.mean(sig**2, axis=0)), gain * rms, rtol=0.1)
        freq, mag = spectrum(sig[:, 2], trace.dt_s)
        for f_rot in speeds / (2.0 * np.pi):
            assert has_peak_at(freq, mag, f_rot, tol_hz=0.2) and has_peak_at(freq, mag, 2.0 * f_rot, tol_hz=0.2)
        assert not has_peak_at(freq, mag, 1.5 * speeds[0] / (2.0 * np.pi), tol_hz=0.2)


def test_vibration_scales_with_rotor_speed_squared_and_vanishes_when_stopped() -> None:
    cfg = VibrationConfig(broadband_power_fraction=1.0, hover_rotor_speed_rad_s=500.0)
    for speed, factor in [(0.0, 0.0), (250.0, 0.25), (500.0, 1.0), (1000.0, 4.0)]:
        trace = static_trace(10.0, 500.0, rotor_speed_rad_s=speed)
        _, accel = simulate_vibration(trace.rotor_speed_rad_s, trace.dt_s, cfg, stream(8, "imu"))
        assert np.sqrt(np.mean(accel**2)) == pytest.approx(factor * cfg.accel_rms_m_s2, rel=0.05, abs=1e-15)


def test_vibration_aliases_into_the_imu_band() -> None:
    """Otherwise perfect IMU at hover: each rotor's 1x line f folds to 100 Hz - f in the 100 Hz output."""
    speeds = np.array(DETUNED_ROTORS_RAD_S)
    trace = _with_rotors(static_trace(60.0, 500.0), speeds)
    out = _imu({**PERFECT, "vibration": {}}).simulate(trace, stream(9, "imu"))
    freq, mag = spectrum(out.accel_b_m_s2[:, 0], 0.01)
    for f_rot in speeds / (2.0 * np.pi):
        assert has_peak_at(freq, mag, 100.0 - f_rot, tol_hz=0.2, factor=8.0)


def test_rotors_stopped_means_no_vibration_in_the_output() -> None:
    trace = static_trace(30.0, 500.0, rotor_speed_rad_s=0.0)
    with_vib = _imu({}).simulate(trace, stream(10, "imu"))
    without = _imu(NO_VIBRATION).simulate(trace, stream(10, "imu"))
    np.testing.assert_array_equal(with_vib.accel_b_m_s2, without.accel_b_m_s2)
    np.testing.assert_array_equal(with_vib.gyro_b_rad_s, without.gyro_b_rad_s)


def test_vibration_config_rejects_mismatched_harmonics() -> None:
    from measurements.config import ConfigError

    with pytest.raises(ConfigError, match="harmonic_power_fractions"):
        load_sensor_config("imu", None, {"vibration": {"harmonic_orders": [1, 2, 3]}}, "sensors.imu")


def test_same_seed_same_values_other_seed_other_noise() -> None:
    trace = circle_trace(10.0, 500.0)
    model = _imu({})
    a, b, c = (model.simulate(trace, stream(s, "imu")) for s in (11, 11, 12))
    np.testing.assert_array_equal(a.accel_b_m_s2, b.accel_b_m_s2)
    np.testing.assert_array_equal(a.b_g_rad_s, b.b_g_rad_s)
    assert not np.allclose(a.accel_b_m_s2, c.accel_b_m_s2)
