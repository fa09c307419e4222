"""Sub-pixel disparity against the renderer's depth (issue 11, Sec. 3): ``scenarios.disparity_bench``.

The must-have: on rendered MuJoCo frames at 10 m and 150 m above ground (and 40 m, where the disparities reach
1-2 px), the B-spline refinement's median error is below 0.005 px in every populated bin, and the linear one's pull
toward whole pixels shows. The frames are rendered twice as fine and averaged over each sensor pixel's area
(``supersample=2``), without noise: the renderer's own point-sampled 640x480 images alias in the far field, which
pulls any matcher by -0.007 px at 0.1-0.3 px (measured in the closing note of issue 11), and the noise would need
thousands of features per bin to resolve 0.005 px. 6-10 frames per altitude, about 5-8 s each on 2 cores.
"""

import dataclasses

import numpy as np
import pytest

from estimator.vo import VoConfig
from scenarios import disparity_bench as bench

pytestmark = pytest.mark.render
FAR_EDGES_PX = np.array([0.1, 0.3, 0.5, 0.7, 0.9, 2.0])  # 150 m: 0.1-0.9 px
MID_EDGES_PX = np.array([1.0, 1.5, 2.0, 3.0])  # 40 m: 1-2 px and beyond
NEAR_EDGES_PX = np.array([2.0, 4.0, 8.0, 16.0])  # 10 m
MIN_COUNT = 40


@pytest.fixture(scope="module")
def fine_renderer():
    from sim_world.render import CameraConfig, GLUnavailableError, RenderWorldConfig, StereoRenderer
    from sim_world.terrain import Terrain

    cam = CameraConfig()
    cam = dataclasses.replace(cam, width_px=2 * cam.width_px, height_px=2 * cam.height_px, fx_px=2 * cam.fx_px)
    terrain = Terrain()
    try:
        r = StereoRenderer(RenderWorldConfig(), cam, terrain, seed=7)
    except GLUnavailableError as e:
        pytest.skip(str(e))
    yield r, terrain
    r.close()


# (altitude, bins, frames). The B-spline's residual on these frames (200 per altitude, closing note) pushes toward
# half pixels by up to 0.0035 px at 1.2-1.4 and 1.6-1.8 px at 40 m, so 40 m gets half-pixel-wide bins and more frames.
CASES = [(10.0, NEAR_EDGES_PX, 6), (40.0, MID_EDGES_PX, 10), (150.0, FAR_EDGES_PX, 6)]


@pytest.mark.parametrize(("altitude_m", "edges_px", "frames"), CASES)
def test_bspline_disparity_is_unbiased_on_rendered_frames(fine_renderer, altitude_m, edges_px, frames):
    renderer, terrain = fine_renderer
    poses = bench.level_poses(terrain, altitude_m, frames, seed=1)
    s = bench.measure(renderer, poses, VoConfig(), ("bspline", "linear"), clean=True, supersample=2)
    rows = bench.bin_stats(s.true_px, s.error_px["bspline"], edges_px, MIN_COUNT)
    assert len(rows) >= 3, f"{len(rows)} bins with {MIN_COUNT} features"
    for r in rows:
        assert abs(r.median_px) < 0.005, f"[{r.lo_px}, {r.hi_px}) px: bias {r.median_px:+.4f} px of {r.n}"
        assert r.robust_sigma_px < 0.05
    if altitude_m >= 150.0:  # the pull toward whole pixels of linear interpolation, which this test is there to catch
        linear = bench.bin_stats(s.true_px, s.error_px["linear"], edges_px, MIN_COUNT)
        assert max(r.median_px for r in linear) > 0.01


def test_true_disparity_is_exact_on_a_plane_and_refuses_discontinuities() -> None:
    fb = 134.07
    v, u = np.mgrid[0:60, 0:80].astype(float)
    disp = 0.2 + 0.01 * v + 0.003 * u  # a plane: 1/z affine in the image
    z = fb / disp
    z[:, 50:] *= 1.5  # a depth step at column 50
    uv = np.array([[20.3, 30.6], [48.0, 30.0], [65.0, 30.0], [2.0, 30.0]])
    d = bench.true_disparity(z, z, uv, fb, 5)
    assert d[0] == pytest.approx(0.2 + 0.01 * 30.6 + 0.003 * 20.3, abs=1e-9)
    assert np.isnan(d[1])  # its window straddles the step
    assert d[2] == pytest.approx((0.2 + 0.3 + 0.003 * 65.0) / 1.5, abs=1e-9)
    assert np.isnan(d[3])  # window leaves the image
    hidden = z.copy()
    hidden[:, :30] = 5.0  # the right camera sees something nearer where the left feature should be
    assert np.isnan(bench.true_disparity(z, hidden, uv[:1], fb, 5)).all()


def test_bad_arguments_are_one_line(capsys) -> None:
    assert bench.main(["--frames", "0"]) == 2
    assert capsys.readouterr().err.strip().startswith("error: --frames")
