"""Shared render fixtures: one default world per test session (the texture comes from the on-disk cache)."""

from __future__ import annotations

import numpy as np
import pytest

from measurements.so3 import R_from_euler_zyx
from sim_world.terrain import Terrain, TerrainConfig

R_ENU_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])


def R_wb_heading(yaw_deg: float, pitch_deg: float = 0.0, roll_deg: float = 0.0) -> np.ndarray:
    """Body FRD in world ENU for a NED yaw (0 = north, 90 = east), pitch and roll."""
    return R_ENU_NED @ R_from_euler_zyx(np.deg2rad(roll_deg), np.deg2rad(pitch_deg), np.deg2rad(yaw_deg))


@pytest.fixture(scope="session")
def terrain() -> Terrain:
    return Terrain(TerrainConfig())


@pytest.fixture(scope="session")
def default_renderer(terrain):
    from sim_world.render import CameraConfig, RenderWorldConfig, StereoRenderer

    with StereoRenderer(RenderWorldConfig(), CameraConfig(), terrain, seed=7) as r:
        yield r
