"""Controller tests: mixer allocation and saturation, closed-loop hover."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim_world.controller import GeometricController
from sim_world.quadrotor import Airframe, build_model, warnings_raised
from sim_world.terrain import Terrain


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return build_model(Terrain())


@pytest.fixture(scope="module")
def controller(model: mujoco.MjModel) -> GeometricController:
    return GeometricController(Airframe.from_model(model))


def test_mixer_inverts_allocation(controller: GeometricController) -> None:
    mixer = controller.mixer
    rng = np.random.default_rng(0)
    for _ in range(20):
        T = rng.uniform(0.5, mixer.airframe.max_thrust_newton - 0.5, 4)
        w = mixer.allocation @ T
        np.testing.assert_allclose(mixer.thrusts_N(w[0], list(w[1:])), T, atol=1e-9)


def test_mixer_gives_up_yaw_before_roll_and_pitch(controller: GeometricController) -> None:
    mixer = controller.mixer
    f, tau = 30.0, [0.5, -0.3, 5.0]  # far more yaw torque than the rotors can make
    T = np.array(mixer.thrusts_N(f, tau))
    assert T.min() >= 0.0 and T.max() <= mixer.airframe.max_thrust_newton
    w = mixer.allocation @ T
    np.testing.assert_allclose(w[:3], [f, *tau[:2]], atol=1e-9)
    assert 0.0 < w[3] < tau[2]


def _fly_hover(
    model: mujoco.MjModel, controller: GeometricController, seconds: float, dp: np.ndarray, yaw_rad: float = 0.0
) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("hover").id)
    data.qpos[:3] += dp
    data.qvel[3:] = [0.5, -0.3, 0.2]
    ref = [0.0, 0.0, 10.0] + [0.0] * 6 + [yaw_rad] + [0.0] * 6
    substeps = round(1.0 / (controller.config.rate_hz * model.opt.timestep))
    for _ in range(round(seconds * controller.config.rate_hz)):
        q = data.qpos.tolist()
        state = q[:3] + data.qvel[:3].tolist() + q[3:] + data.qvel[3:].tolist()
        data.ctrl[:4] = controller.thrusts_N(state, ref)
        mujoco.mj_step(model, data, substeps)
    assert warnings_raised(data) == {}
    return data


def test_hover_holds_for_10_s(model: mujoco.MjModel, controller: GeometricController) -> None:
    data = _fly_hover(model, controller, 10.0, np.zeros(3))
    assert np.linalg.norm(data.qpos[:3] - [0.0, 0.0, 10.0]) < 1e-3
    assert np.abs(data.qvel).max() < 1e-3


def test_hover_recovers_from_offset(model: mujoco.MjModel, controller: GeometricController) -> None:
    data = _fly_hover(model, controller, 10.0, np.array([1.0, -0.8, 0.5]))
    assert np.linalg.norm(data.qpos[:3] - [0.0, 0.0, 10.0]) < 1e-2


def test_turns_to_the_reference_yaw(model: mujoco.MjModel, controller: GeometricController) -> None:
    data = _fly_hover(model, controller, 8.0, np.zeros(3), yaw_rad=2.0)
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, data.qpos[3:7])
    assert np.arctan2(R[3], R[0]) == pytest.approx(2.0, abs=1e-3)  # body x (FLU) heading, from east
    assert np.linalg.norm(data.qpos[:3] - [0.0, 0.0, 10.0]) < 1e-2
