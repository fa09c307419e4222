"""The images carry enough, well-spread, matchable features at 10 m and 150 m above ground; they repeat."""

import cv2
import numpy as np
import pytest
from conftest import R_wb_heading

pytestmark = pytest.mark.render

SITES = [(0.0, 0.0, 90.0), (350.0, -420.0, 200.0), (-600.0, 500.0, 330.0)]  # x, y, NED yaw


def _features_and_matches(left, right):
    orb = cv2.ORB_create(nfeatures=3000, fastThreshold=12)
    kl, dl = orb.detectAndCompute(left, None)
    kr, dr = orb.detectAndCompute(right, None)
    matches = (
        cv2.BFMatcher(cv2.NORM_HAMMING, crossCheck=True).match(dl, dr) if dl is not None and dr is not None else []
    )
    pairs = [(kl[m.queryIdx].pt, kr[m.trainIdx].pt) for m in matches if m.distance < 50]
    pairs = [(pl, pr) for pl, pr in pairs if abs(pl[1] - pr[1]) <= 1.0 and -1.0 <= pl[0] - pr[0] <= 64.0]
    return kl, pairs


def _grid_coverage(keypoints, sky, n=4):
    H, W = sky.shape
    counts = np.zeros((n, n), int)
    for k in keypoints:
        x, y = k.pt
        counts[min(n - 1, int(y * n / H)), min(n - 1, int(x * n / W))] += 1
    ground = np.array(
        [
            [sky[i * H // n : (i + 1) * H // n, j * W // n : (j + 1) * W // n].mean() < 0.5 for j in range(n)]
            for i in range(n)
        ]
    )
    return (counts[ground] >= 3).mean(), counts


@pytest.mark.parametrize("agl_m", [10.0, 150.0])
@pytest.mark.parametrize("site", SITES)
def test_features_spread_and_stereo_matches(default_renderer, terrain, site, agl_m):
    r = default_renderer
    x, y, yaw = site
    p = np.array([x, y, float(terrain.height_m(x, y)) + agl_m])
    R = R_wb_heading(yaw)
    frame = r.render(1.0, p, R)
    z_left, _ = r.depth(p, R)
    kl, pairs = _features_and_matches(frame.left, frame.right)
    coverage, counts = _grid_coverage(kl, np.isinf(z_left))
    assert len(kl) >= 300, f"{len(kl)} ORB features"
    assert coverage >= 0.8, f"features per 4x4 cell:\n{counts}"
    assert len(pairs) >= 100, f"{len(pairs)} left-right matches"
    true_disp = np.array([r.calib.fx_px * r.calib.baseline_m / z_left[round(pl[1]), round(pl[0])] for pl, _ in pairs])
    meas_disp = np.array([pl[0] - pr[0] for pl, pr in pairs])
    correct = np.abs(meas_disp - true_disp) < 1.5
    assert correct.mean() > 0.6, f"only {correct.mean():.0%} of matches agree with the true disparity"
    if agl_m >= 150.0:
        assert np.median(true_disp) < 1.5  # nothing makes the high-altitude stereo easier than the geometry


def test_same_frame_twice_same_bytes_and_noise_changes_per_frame(default_renderer):
    r = default_renderer
    p, R = np.array([10.0, 5.0, 12.0]), R_wb_heading(30.0)
    a = r.render(2.0, p, R)
    r.render(2.1, p + 5.0, R)
    b = r.render(2.0, p, R)
    assert a.left.tobytes() == b.left.tobytes() and a.right.tobytes() == b.right.tobytes()
    c = r.render(2.1, p, R)
    assert a.left.tobytes() != c.left.tobytes()
    assert a.left.dtype == np.uint8 and a.left.shape == (480, 640) and a.calib is r.calib


def test_motion_blur_needs_velocities(terrain):
    import dataclasses

    from sim_world.render import CameraConfig, RenderWorldConfig, StereoRenderer

    cam = dataclasses.replace(CameraConfig(), blur_exposure_s=0.01)
    world = RenderWorldConfig(texture_px=512, trees=0, buildings=0, cars=0)
    with StereoRenderer(world, cam, terrain, seed=1) as r:
        with pytest.raises(ValueError, match="needs v_w_m_s"):
            r.render(0.0, np.array([0.0, 0.0, 10.0]), R_wb_heading(0.0))
        f = r.render(0.0, np.array([0.0, 0.0, 10.0]), R_wb_heading(0.0), np.array([15.0, 0, 0]), np.zeros(3))
        sharp = r.expose(0.0, *r.render_clean(np.array([0.0, 0.0, 10.0]), R_wb_heading(0.0)))
        lap = [cv2.Laplacian(img, cv2.CV_32F)[300:].var() for img in (f.left, sharp.left)]
        assert lap[0] < lap[1]  # blurred
