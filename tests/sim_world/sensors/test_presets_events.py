"""Presets, overrides, scenario-block loading and event loading: good input loads, bad input names its key."""

from __future__ import annotations

import numpy as np
import pytest
from sensor_traces import circle_trace

from measurements.config import ConfigError
from sim_world.sensors.events import EVENT_TYPES, BaroSpike, CameraDrop, GpsOutage, load_event
from sim_world.sensors.presets import CONFIG_TYPES, load_sensor_config, preset_names
from sim_world.sensors.suite import load_suite_config, simulate_sensors


@pytest.mark.parametrize("kind", sorted(CONFIG_TYPES))
def test_every_preset_loads(kind: str) -> None:
    names = preset_names(kind)
    assert names
    for name in names:
        assert isinstance(load_sensor_config(kind, name), CONFIG_TYPES[kind])


def test_override_wins_and_nested_override_merges() -> None:
    cfg = load_sensor_config(
        "imu", "consumer_mems", {"gyroscope_noise_density": 1e-4, "vibration": {"accel_rms_m_s2": 2.0}}
    )
    assert cfg.gyroscope_noise_density == 1e-4 and cfg.vibration.accel_rms_m_s2 == 2.0
    assert cfg.vibration.gyro_rms_rad_s == 0.02


@pytest.mark.parametrize(
    ("kind", "preset", "overrides", "message"),
    [
        (
            "imu",
            "nope",
            None,
            r"sensors\.imu\.preset: unknown imu preset 'nope'; allowed presets: microstrain_3dm_gx3_35",
        ),
        ("imu", None, {"gyro_noise": 1.0}, r"sensors\.imu\.gyro_noise: unknown key; allowed keys: "),
        ("imu", None, {"vibration": {"rms": 1.0}}, r"sensors\.imu\.vibration\.rms: unknown key"),
        ("gps", None, {"rate_hz": "fast"}, r"sensors\.gps\.rate_hz: expected a number"),
        ("gps", None, {"t_bg_m": [0.0, 1.0]}, r"sensors\.gps\.t_bg_m: expected 3 values"),
        ("baro", None, {"white_sigma_pa": -1.0}, r"sensors\.baro\.white_sigma_pa: -1\.0 is out of range"),
        ("lidar", None, None, r"unknown sensor kind 'lidar'; allowed kinds: imu, gps, baro, ideal_vo"),
        ("gps", None, [1, 2], r"sensors\.gps: overrides must be a mapping"),
    ],
)
def test_malformed_config_names_the_bad_key(kind, preset, overrides, message) -> None:
    with pytest.raises(ConfigError, match=message):
        load_sensor_config(kind, preset, overrides, f"sensors.{kind}")


def test_events_load_from_timeline_entries() -> None:
    assert load_event({"type": "gps_outage", "t0_s": 500}) == GpsOutage(t0_s=500.0)
    spike = load_event({"type": "baro_spike", "t0_s": 1, "t1_s": 2, "amplitude_pa": 50, "probability": 0.1})
    assert spike == BaroSpike(t0_s=1.0, t1_s=2.0, amplitude_pa=50.0, probability=0.1)
    assert load_event({"type": "camera_drop", "t0_s": 3, "t1_s": 4}) == CameraDrop(t0_s=3.0, t1_s=4.0)
    assert set(EVENT_TYPES) == {
        "gps_outage", "gps_degraded", "gps_multipath", "baro_offset", "baro_spike", "camera_blackout", "camera_drop"
    }  # fmt: skip
    np.testing.assert_array_equal(GpsOutage(t0_s=1.0, t1_s=2.0).active(np.array([0.5, 1.0, 1.5, 2.0])), [0, 1, 1, 0])


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        (
            {"type": "gps_jam", "t0_s": 1},
            r"timeline\[3\]\.type: 'gps_jam' is not an event type; allowed types: gps_outage",
        ),
        ({"t0_s": 1}, r"timeline\[3\]\.type: missing is not an event type"),
        ({"type": "gps_outage"}, r"timeline\[3\]\.t0_s: required key is missing"),
        ({"type": "gps_outage", "t0_s": 5, "t1_s": 5}, r"timeline\[3\]\.t1_s: 5\.0 must be after t0_s"),
        (
            {"type": "gps_degraded", "t0_s": 1, "sats": 3},
            r"timeline\[3\]\.sats: unknown key; allowed keys: error_scale",
        ),
        ({"type": "camera_drop", "t0_s": 1, "probability": 1.5}, r"timeline\[3\]\.probability: 1\.5 is out of range"),
        ("gps_outage", r"timeline\[3\]: expected a mapping"),
    ],
)
def test_malformed_event_names_the_bad_key(entry, message) -> None:
    with pytest.raises(ConfigError, match=message):
        load_event(entry, "timeline[3]")


def test_suite_block_loads_and_rejects_unknown_keys() -> None:
    cfg = load_suite_config(
        {"imu": {"preset": "consumer_mems"}, "origin": {"lat_deg": 10.0}, "ground_truth_rate_hz": 250}
    )
    assert cfg.imu.accelerometer_noise_density == pytest.approx(3.923e-3)
    assert cfg.origin.lat_deg == 10.0 and cfg.ground_truth_rate_hz == 250.0
    with pytest.raises(ConfigError, match=r"sensors\.camera: unknown key"):
        load_suite_config({"camera": {}})
    with pytest.raises(ConfigError, match=r"sensors\.origin\.lat_deg: 91\.0 is out of range"):
        load_suite_config({"origin": {"lat_deg": 91.0}})
    with pytest.raises(ConfigError, match=r"sensors\.gps\.preset: unknown gps preset"):
        load_suite_config({"gps": {"preset": "rtk"}})


def test_suite_is_deterministic_and_each_sensor_has_its_own_stream() -> None:
    trace = circle_trace(20.0, 500.0)
    cfg = load_suite_config({})
    other_gps = load_suite_config({"gps": {"white_sigma_horizontal_m": 2.0}})
    events = [GpsOutage(t0_s=10.0, t1_s=12.0)]
    a, b = simulate_sensors(trace, cfg, events, seed=3), simulate_sensors(trace, cfg, events, seed=3)
    c, d = simulate_sensors(trace, cfg, events, seed=4), simulate_sensors(trace, other_gps, events, seed=3)
    np.testing.assert_array_equal(a.imu.accel_b_m_s2, b.imu.accel_b_m_s2)
    assert [f.lat_deg for f in a.gps] == [f.lat_deg for f in b.gps]
    assert [s.pressure_pa for s in a.baro] == [s.pressure_pa for s in b.baro]
    assert not np.allclose(a.imu.accel_b_m_s2, c.imu.accel_b_m_s2)
    assert [s.pressure_pa for s in a.baro] != [s.pressure_pa for s in c.baro]
    # a different GPS changes the GPS only
    np.testing.assert_array_equal(a.imu.accel_b_m_s2, d.imu.accel_b_m_s2)
    assert [s.pressure_pa for s in a.baro] == [s.pressure_pa for s in d.baro]
    assert [f.lat_deg for f in a.gps] != [f.lat_deg for f in d.gps]
    assert a.ground_truth.t_s.shape[0] == 4001
