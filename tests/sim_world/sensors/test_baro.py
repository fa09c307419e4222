"""Barometer model: ISA pressure, noise and drift levels, events."""

from __future__ import annotations

import numpy as np
import pytest
from sensor_stats import autocovariance
from sensor_traces import circle_trace, static_trace

from measurements.atmosphere import dpressure_dheight_pa_m, height_m_from_pressure_pa, temperature_k_from_height_m
from sim_world.rng import stream
from sim_world.sensors.baro import BaroModel
from sim_world.sensors.events import BaroOffset, BaroSpike
from sim_world.sensors.presets import load_sensor_config

H0_M = 140.0
NOISELESS = {"white_sigma_pa": 0.0, "drift_sigma_pa": 0.0, "temperature_sigma_k": 0.0}


def _baro(overrides: dict | None = None) -> BaroModel:
    return BaroModel(load_sensor_config("baro", None, overrides))


def _pressure(samples) -> np.ndarray:
    return np.array([s.pressure_pa for s in samples])


def test_pressure_inverts_to_the_true_height() -> None:
    trace = circle_trace(20.0, 500.0, height_m=120.0)
    samples = _baro(NOISELESS).simulate(trace, [], stream(1, "baro"), H0_M)
    t = np.array([s.t_s for s in samples])
    np.testing.assert_allclose(t, np.arange(t.shape[0]) / 7.0, atol=1e-12)
    h = height_m_from_pressure_pa(_pressure(samples)) - H0_M
    np.testing.assert_allclose(h, 120.0, atol=1e-3)
    np.testing.assert_allclose([s.temperature_k for s in samples], temperature_k_from_height_m(H0_M + 120.0))


def test_white_noise_level_in_pascals_and_metres() -> None:
    model = _baro({"drift_sigma_pa": 0.0})
    samples = model.simulate(static_trace(3600.0, 7.0), [], stream(2, "baro"), H0_M)
    p = _pressure(samples)
    assert np.std(p) == pytest.approx(model.config.white_sigma_pa, rel=0.05)
    h = height_m_from_pressure_pa(p)
    expected_m = model.config.white_sigma_pa / abs(dpressure_dheight_pa_m(H0_M))
    assert np.std(h) == pytest.approx(expected_m, rel=0.05)
    assert expected_m == pytest.approx(0.3, rel=0.1)  # the preset's ~0.3 m


def test_drift_is_a_slow_gauss_markov_process() -> None:
    model = _baro({"white_sigma_pa": 0.0})
    cfg = model.config
    p = _pressure(model.simulate(static_trace(100 * cfg.drift_tau_s * 4, 7.0), [], stream(3, "baro"), H0_M))
    assert np.std(p) == pytest.approx(cfg.drift_sigma_pa, rel=0.15)
    lag = round(cfg.drift_tau_s * cfg.rate_hz)
    assert autocovariance(p, lag) / autocovariance(p, 0) == pytest.approx(np.exp(-1.0), abs=0.06)


def test_offset_event_adds_its_offset_inside_its_window() -> None:
    model = _baro()
    trace = static_trace(60.0, 100.0)
    clean = _pressure(model.simulate(trace, [], stream(4, "baro"), H0_M))
    hit = model.simulate(trace, [BaroOffset(t0_s=10.0, t1_s=20.0, offset_pa=-60.0)], stream(4, "baro"), H0_M)
    t = np.array([s.t_s for s in hit])
    inside = (t >= 10.0) & (t < 20.0)
    np.testing.assert_allclose(_pressure(hit) - clean, np.where(inside, -60.0, 0.0), atol=1e-9)


def test_spike_event_hits_samples_with_its_probability_and_amplitude() -> None:
    model = _baro()
    trace = static_trace(3600.0, 7.0)
    clean = _pressure(model.simulate(trace, [], stream(5, "baro"), H0_M))
    hit = _pressure(
        model.simulate(trace, [BaroSpike(t0_s=0.0, amplitude_pa=300.0, probability=0.2)], stream(5, "baro"), H0_M)
    )
    delta = hit - clean
    spiked = np.abs(delta) > 1e-6
    np.testing.assert_allclose(np.abs(delta[spiked]), 300.0)
    assert spiked.mean() == pytest.approx(0.2, abs=0.02)
    assert np.mean(delta[spiked] > 0) == pytest.approx(0.5, abs=0.05)


def test_same_seed_same_values_other_seed_other_noise() -> None:
    model = _baro()
    trace = static_trace(30.0, 100.0)
    a, b, c = (_pressure(model.simulate(trace, [], stream(s, "baro"), H0_M)) for s in (6, 6, 7))
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
