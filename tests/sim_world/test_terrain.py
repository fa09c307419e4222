"""Terrain: take-off origin at height 0, seeded determinism, realistic relief."""

from __future__ import annotations

import numpy as np
import pytest

from sim_world.terrain import Terrain, TerrainConfig


def test_origin_is_at_height_zero_on_a_flat_field() -> None:
    t = Terrain(TerrainConfig(seed=5))
    assert float(t.height_m(0.0, 0.0)) == pytest.approx(0.0, abs=1e-9)
    ring = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
    r = 0.9 * t.config.flat_radius_m
    assert np.abs(t.continuous_height_m(r * np.cos(ring), r * np.sin(ring))).max() < 1e-9


def test_same_seed_same_bytes_other_seed_other_terrain() -> None:
    a, b = Terrain(TerrainConfig(seed=11)), Terrain(TerrainConfig(seed=11))
    assert a.heights_m.tobytes() == b.heights_m.tobytes()
    c = Terrain(TerrainConfig(seed=12))
    assert np.abs(a.heights_m - c.heights_m).max() > 1.0


@pytest.mark.parametrize("relief_m", [20.0, 40.0, 120.0])
def test_relief_scales_with_config(relief_m: float) -> None:
    h = Terrain(TerrainConfig(seed=2, relief_m=relief_m)).heights_m
    assert 0.6 * relief_m < float(np.ptp(h)) < 2.5 * relief_m
    assert np.std(h) == pytest.approx(relief_m / 4.0, rel=0.5)


def test_height_query_is_bilinear_in_the_grid() -> None:
    t = Terrain(TerrainConfig(seed=4))
    g = t.grid_xy_m
    assert float(t.height_m(g[10], g[20])) == pytest.approx(t.heights_m[20, 10])
    mid = float(t.height_m(0.5 * (g[10] + g[11]), g[20]))
    assert mid == pytest.approx(0.5 * (t.heights_m[20, 10] + t.heights_m[20, 11]))
