"""Row-wise stereo matching with sub-pixel disparity."""

import cv2
import numpy as np

from estimator.vo.features import detect_grid
from estimator.vo.stereo_matching import match_rows
from estimator.vo.synthetic import ground_texture


def _pair(d_true: float):
    """A band-limited image and its exact sub-pixel shift right(u) = left(u + d) (Fourier shift theorem)."""
    base = cv2.GaussianBlur(ground_texture(1024, 3).astype(np.float64), (0, 0), 1.0)[:480, :640]
    shifted = np.real(np.fft.ifft2(np.fft.fft2(base) * np.exp(2j * np.pi * np.fft.fftfreq(640)[None, :] * d_true)))
    return np.clip(base + 0.5, 0, 255).astype(np.uint8), np.clip(shifted + 0.5, 0, 255).astype(np.uint8)


def test_subpixel_disparity_large_and_small() -> None:
    for d_true in (12.37, 0.42):
        left, right = _pair(d_true)
        uv = detect_grid(left, np.zeros((0, 2)), 8, 6, 5, 10, 40)
        d = match_rows(left, right, uv, np.full(len(uv), -1.0), np.full(len(uv), 64.0), 3, 0.8, 2.0)
        found = np.isfinite(d)
        assert found.mean() > 0.9
        assert np.median(np.abs(d[found] - d_true)) < 0.03


def test_textureless_and_out_of_range_rejected() -> None:
    flat = np.full((480, 640), 120, np.uint8)
    d = match_rows(flat, flat, np.array([[320.0, 240.0]]), np.array([-1.0]), np.array([64.0]), 3, 0.8, 2.0)
    assert np.isnan(d).all()
    left, right = _pair(20.0)
    uv = np.array([[320.0, 240.0], [2.0, 240.0]])
    d = match_rows(left, right, uv, np.array([-1.0, -1.0]), np.array([10.0, 10.0]), 3, 0.8, 2.0)
    assert np.isnan(d).all()  # true disparity outside the search range; patch outside the image
