"""The terrain meshes: the finest level is the flown ground, coarser levels stay within their stated error,
levels are chosen by their error on screen, and no crack opens between tiles at different levels."""

import dataclasses

import mujoco
import numpy as np
import pytest
from conftest import R_wb_heading

from sim_world.quadrotor import build_model
from sim_world.render import CameraConfig, RenderWorldConfig, StereoRenderer
from sim_world.render.terrain_mesh import decimation_error_m
from sim_world.render.world import GROUP_HIDDEN, build_world

pytestmark = pytest.mark.render

WORLD = RenderWorldConfig(texture_px=1024, trees=0, buildings=0, cars=0)


@pytest.fixture(scope="module")
def render_world(terrain):
    w = build_world(WORLD, CameraConfig(), terrain)
    mujoco.mj_forward(w.model, w.data)
    return w


def _ray_down(model, data, x, y, group=None, geom=-1):
    """Height of the first surface under (x, y) in ``group`` (or only ``geom``), from 1 km up."""
    groups = None
    if group is not None:
        groups = np.zeros(6, np.uint8)
        groups[group] = 1
    top, down = np.array([x, y, 1000.0]), np.array([0.0, 0.0, -1.0])
    if geom >= 0:
        d = mujoco.mj_rayMesh(model, data, geom, top, down)
    else:
        d = mujoco.mj_ray(model, data, top, down, groups, 1, -1, np.zeros(1, np.int32))
    assert d >= 0, f"no surface under ({x}, {y})"
    return 1000.0 - d


def test_finest_level_is_the_physics_heightfield(terrain, render_world):
    phys = build_model(terrain)
    phys_data = mujoco.MjData(phys)
    mujoco.mj_forward(phys, phys_data)
    w = render_world
    half = terrain.config.size_m / 2
    tiles = int(np.sqrt(w.terrain_geom_ids.shape[0]))
    tile_m = terrain.config.size_m / tiles
    rng = np.random.default_rng(3)
    for x, y in rng.uniform(-half + 1.0, half - 1.0, (300, 2)):
        j, i = int((x + half) // tile_m), int((y + half) // tile_m)
        z_render = _ray_down(w.model, w.data, x, y, geom=int(w.terrain_geom_ids[i * tiles + j, 0]))
        z_phys = _ray_down(phys, phys_data, x, y, group=[0, 1, 2])
        assert z_render == pytest.approx(z_phys, abs=1e-3)


def test_each_level_stays_within_its_stated_error(terrain, render_world):
    w = render_world
    lod = w.terrain
    g = terrain.grid_xy_m
    for tile in (0, 27, 63):
        lo, hi = lod.box_lo_m[tile], lod.box_hi_m[tile]
        cols, rows = np.flatnonzero((g >= lo[0]) & (g < hi[0])), np.flatnonzero((g >= lo[1]) & (g < hi[1]))
        for level in range(1, lod.error_m.shape[1]):
            geom = int(w.terrain_geom_ids[tile, level])
            dev = max(
                abs(_ray_down(w.model, w.data, g[c] + 1e-4, g[r] + 1e-4, geom=geom) - terrain.heights_m[r, c])
                for c in cols
                for r in rows
            )
            assert dev == pytest.approx(lod.error_m[tile, level], abs=2e-3)  # at the grid's samples


def _coarse_height(H, step, r, c):
    """Height at fine sample (r, c) on the every-step-th-sample mesh, by solving for the plane of the coarse
    triangle (split sw-ne) that contains it."""
    R, C = r // step * step, c // step * step
    R1, C1 = min(R + step, H.shape[0] - 1), min(C + step, H.shape[1] - 1)
    corners = [(R, C), (R, C1), (R1, C1)] if c - C >= r - R else [(R, C), (R1, C1), (R1, C)]
    A = np.array([[cc, rr, 1.0] for rr, cc in corners])
    a, b, d = np.linalg.solve(A, np.array([H[rr, cc] for rr, cc in corners]))
    return a * c + b * r + d


def test_decimation_error_matches_the_coarse_triangles_and_is_zero_for_planes():
    x, y = np.meshgrid(np.arange(17.0), np.arange(17.0))
    assert decimation_error_m(0.3 * x - 0.2 * y + 5.0, 8) == pytest.approx(0.0, abs=1e-12)
    H = np.random.default_rng(0).normal(0.0, 1.0, (17, 17))
    assert decimation_error_m(H, 1) == 0.0
    for step in (2, 4, 8):
        brute = max(abs(_coarse_height(H, step, r, c) - H[r, c]) for r in range(16) for c in range(16))
        assert decimation_error_m(H, step) == pytest.approx(brute, rel=1e-12)


def test_levels_are_chosen_by_their_error_on_screen(render_world):
    lod = render_world.terrain
    fx = CameraConfig().fx_px
    p = np.array([100.0, -300.0, 160.0])
    level = lod.levels_for(p, fx, 0.5)
    dist = np.linalg.norm(np.clip(p, lod.box_lo_m, lod.box_hi_m) - p, axis=1)
    chosen = lod.error_m[np.arange(len(level)), level]
    assert (fx * chosen <= 0.5 * dist + 1e-9).all()
    coarser = np.minimum(level + 1, lod.error_m.shape[1] - 1)
    too_coarse = fx * lod.error_m[np.arange(len(level)), coarser] > 0.5 * dist
    assert too_coarse[coarser > level].all()  # the next level up would show its error
    assert level.min() == 0 and level.max() == lod.error_m.shape[1] - 1
    assert (lod.levels_for(p, fx, 0.0) == 0).all()
    assert (lod.levels_for(p, fx, 2.0) >= level).all()


def test_levels_of_detail_leave_no_cracks_and_barely_change_the_image(terrain):
    p = np.array([200.0, 150.0, float(terrain.height_m(200.0, 150.0)) + 150.0])
    R = R_wb_heading(30.0)
    images, holes = [], []
    for err_px in (0.0, WORLD.terrain_lod_error_px):
        with StereoRenderer(dataclasses.replace(WORLD, terrain_lod_error_px=err_px), CameraConfig(), terrain, 1) as r:
            images.append(r.render_clean(p, R)[0].astype(float))
            z_left, _ = r.depth(p, R)
            holes.append(int(np.isinf(z_left[200:]).sum()))  # below the horizon (about row 150) all is ground
            tiles_drawn = (r.world.model.geom_group[r.world.terrain_geom_ids] != GROUP_HIDDEN).sum(axis=0)
    assert holes == [0, 0]
    assert tiles_drawn[1:].sum() > tiles_drawn[0]  # most tiles in view are drawn coarser
    assert np.abs(images[0] - images[1]).mean() < 0.5
