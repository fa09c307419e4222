"""Rendered geometry against the calibration: projection of known points, depth, disparity."""

import dataclasses

import cv2
import mujoco
import numpy as np
import pytest
from conftest import R_wb_heading

from sim_world.render import CameraConfig, RenderWorldConfig, StereoRenderer
from sim_world.render.calibration import make_calibration
from sim_world.render.world import GROUP_VISIBLE

pytestmark = pytest.mark.render

P_W = np.array([40.0, -25.0, 30.0])
R_WB = R_wb_heading(70.0, pitch_deg=3.0, roll_deg=-4.0)
POINTS_C = np.array([[0.0, 0.0, 20.0], [3.1, -2.2, 16.0], [-4.4, 1.7, 25.0], [6.0, 4.0, 18.0], [-7.3, -5.1, 30.0]])


def _project(calib, X_c):
    return np.array([calib.fx_px * X_c[0] / X_c[2] + calib.cx_px, calib.fy_px * X_c[1] / X_c[2] + calib.cy_px])


@pytest.fixture(scope="module")
def marker_scene(terrain):
    cam = CameraConfig()
    calib = make_calibration(cam)
    R_wc = R_WB @ calib.T_bc[:3, :3]
    p_wc = P_W + R_WB @ calib.T_bc[:3, 3]
    markers = [tuple(p_wc + R_wc @ X) for X in POINTS_C]
    world = RenderWorldConfig(
        texture_px=1024, trees=0, buildings=0, cars=0, markers_m=tuple(markers), marker_radius_m=0.25
    )
    with StereoRenderer(world, cam, terrain, seed=1) as r:
        yield r, calib


def _blob_centres(img):
    _, _, stats, centroids = cv2.connectedComponentsWithStats((img >= 250).astype(np.uint8))
    return centroids[1:][stats[1:, cv2.CC_STAT_AREA] >= 3]


@pytest.mark.parametrize("eye", [0, 1])
def test_known_points_render_where_the_calibration_projects_them(marker_scene, eye):
    r, calib = marker_scene
    img = r.render_clean(P_W, R_WB)[eye]
    found = _blob_centres(img)
    assert len(found) == len(POINTS_C)
    for X_c in POINTS_C:
        uv = _project(calib, X_c - [eye * calib.baseline_m, 0.0, 0.0])
        err = np.min(np.linalg.norm(found - uv, axis=1))
        assert err < 0.3, f"point {X_c} in cam{eye}: rendered {err:.2f} px from its projection {uv}"


def test_depth_agrees_with_ray_casting(marker_scene):
    r, calib = marker_scene
    z_left, _ = r.depth(P_W, R_WB)
    m, d = r.world.model, r.world.data
    R_wc = R_WB @ calib.T_bc[:3, :3]
    p_wc = P_W + R_WB @ calib.T_bc[:3, 3]
    drawn = np.zeros(6, np.uint8)
    drawn[[0, GROUP_VISIBLE]] = 1  # what the last render drew: no hidden levels of detail or culled pieces
    rng = np.random.default_rng(0)
    checked = 0
    for u, v in zip(rng.integers(0, 640, 60), rng.integers(240, 480, 60), strict=True):
        ray_c = np.array([(u - calib.cx_px) / calib.fx_px, (v - calib.cy_px) / calib.fy_px, 1.0])
        geom = np.array([-1], np.int32)
        dist = mujoco.mj_ray(m, d, p_wc, R_wc @ ray_c / np.linalg.norm(ray_c), drawn, 1, -1, geom)
        if dist < 0 or not np.isfinite(z_left[v, u]):
            continue
        z_ray = dist / np.linalg.norm(ray_c)
        assert z_left[v, u] == pytest.approx(z_ray, rel=2e-3, abs=2e-3)
        checked += 1
    assert checked > 40
    assert np.isinf(z_left[0]).mean() > 0.9  # the top row is sky


def test_right_image_is_the_left_shifted_by_fx_B_over_Z(default_renderer, terrain):
    r = default_renderer
    p = np.array([120.0, 60.0, float(terrain.height_m(120.0, 60.0)) + 10.0])
    R = R_wb_heading(20.0)
    left, right = (img.astype(np.float32) for img in r.render_clean(p, R))
    z_left, _ = r.depth(p, R)
    calib = r.calib
    disp = (calib.fx_px * calib.baseline_m / z_left).astype(np.float32)
    v, u = np.mgrid[0:480, 0:640].astype(np.float32)
    warped = cv2.remap(right, u - disp, v, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=-1)
    ok = np.isfinite(z_left) & (warped >= 0) & (disp > 2.0)
    assert ok.mean() > 0.3
    err_warped = np.median(np.abs(warped - left)[ok])
    err_unwarped = np.median(np.abs(right - left)[ok])
    assert err_warped < 2.0
    assert err_warped < 0.3 * err_unwarped


def test_bad_poses_are_refused_with_their_name(marker_scene):
    r, _ = marker_scene
    with pytest.raises(ValueError, match="p_w must be"):
        r.render(0.0, np.array([0.0, np.nan, 10.0]), R_WB)
    with pytest.raises(ValueError, match="R_wb must be a 3x3 rotation"):
        r.render(0.0, P_W, 2.0 * R_WB)


def test_terrain_tiles_render_the_same_ground(terrain):
    world = RenderWorldConfig(texture_px=1024, trees=0, buildings=0, cars=0)
    p, R = np.array([30.0, -20.0, float(terrain.height_m(30.0, -20.0)) + 40.0]), R_wb_heading(135.0, pitch_deg=-20.0)
    images = []
    for tiles in (1, 8):
        with StereoRenderer(dataclasses.replace(world, terrain_tiles=tiles), CameraConfig(), terrain, seed=1) as r:
            images.append(r.render_clean(p, R)[0].astype(float))
    assert np.abs(images[0] - images[1]).mean() < 0.5
    with pytest.raises(ValueError, match="terrain_tiles=3"):
        StereoRenderer(dataclasses.replace(world, terrain_tiles=3), CameraConfig(), terrain, seed=1)
