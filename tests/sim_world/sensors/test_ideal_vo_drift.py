"""Ideal VO with the real VO's statistics (mav0/ideal_vo1): its per-frame noise, scale drift and rotation drift
match their configured parameters, and its stated covariance is the per-frame part only."""

from __future__ import annotations

from dataclasses import asdict

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from sensor_traces import circle_trace
from test_ideal_vo import T_BC

from sim_world.rng import stream
from sim_world.sensors.ideal_vo import IdealVoModel
from sim_world.sensors.presets import load_sensor_config

HEIGHT_M = 30.0  # the circle's; the camera is T_BC's z (5 cm, body FRD down) lower
OFF = {
    "translation_sigma_fraction": 0.0,
    "translation_sigma_floor_m": 0.0,
    "translation_sigma_per_height": 0.0,
    "rotation_sigma_rad": 0.0,
    "scale_sigma": 0.0,
    "scale_sigma_per_height": 0.0,
    "rotation_drift_sigma_rad_s": 0.0,
}


def _drift_vo(overrides: dict) -> IdealVoModel:
    return IdealVoModel(load_sensor_config("ideal_vo_drift", None, {**OFF, **overrides}))


def _errors(overrides: dict, duration_s: float = 2000.0, seed: int = 5) -> tuple[np.ndarray, ...]:
    """Scale error u.(p - p_true)/|p_true|, rotation error log(R_true^T R) and camera height per record."""
    trace = circle_trace(duration_s, 20.0, radius_m=60.0, speed_m_s=10.0, height_m=HEIGHT_M)
    rel = _drift_vo(overrides).simulate(trace, T_BC, stream(seed, "ideal_vo_drift"))
    truth = _drift_vo({}).simulate(trace, T_BC, stream(seed, "ideal_vo_drift"))
    p = np.array([r.p_c0c1_m for r in rel])
    p_true = np.array([r.p_c0c1_m for r in truth])
    u = p_true / np.linalg.norm(p_true, axis=1)[:, None]
    scale = np.einsum("ni,ni->n", u, p - p_true) / np.linalg.norm(p_true, axis=1)
    rot = np.array([Rotation.from_matrix(t.R_c0c1.T @ r.R_c0c1).as_rotvec() for r, t in zip(rel, truth, strict=True)])
    return scale, rot, rel


def _autocorrelation(x: np.ndarray, lag: int) -> float:
    x = x - x.mean()
    return float(np.mean(x[:-lag] * x[lag:]) / np.mean(x * x))


def test_scale_drift_is_the_configured_gauss_markov_process() -> None:
    # sigma_s(h) = 0.004 + 3e-4 * h, h the camera's height above take-off
    tau_s = 1.0
    scale, rot, rel = _errors({"scale_sigma": 0.004, "scale_sigma_per_height": 3.0e-4, "scale_tau_s": tau_s})
    sigma = 0.004 + 3.0e-4 * (HEIGHT_M - T_BC[2, 3])
    assert np.std(scale) == pytest.approx(sigma, rel=0.06)
    assert abs(np.mean(scale)) < 0.15 * sigma
    lag = round(tau_s * 10.0)  # 10 Hz: one correlation time
    assert _autocorrelation(scale, lag) == pytest.approx(np.exp(-1.0), abs=0.06)
    assert _autocorrelation(scale, 1) == pytest.approx(np.exp(-0.1 / tau_s), abs=0.02)
    np.testing.assert_allclose(rot, 0.0, atol=1e-12)  # no rotation error without the rotation terms
    assert all(np.all(r.cov == 0.0) for r in rel)  # the drift is not stated


def test_rotation_drift_rate_is_the_configured_gauss_markov_process() -> None:
    sigma, tau_s = 5.0e-4, 1.0
    scale, rot, _ = _errors({"rotation_drift_sigma_rad_s": sigma, "rotation_drift_tau_s": tau_s})
    rate = rot / 0.1  # each record spans one frame
    np.testing.assert_allclose(np.std(rate, axis=0), sigma, rtol=0.08)
    for axis in range(3):
        assert _autocorrelation(rate[:, axis], round(tau_s * 10.0)) == pytest.approx(np.exp(-1.0), abs=0.07)
    np.testing.assert_allclose(scale, 0.0, atol=1e-9)


def test_per_frame_noise_matches_the_stated_covariance_and_grows_with_height() -> None:
    floor, per_h, rot_sigma = 0.004, 2.0e-4, 1.5e-4
    _, rot, rel = _errors(
        {"translation_sigma_floor_m": floor, "translation_sigma_per_height": per_h, "rotation_sigma_rad": rot_sigma},
        duration_s=300.0,
    )
    sigma_t = floor + per_h * (HEIGHT_M - T_BC[2, 3])
    np.testing.assert_allclose([np.sqrt(r.cov[0, 0]) for r in rel], sigma_t, rtol=1e-9)
    np.testing.assert_allclose([np.sqrt(r.cov[5, 5]) for r in rel], rot_sigma, rtol=1e-12)
    np.testing.assert_allclose(np.std(rot, axis=0), rot_sigma, rtol=0.06)


def test_measured_preset_states_only_the_per_frame_part() -> None:
    """The preset's records carry the per-frame covariance; over 30 s windows the scale drift is far larger
    than what the summed per-frame covariance allows (a real VO does not know its scale drift)."""
    cfg = load_sensor_config("ideal_vo_drift")
    scale, _, rel = _errors({k: v for k, v in asdict(cfg).items() if k in OFF})
    h = HEIGHT_M - T_BC[2, 3]
    sigma_t = cfg.translation_sigma_floor_m + cfg.translation_sigma_per_height * h
    assert rel[0].cov == pytest.approx(np.diag([sigma_t**2] * 3 + [cfg.rotation_sigma_rad**2] * 3))
    window = 300  # 30 s at 10 Hz, 1 m steps: the stated along-track sigma of the window's scale is sigma_t / sqrt(300)
    w = scale[: scale.size // window * window].reshape(-1, window).mean(axis=1)
    assert np.sqrt(np.mean(w**2)) > 3.0 * sigma_t / np.sqrt(window)


def test_same_seed_same_records_and_own_stream() -> None:
    trace = circle_trace(20.0, 20.0)
    model = IdealVoModel(load_sensor_config("ideal_vo_drift"))
    a = model.simulate(trace, T_BC, stream(3, "ideal_vo_drift"))
    b = model.simulate(trace, T_BC, stream(3, "ideal_vo_drift"))
    c = model.simulate(trace, T_BC, stream(4, "ideal_vo_drift"))
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x.p_c0c1_m, y.p_c0c1_m) and np.array_equal(x.R_c0c1, y.R_c0c1)
    assert not np.array_equal(a[5].p_c0c1_m, c[5].p_c0c1_m)
