"""Row-wise stereo matching with sub-pixel disparity."""

import cv2
import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from estimator.vo.features import detect_grid
from estimator.vo.stereo_matching import _right_patches, _row_pairs, match_rows
from estimator.vo.synthetic import ground_texture


def _pair(d_true: float, blur_px: float = 1.0, noise_grey: float = 0.0, seed: int = 0):
    """A band-limited image and its exact sub-pixel shift right(u) = left(u + d) (Fourier shift theorem)."""
    base = cv2.GaussianBlur(ground_texture(1024, 3).astype(np.float64), (0, 0), blur_px)[:480, :640]
    shifted = np.real(np.fft.ifft2(np.fft.fft2(base) * np.exp(2j * np.pi * np.fft.fftfreq(640)[None, :] * d_true)))
    rng = np.random.default_rng(seed)
    left, right = (np.clip(a + rng.normal(0.0, noise_grey, a.shape) + 0.5, 0, 255) for a in (base, shifted))
    return left.astype(np.uint8), right.astype(np.uint8)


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


def test_subpixel_disparity_is_unbiased_across_fractions() -> None:
    """No pull toward whole pixels (issue 11, Sec. 3): mean error under 0.005 px at every shift in 0.1-2 px on
    a sharp texture (0.7 px blur) with 1.5 grey pixel noise; the linear-interpolation LK it replaced gave
    -0.010 px at 0.25 and 1.25 px, +0.010 px at 0.75 px here (-0.027 / +0.027 px with 0.5 px blur). Precision
    (std) stays a few hundredths of a pixel."""
    rng = np.random.default_rng(1)
    uv = np.column_stack([rng.uniform(40, 600, 400), rng.uniform(20, 460, 400)])
    biased = []
    for k, d_true in enumerate((0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9, 1.25, 1.6, 2.0)):
        left, right = _pair(d_true, blur_px=0.7, noise_grey=1.5, seed=k)
        d = match_rows(left, right, uv, np.full(len(uv), -1.0), np.full(len(uv), 8.0), 3, 0.85, 3.0, "bspline")
        lin = match_rows(left, right, uv, np.full(len(uv), -1.0), np.full(len(uv), 8.0), 3, 0.85, 3.0, "linear")
        found = np.isfinite(d)
        assert found.mean() > 0.95
        assert abs(np.mean(d[found]) - d_true) < 0.005, d_true
        biased.append(np.nanmean(lin) - d_true)
        assert np.std(d[found]) < 0.05
    assert max(np.abs(biased)) > 0.005  # the linear refinement's pull, which the test is there to catch


def test_right_patches_equal_the_clipped_pixel_gather() -> None:
    """The sliding-window gather of ``match_rows`` reads what right[v + i, clip(u - d + j)] reads, for every
    searched disparity: windows that end one column past the right edge (d down to -3) included."""
    rng = np.random.default_rng(4)
    h, w, r = 40, 60, 3
    right = rng.integers(0, 256, (h, w), dtype=np.uint8)
    ui = np.array([r, 10, 30, w - r - 3, w - r - 3, w - r - 4])
    vi = rng.integers(r, h - r, len(ui))
    d = np.stack([np.arange(-3, 9)] * len(ui))
    searched = ui[:, None] - d - r >= 1
    offs = np.arange(-r, r + 1)
    cols = np.clip(ui[:, None, None] - d[:, :, None] + offs, 0, w - 1)
    expected = right[(vi[:, None] + offs)[:, None, :, None], cols[:, :, None, :]]
    got = _right_patches(right, ui, vi, d, r)
    assert searched.sum() > 30 and (ui[:, None] - d + r >= w)[searched].any()  # the clipped column is exercised
    np.testing.assert_array_equal(got[searched], expected[searched])


def test_row_pairs_equal_the_pixel_gather_at_the_edges() -> None:
    """The refinement's windowed gather, and its per-pixel path where clipping breaks a run of columns."""
    rng = np.random.default_rng(5)
    h, w, r = 40, 60, 3
    P = 2 * r + 1
    right = rng.integers(0, 256, (h, w), dtype=np.uint8)
    vi = rng.integers(r, h - r, 9)
    x = rng.uniform(-6.0, w + 3.0, 9)
    x[:3] = [-2.5, 20.25, w - 4.5]
    x0 = np.clip(np.floor(x[:, None, None] + np.arange(-r, r + 1)).astype(int), 0, w - 2)  # (M, 1, P)
    rows = vi[:, None, None] + np.arange(-r, r + 1)[:, None]
    R0, R1 = _row_pairs(right, sliding_window_view(right, (P, P + 1)), rows, x0)
    broken = (x0[:, 0, :] != x0[:, 0, :1] + np.arange(P)).any(axis=1)
    assert broken.any() and not broken.all()
    np.testing.assert_array_equal(R0, right[rows, x0].astype(np.float32))
    np.testing.assert_array_equal(R1, right[rows, x0 + 1].astype(np.float32))
