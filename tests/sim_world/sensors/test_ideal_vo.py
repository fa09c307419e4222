"""Ideal VO: true relative camera poses at 10 Hz with the stated noise, and camera events."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from sensor_traces import circle_trace

from sim_world.rng import stream
from sim_world.sensors.events import CameraBlackout, CameraDrop
from sim_world.sensors.ideal_vo import IdealVoModel
from sim_world.sensors.presets import load_sensor_config
from sim_world.sensors.sampling import kinematics_at

# Forward camera pitched 15 deg down (the paper's stereo): camera z forward = body x, x right = body y.
T_BC = np.eye(4)
T_BC[:3, :3] = Rotation.from_euler("y", -15.0, degrees=True).as_matrix() @ np.array(
    [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
)
T_BC[:3, 3] = [0.2, 0.0, 0.05]


def _vo(overrides: dict | None = None) -> IdealVoModel:
    return IdealVoModel(load_sensor_config("ideal_vo", None, overrides))


def _camera_poses(trace, t: np.ndarray) -> np.ndarray:
    kin = kinematics_at(trace, t)
    T = np.tile(np.eye(4), (t.shape[0], 1, 1))
    T[:, :3, :3] = kin.R_wb @ T_BC[:3, :3]
    T[:, :3, 3] = kin.p_w_m + kin.R_wb @ T_BC[:3, 3]
    return T


def test_noiseless_relative_poses_chain_to_the_true_camera_trajectory() -> None:
    trace = circle_trace(10.0, 500.0, radius_m=30.0, speed_m_s=8.0)
    zero = {"translation_sigma_fraction": 0.0, "translation_sigma_floor_m": 0.0, "rotation_sigma_rad": 0.0}
    rel = _vo(zero).simulate(trace, T_BC, stream(1, "ideal_vo"))
    assert len(rel) == 100 and all(r.mode == "ideal" for r in rel)
    np.testing.assert_allclose([r.t_from_s for r in rel], np.arange(100) * 0.1, atol=1e-12)
    np.testing.assert_allclose([r.t_to_s for r in rel], np.arange(1, 101) * 0.1, atol=1e-12)
    np.testing.assert_allclose([r.arrival_s - r.t_to_s for r in rel], 0.1, atol=1e-12)
    T_true = _camera_poses(trace, np.arange(101) * 0.1)
    T = T_true[0].copy()
    for r in rel:
        step = np.eye(4)
        step[:3, :3], step[:3, 3] = r.R_c0c1, r.p_c0c1_m
        T = T @ step
    np.testing.assert_allclose(T, T_true[-1], atol=1e-6)
    assert np.linalg.norm(rel[0].p_c0c1_m) == pytest.approx(0.8, rel=1e-3)  # 8 m/s for 0.1 s
    assert rel[0].p_c0c1_m[2] > 0.7  # mostly along the camera's forward z


def test_noise_matches_the_stated_covariance() -> None:
    trace = circle_trace(300.0, 100.0, radius_m=30.0, speed_m_s=8.0)
    model = _vo()
    clean = _vo({"translation_sigma_fraction": 0.0, "translation_sigma_floor_m": 0.0, "rotation_sigma_rad": 0.0})
    noisy = model.simulate(trace, T_BC, stream(2, "ideal_vo"))
    truth = clean.simulate(trace, T_BC, stream(2, "ideal_vo"))
    nees = []
    for n, t in zip(noisy, truth, strict=True):
        d_theta = Rotation.from_matrix(t.R_c0c1.T @ n.R_c0c1).as_rotvec()  # R = R_true exp([d]x)
        e = np.concatenate([n.p_c0c1_m - t.p_c0c1_m, d_theta])
        nees.append(e @ np.linalg.solve(n.cov, e))
    assert np.mean(nees) == pytest.approx(6.0, rel=0.05)
    sigma_t = np.sqrt(noisy[0].cov[0, 0])
    assert sigma_t == pytest.approx(np.hypot(0.01 * 0.8, 0.01), rel=1e-3)


def test_blackout_skips_frames_and_drop_removes_some() -> None:
    trace = circle_trace(20.0, 500.0)
    events = [CameraBlackout(t0_s=5.0, t1_s=7.0), CameraDrop(t0_s=10.0, t1_s=20.0, probability=0.5)]
    rel = _vo().simulate(trace, T_BC, stream(3, "ideal_vo"), events)
    t_to = np.array([r.t_to_s for r in rel])
    assert not np.any((t_to >= 5.0) & (t_to < 7.0))
    gap = [r for r in rel if r.t_from_s < 5.0 <= r.t_to_s]
    assert len(gap) == 1 and gap[0].t_from_s == pytest.approx(4.9) and gap[0].t_to_s == pytest.approx(7.0)
    kept_late = np.sum(t_to >= 10.0)
    assert 25 < kept_late < 75  # about half of the 100 frames in [10, 20]
