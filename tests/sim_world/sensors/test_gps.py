"""GPS model: Gauss-Markov error statistics, reported accuracy, lever arm, latency and events."""

from __future__ import annotations

import numpy as np
import pytest
from sensor_stats import autocovariance
from sensor_traces import circle_trace, static_trace

from measurements import GpsFix
from measurements.so3 import R_NED_ENU
from sim_world.rng import stream
from sim_world.sensors.events import GpsDegraded, GpsMultipath, GpsOutage
from sim_world.sensors.geodetic import GeodeticOrigin, geodetic_to_world
from sim_world.sensors.gps import GpsModel
from sim_world.sensors.presets import load_sensor_config
from sim_world.truth import PhysicsTrace

ORIGIN = GeodeticOrigin()
NOISELESS = {
    "white_sigma_horizontal_m": 0.0,
    "white_sigma_vertical_m": 0.0,
    "markov_sigma_horizontal_m": 0.0,
    "markov_sigma_vertical_m": 0.0,
    "velocity_sigma_m_s": 0.0,
}


def _gps(overrides: dict | None = None) -> GpsModel:
    return GpsModel(load_sensor_config("gps", None, overrides))


def _antenna_error_w(fixes: list[GpsFix], trace: PhysicsTrace, t_bg: np.ndarray) -> np.ndarray:
    """(M, 3) fix minus true antenna position, world ENU (the trace is sampled at the fix times)."""
    lat, lon, h = (np.array([getattr(f, k) for f in fixes]) for k in ("lat_deg", "lon_deg", "height_m"))
    idx = np.searchsorted(trace.t_s, [f.t_s for f in fixes])
    truth = trace.p_w_m[idx] + trace.R_wb[idx] @ t_bg
    return geodetic_to_world(lat, lon, h, ORIGIN) - truth


@pytest.fixture(scope="module")
def long_static() -> tuple[GpsModel, PhysicsTrace, np.ndarray]:
    """20 h at rest sampled at the GPS rate: the error history of about 400 correlation times."""
    model = _gps()
    trace = static_trace(20 * 3600.0, model.config.rate_hz)
    fixes = model.simulate(trace, [], stream(1, "gps"), ORIGIN)
    return model, trace, _antenna_error_w(fixes, trace, np.asarray(model.config.t_bg_m))


def test_error_autocorrelation_matches_the_gauss_markov_time_constant(long_static) -> None:
    model, _, err = long_static
    cfg = model.config
    for lag_s in (0.5 * cfg.markov_tau_s, cfg.markov_tau_s):
        # ratio to the one-step autocovariance (white noise excluded), averaged over the three axes
        rho = np.mean([autocovariance(e, round(lag_s * cfg.rate_hz)) / autocovariance(e, 1) for e in err.T])
        tau_est = (lag_s - 1.0 / cfg.rate_hz) / -np.log(rho)
        assert tau_est == pytest.approx(cfg.markov_tau_s, rel=0.15)


def test_reported_accuracy_matches_the_true_error_spread(long_static) -> None:
    model, _, err = long_static
    assert np.std(err[:, :2]) == pytest.approx(model.config.h_acc_m, rel=0.1)
    assert np.std(err[:, 2]) == pytest.approx(model.config.v_acc_m, rel=0.15)
    assert model.config.h_acc_m == pytest.approx(1.5, rel=0.01)
    assert model.config.v_acc_m == pytest.approx(2 * model.config.h_acc_m, rel=0.05)


def test_noiseless_fix_is_the_antenna_with_its_lever_arm_and_latency() -> None:
    model = _gps(NOISELESS)
    trace = circle_trace(20.0, 500.0, radius_m=20.0, speed_m_s=8.0)
    fixes = model.simulate(trace, [], stream(2, "gps"), ORIGIN)
    t_bg = np.asarray(model.config.t_bg_m)
    np.testing.assert_allclose([f.t_s for f in fixes], np.arange(81) * 0.25, atol=1e-12)
    np.testing.assert_allclose([f.t_arrival_s - f.t_s for f in fixes], model.config.latency_s, atol=1e-12)
    np.testing.assert_allclose(_antenna_error_w(fixes, trace, t_bg), 0.0, atol=1e-6)
    idx = np.searchsorted(trace.t_s, [f.t_s for f in fixes])
    v_ant_w = trace.v_w_m_s[idx] + np.einsum("nij,nj->ni", trace.R_wb[idx], np.cross(trace.omega_b_rad_s[idx], t_bg))
    v_n = np.array([f.v_ned_m_s for f in fixes])
    np.testing.assert_allclose(v_n, v_ant_w @ R_NED_ENU.T, atol=1e-4)  # local-level tilt over 20 m ~ 3e-6 rad
    assert not np.allclose(v_n, trace.v_w_m_s[idx] @ R_NED_ENU.T, atol=1e-3)  # the lever arm shows


def test_velocity_noise_and_reported_speed_accuracy() -> None:
    model = _gps()
    trace = static_trace(3600.0, model.config.rate_hz)
    fixes = model.simulate(trace, [], stream(3, "gps"), ORIGIN)
    v = np.array([f.v_ned_m_s for f in fixes])
    assert np.std(v) == pytest.approx(model.config.velocity_sigma_m_s, rel=0.05)
    assert {f.speed_acc_m_s for f in fixes} == {model.config.velocity_sigma_m_s}


def test_no_fix_inside_an_outage_and_fixes_resume_after() -> None:
    model = _gps()
    trace = static_trace(60.0, 100.0)
    fixes = model.simulate(trace, [GpsOutage(t0_s=10.0, t1_s=20.0), GpsOutage(t0_s=50.0)], stream(4, "gps"), ORIGIN)
    t = np.array([f.t_s for f in fixes])
    assert not np.any((t >= 10.0) & (t < 20.0)) and not np.any(t >= 50.0)
    assert t.min() == 0.0 and 20.0 in t and t.max() == pytest.approx(49.75)


def test_receiver_keeps_the_withheld_fixes_for_scoring() -> None:
    model = _gps()
    trace = static_trace(60.0, 100.0)
    events = [GpsOutage(t0_s=10.0, t1_s=20.0)]
    every, withheld = model.simulate_receiver(trace, events, stream(4, "gps"), ORIGIN)
    delivered = model.simulate(trace, events, stream(4, "gps"), ORIGIN)
    t = np.array([f.t_s for f in every])
    np.testing.assert_array_equal(withheld, (t >= 10.0) & (t < 20.0))
    # The outage withholds fixes, it does not change them: the delivered ones are the others, byte for byte.
    assert [f.t_s for f in delivered] == list(t[~withheld])
    assert [f.lat_deg for f in delivered] == [f.lat_deg for f, w in zip(every, withheld, strict=True) if not w]


def test_degraded_scales_error_and_reported_accuracy_with_fewer_satellites() -> None:
    model = _gps()
    trace = static_trace(7200.0, model.config.rate_hz)
    event = GpsDegraded(t0_s=0.0, t1_s=3600.0, num_sats=5, error_scale=3.0)
    nominal = model.simulate(trace, [], stream(5, "gps"), ORIGIN)
    degraded = model.simulate(trace, [event], stream(5, "gps"), ORIGIN)
    t_bg = np.asarray(model.config.t_bg_m)
    e_nom, e_deg = _antenna_error_w(nominal, trace, t_bg), _antenna_error_w(degraded, trace, t_bg)
    inside = np.array([f.t_s < 3600.0 for f in degraded])
    np.testing.assert_allclose(e_deg[inside], 3.0 * e_nom[inside], atol=1e-6)
    np.testing.assert_allclose(e_deg[~inside], e_nom[~inside], atol=1e-6)
    assert {f.num_sats for f, i in zip(degraded, inside, strict=True) if i} == {5}
    assert {f.num_sats for f, i in zip(degraded, inside, strict=True) if not i} == {model.config.num_sats}
    assert degraded[0].h_acc_m == pytest.approx(3.0 * model.config.h_acc_m)
    assert degraded[-1].h_acc_m == pytest.approx(model.config.h_acc_m)


def test_multipath_offset_appears_while_reported_accuracy_stays_good() -> None:
    model = _gps()
    trace = static_trace(120.0, 100.0)
    event = GpsMultipath(t0_s=30.0, t1_s=40.0, offset_enu_m=(5.0, -4.0, 1.0))
    clean = model.simulate(trace, [], stream(6, "gps"), ORIGIN)
    hit = model.simulate(trace, [event], stream(6, "gps"), ORIGIN)
    t_bg = np.asarray(model.config.t_bg_m)
    delta = _antenna_error_w(hit, trace, t_bg) - _antenna_error_w(clean, trace, t_bg)
    inside = np.array([30.0 <= f.t_s < 40.0 for f in hit])
    np.testing.assert_allclose(delta[inside], np.tile([5.0, -4.0, 1.0], (inside.sum(), 1)), atol=1e-6)
    np.testing.assert_allclose(delta[~inside], 0.0, atol=1e-6)
    assert all(f.h_acc_m == pytest.approx(model.config.h_acc_m) for f in hit)


def test_same_seed_same_fixes_other_seed_other_noise() -> None:
    model = _gps()
    trace = static_trace(30.0, 100.0)
    a, b, c = (model.simulate(trace, [], stream(s, "gps"), ORIGIN) for s in (7, 7, 8))
    assert [f.lat_deg for f in a] == [f.lat_deg for f in b]
    assert [f.lat_deg for f in a] != [f.lat_deg for f in c]
