"""Statistics of the image-formation model against its configured parameters."""

import dataclasses

import numpy as np
import pytest

from sim_world.render.config import CameraConfig, RenderWorldConfig
from sim_world.render.sensor import expose, frame_rng, unit_noise
from sim_world.render.sky import SkyFill


def test_unit_noise_is_white_gaussian_and_repeats_with_its_generator():
    x = unit_noise(np.random.default_rng(1), (1000, 1000)).astype(np.float64)
    assert abs(x.mean()) < 0.005
    assert x.std() == pytest.approx(1.0, abs=0.005)
    assert abs(np.mean(x**3)) < 0.01
    assert np.mean(x**4) == pytest.approx(3.0, abs=0.05)  # Gaussian kurtosis
    assert np.mean(np.abs(x) > 3.0) == pytest.approx(2.7e-3, rel=0.1)  # Gaussian tails
    for lag in (x[:, 1:] * x[:, :-1], x[1:] * x[:-1], x.ravel()[640:] * x.ravel()[:-640]):  # 4 sigma of N = 1e6
        assert abs(lag.mean()) < 0.004  # neighbours along rows, columns and at the image width: uncorrelated
    assert np.array_equal(unit_noise(np.random.default_rng(1), (1000, 1000)), x.astype(np.float32))
    two = np.random.default_rng(2)
    assert not np.array_equal(unit_noise(two, (8, 8)), unit_noise(two, (8, 8)))


@pytest.mark.parametrize("signal_dn", [20, 100, 200])
def test_read_plus_shot_noise_matches_config(signal_dn):
    cam = CameraConfig(read_noise_dn=2.0, shot_gain_dn=0.08)
    img = np.full((480, 640), signal_dn, np.uint8)
    out = expose(img, cam, frame_rng(3, 0.1)).astype(np.float64)
    expected = np.sqrt(2.0**2 + 0.08 * signal_dn + 1.0 / 12.0)  # + uniform quantisation
    assert out.mean() == pytest.approx(signal_dn, abs=0.05)
    assert out.std() == pytest.approx(expected, rel=0.02)
    out_f = expose(img.astype(np.float32), cam, frame_rng(3, 0.1)).astype(np.float64)
    assert out_f.std() == pytest.approx(expected, rel=0.02)


def test_exposure_jitter_std():
    cam = CameraConfig(read_noise_dn=0.0, shot_gain_dn=0.0, exposure_jitter=0.05)
    img = np.full((4, 4), 100, np.uint8)
    gains = np.array([expose(img, cam, frame_rng(1, 0.1 * k)).mean() / 100.0 for k in range(2000)])
    assert gains.mean() == pytest.approx(1.0, abs=0.005)
    assert gains.std() == pytest.approx(0.05, rel=0.08)


def test_noise_off_is_identity():
    cam = CameraConfig(read_noise_dn=0.0, shot_gain_dn=0.0)
    img = np.random.default_rng(0).integers(0, 256, (48, 64), dtype=np.uint8)
    assert expose(img, cam, frame_rng(1, 0.0)) is img


def test_frame_rng_repeats_and_differs_between_frames_and_seeds():
    a = frame_rng(5, 1.2).bytes(16)
    assert a == frame_rng(5, 1.2).bytes(16)
    assert a != frame_rng(5, 1.3).bytes(16)
    assert a != frame_rng(6, 1.2).bytes(16)
    with pytest.raises(ValueError, match="t_s"):
        frame_rng(5, -1.0)


def test_sky_fill_only_touches_empty_pixels_and_brightens_downwards_to_the_horizon():
    world = RenderWorldConfig()
    K = np.array([[327.0, 0, 319.5], [0, 327.0, 239.5], [0, 0, 1]])
    sky = SkyFill(world, K, 640, 480)
    R_wc = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])  # looking north, level (z_c = north, y_c = down)
    img = np.zeros((480, 640), np.uint8)
    img[300:] = 77
    (out,) = sky.fill((img,), R_wc)
    assert (out[300:] == 77).all()
    col = out[:240, 320].astype(float)
    assert col[0] < col[-1]  # darker up towards the zenith
    assert col[-1] == pytest.approx(world.sky_horizon_dn, abs=8)  # coarse-grid interpolation at the horizon
    assert out[0, 320] == pytest.approx(
        world.sky_horizon_dn + (world.sky_zenith_dn - world.sky_horizon_dn) * np.sqrt(np.sin(np.arctan(239.5 / 327))),
        abs=3,
    )


def test_camera_config_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        CameraConfig().fx_px = 1.0
