"""Model tests: the MJCF compiles, steps without MuJoCo warnings, rests on the terrain and hovers."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim_world.quadrotor import Airframe, build_model, warnings_raised
from sim_world.terrain import Terrain, TerrainConfig


@pytest.fixture(scope="module")
def terrain() -> Terrain:
    return Terrain(TerrainConfig(seed=3))


@pytest.fixture(scope="module")
def model(terrain: Terrain) -> mujoco.MjModel:
    return build_model(terrain)


def test_compiles_at_500_hz_and_reads_airframe(model: mujoco.MjModel) -> None:
    assert model.opt.timestep == pytest.approx(0.002)
    af = Airframe.from_model(model)
    assert af.mass_kg == pytest.approx(2.5)
    assert np.linalg.norm(af.rotor_pos_m[:, :2], axis=1) == pytest.approx([0.3] * 4, abs=1e-3)
    assert 0.03 <= af.motor_time_constant_s <= 0.05
    assert 4 * af.max_thrust_newton > 2.0 * af.mass_kg * af.gravity_m_s2  # thrust-to-weight above 2
    assert sorted(af.rotor_spin) == [-1, -1, 1, 1]
    assert af.rotor_speed_rad_s(np.array([0.0, af.max_thrust_newton]))[0] == 0.0


def test_rests_on_ground_without_warnings(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    for _ in range(1500):
        mujoco.mj_step(model, data)
    assert warnings_raised(data) == {}
    feet_z = [data.geom(f"foot{i}").xpos[2] - model.geom(f"foot{i}").size[0] for i in range(4)]
    assert np.abs(feet_z).max() < 2e-3  # standing on the take-off field (height 0)
    assert np.abs(data.qvel).max() < 1e-6
    assert np.abs(data.act).max() == 0.0  # motors stopped


def test_heightfield_is_the_terrain_grid(model: mujoco.MjModel, terrain: Terrain) -> None:
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    g = terrain.grid_xy_m
    geomid = np.zeros(1, np.int32)
    for ix, iy in [(3, 100), (64, 64), (120, 7), (90, 33)]:
        top = np.array([g[ix], g[iy], 1000.0])
        dist = mujoco.mj_ray(model, data, top, np.array([0.0, 0.0, -1.0]), None, 1, model.body("quad").id, geomid)
        assert top[2] - dist == pytest.approx(terrain.heights_m[iy, ix], abs=1e-3)


def test_hover_keyframe_holds_open_loop(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("hover").id)
    af = Airframe.from_model(model)
    assert data.ctrl[:4].sum() == pytest.approx(af.mass_kg * af.gravity_m_s2, rel=1e-5)
    for _ in range(500):
        mujoco.mj_step(model, data)
    assert np.linalg.norm(data.qpos[:3] - [0.0, 0.0, 10.0]) < 1e-3
    assert warnings_raised(data) == {}


def test_drag_is_linear_in_body_velocity(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("hover").id)
    data.qvel[:3] = [4.0, -2.0, 1.0]
    mujoco.mj_forward(model, data)
    af = Airframe.from_model(model)
    drag = data.actuator_force[[model.actuator(f"drag_{a}").id for a in "xyz"]]
    np.testing.assert_allclose(drag, -af.drag_newton_s_m * data.qvel[:3], rtol=1e-9)


def test_rejects_bad_physics_rate(terrain: Terrain) -> None:
    with pytest.raises(ValueError, match="physics_rate_hz"):
        build_model(terrain, physics_rate_hz=50.0)
