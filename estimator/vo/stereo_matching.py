"""Left-right matching along rectified rows with sub-pixel disparity (Sec. 3.1).

ZNCC over an integer disparity range per feature, then a 1-D Lucas-Kanade refinement along the row, on the
right image interpolated linearly (``subpixel="linear"``, the default) or by its cubic B-spline (``"bspline"``).
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy import ndimage


def match_rows(
    left: np.ndarray,
    right: np.ndarray,
    uv: np.ndarray,
    d_min_px: np.ndarray,
    d_max_px: np.ndarray,
    patch_radius_px: int,
    min_zncc: float,
    min_texture: float,
    subpixel: str = "linear",
) -> np.ndarray:
    """Disparity d = u_l - u_r (N,) of left features ``uv`` (N, 2), searched in [d_min, d_max] per feature.

    NaN where the patch leaves the image, is textureless (std below ``min_texture`` grey levels), the best
    ZNCC is below ``min_zncc``, or the best score sits on the edge of the search range.
    """
    n = len(uv)
    out = np.full(n, np.nan)
    if n == 0:
        return out
    h, w = left.shape
    r = patch_radius_px
    ui = np.rint(uv[:, 0]).astype(int)
    vi = np.rint(uv[:, 1]).astype(int)
    d_lo = np.floor(np.asarray(d_min_px, float)).astype(int) - 1
    d_hi = np.minimum(np.ceil(np.asarray(d_max_px, float)).astype(int) + 1, ui - r - 1)
    ok = (ui >= r) & (ui < w - r - 2) & (vi >= r) & (vi < h - r) & (d_hi >= d_lo + 2)
    if not ok.any():
        return out
    idx = np.flatnonzero(ok)
    ui, vi, d_lo, d_hi = ui[idx], vi[idx], d_lo[idx], d_hi[idx]
    P = 2 * r + 1
    L = sliding_window_view(left, (P, P))[vi - r, ui - r].reshape(len(idx), -1).astype(np.float32)
    Lz = L - L.mean(axis=1, keepdims=True)
    l_norm = np.linalg.norm(Lz, axis=1)
    n_d = int((d_hi - d_lo).max()) + 1
    d = d_lo[:, None] + np.arange(n_d)  # (M, D)
    valid_d = d <= d_hi[:, None]
    Rp = _right_patches(right, ui, vi, d, r).reshape(len(idx), n_d, -1).astype(np.float32)
    Rz = Rp - Rp.mean(axis=2, keepdims=True)
    score = np.einsum("mdp,mp->md", Rz, Lz) / np.maximum(np.linalg.norm(Rz, axis=2) * l_norm[:, None], 1e-6)
    score[~valid_d] = -2.0
    best = np.argmax(score, axis=1)
    m = np.arange(len(idx))
    good = (score[m, best] >= min_zncc) & (l_norm / np.sqrt(L.shape[1]) >= min_texture)
    good &= (best > 0) & (best < (d_hi - d_lo))
    d_sub = (d[m, best] + _parabola(score, best)).astype(float)
    d_sub = SUBPIXEL[subpixel](left, right, ui, vi, d_sub, r)
    good &= np.abs(d_sub - d[m, best]) < 1.0
    out[idx[good]] = d_sub[good]
    return out


def _right_patches(right: np.ndarray, ui: np.ndarray, vi: np.ndarray, d: np.ndarray, r: int) -> np.ndarray:
    """(M, D, P, P) patches of the right image centred on (u - d, v) for the disparities d (M, D), columns clipped
    to the image: right[v + i, clip(u - d + j)] for i, j in [-r, r].

    Exact for the searched disparities (d >= -3 and u - d - r >= 1, as ``match_rows`` sets them), whose windows
    start inside the image and end at most one column past it, read as the last column (the clip); windows
    of other disparities (those past a feature's range, scored -2) are clamped into the image.
    """
    w, P = right.shape[1], 2 * r + 1
    right_edge = np.concatenate([right, right[:, -1:]], axis=1)
    x0 = np.clip(ui[:, None] - d - r, 0, w + 1 - P)
    return sliding_window_view(right_edge, (P, P))[(vi - r)[:, None], x0]


def _parabola(score: np.ndarray, best: np.ndarray) -> np.ndarray:
    m = np.arange(len(best))
    s_0 = score[m, best]
    s_m = score[m, np.maximum(best - 1, 0)]
    s_p = score[m, np.minimum(best + 1, score.shape[1] - 1)]
    den = s_m - 2.0 * s_0 + s_p
    return np.where(den < -1e-9, 0.5 * (s_m - s_p) / np.where(den < -1e-9, den, -1.0), 0.0)


def _bspline3_weights(a: np.ndarray) -> np.ndarray:
    """Cubic B-spline weights (4, ...) of the taps at -1, 0, 1, 2 for the fraction ``a`` in [0, 1)."""
    b = a * a
    c = b * a
    return np.stack([(1.0 - a) ** 3, 3.0 * c - 6.0 * b + 4.0, -3.0 * c + 3.0 * b + 3.0 * a + 1.0, c]) / 6.0


_STRIP_MARGIN_PX = 12  # taps (2) + the largest step (2) + the prefilter's tail (0.27^8 < 3e-5)
PRESMOOTH_SIGMA_PX = 0.7  # along-row Gaussian on both images before the refinement


def _row_strips(img: np.ndarray, rows: np.ndarray, x_c: np.ndarray, half: int, sigma_px: float) -> np.ndarray:
    """(M, P, 2 half + 1) float rows of ``img`` centred on columns ``x_c``, smoothed along the row."""
    cols = np.clip(x_c[:, None, None] + np.arange(-half, half + 1), 0, img.shape[1] - 1)
    strip = img[rows, cols].astype(np.float64)
    return ndimage.gaussian_filter1d(strip, sigma_px, axis=2, mode="nearest") if sigma_px > 0 else strip


def _refine_bspline(
    left: np.ndarray,
    right: np.ndarray,
    ui: np.ndarray,
    vi: np.ndarray,
    d: np.ndarray,
    r: int,
    iterations: int = 4,
    presmooth_px: float = PRESMOOTH_SIGMA_PX,
) -> np.ndarray:
    """1-D Lucas-Kanade along the row: minimise sum (R(u - d + x) - L(u + x) - mean offset)^2 over d.

    Linear interpolation of the raw right image low-passes the patch by an amount that depends on the
    fractional shift and pulls disparities toward whole pixels (-0.015 to -0.027 px at 0.25 px, + as much at
    0.75 px on the synthetic texture); at 130 m, where the disparity is 0.3-1 px, that bias becomes the map's
    scale (Eq. 1, Eq. 4). Here both images are smoothed along the row (Gaussian ``presmooth_px``, the same on
    both, which leaves the shift unchanged), the right one is interpolated by its cubic B-spline (strips
    around each feature, prefiltered with ``scipy.ndimage.spline_filter1d``), and the Gauss-Newton step uses
    the left (template) gradient, so that the right image's noise does not correlate with the gradient (the
    noise-induced pull toward whole pixels). Measured bias below 0.005 px over 0.1-2 px on shifted texture
    (tests/estimator/vo/test_stereo_matching.py).
    """
    offs = np.arange(-r, r + 1)
    n_p = len(offs)
    rows = (vi[:, None] + offs)[:, :, None]  # (M, P, 1)
    m0 = _STRIP_MARGIN_PX // 2
    left_strip = _row_strips(left, rows, ui, m0 + r, presmooth_px)
    cl = ndimage.spline_filter1d(left_strip, order=3, axis=2, mode="mirror")
    g = 0.5 * (cl[:, :, m0 + 1 : m0 + n_p + 1] - cl[:, :, m0 - 1 : m0 + 2 * r])  # the spline's dL/du at the pixels
    L = left_strip[:, :, m0 : m0 + n_p]
    L = L - L.mean(axis=(1, 2), keepdims=True)
    g_norm = np.maximum(np.sum(g * g, axis=(1, 2)), 1e-6)
    x_c = np.rint(ui - d).astype(int)
    half = r + _STRIP_MARGIN_PX
    coef = ndimage.spline_filter1d(_row_strips(right, rows, x_c, half, presmooth_px), order=3, axis=2, mode="mirror")
    taps = np.arange(-1, n_p + 2)
    for _ in range(iterations):
        x = ui - d - x_c + half - r  # (M,) strip column of the patch's first pixel
        x0 = np.clip(np.floor(x).astype(int), 1, 2 * half - n_p - 1)
        w = _bspline3_weights(x - x0)
        sub = np.take_along_axis(coef, (x0[:, None] + taps)[:, None, :], axis=2)  # (M, P, P + 3)
        Rv = sum(w[j][:, None, None] * sub[:, :, j : j + n_p] for j in range(4))
        e = Rv - Rv.mean(axis=(1, 2), keepdims=True) - L
        d = d + np.sum(g * e, axis=(1, 2)) / g_norm  # e(d) ~ e - g dd: Gauss-Newton with the left gradient
    return d


def _refine_linear(
    left: np.ndarray, right: np.ndarray, ui: np.ndarray, vi: np.ndarray, d: np.ndarray, r: int, iterations: int = 3
) -> np.ndarray:
    """1-D Lucas-Kanade along the row: minimise sum (R(u - d + x) - L(u + x) - mean offset)^2 over d, with the
    right image linearly interpolated (pulls disparities toward whole pixels by up to ~0.01-0.03 px, see
    :func:`_refine_bspline`)."""
    w = left.shape[1]
    offs = np.arange(-r, r + 1)
    P = len(offs)
    rows = vi[:, None, None] + offs[:, None]  # (M, P, 1)
    L = sliding_window_view(left, (P, P))[vi - r, ui - r].astype(np.float32)
    L = L - L.mean(axis=(1, 2), keepdims=True)
    windows = sliding_window_view(right, (P, P + 1))
    for _ in range(iterations):
        x = ui[:, None, None] - d[:, None, None] + offs  # (M, 1, P) float columns in the right image
        x0 = np.clip(np.floor(x).astype(int), 0, w - 2)
        a = (x - x0).astype(np.float32)
        R0, R1 = _row_pairs(right, windows, rows, x0)
        Rv = R0 + a * (R1 - R0)
        e = Rv - Rv.mean(axis=(1, 2), keepdims=True) - L
        g = R1 - R0
        step = np.sum(g * e, axis=(1, 2)) / np.maximum(np.sum(g * g, axis=(1, 2)), 1e-6)
        d = d + step  # dR/dd = -g, Gauss-Newton step on d is +sum(g e)/sum(g^2)
    return d


def _row_pairs(
    right: np.ndarray, windows: np.ndarray, rows: np.ndarray, x0: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """float32 pixels right[rows, x0] and right[rows, x0 + 1], (M, P, P) each, for rows (M, P, 1) and columns x0
    (M, 1, P): a (P, P + 1) window of ``windows`` (the right image's sliding windows) where x0 runs on by one
    column, pixel by pixel where clipping at the image's edge breaks the run."""
    P = x0.shape[2]
    start = x0[:, 0, 0]
    run = (x0[:, 0, :] == start[:, None] + np.arange(P)).all(axis=1)
    R01 = windows[rows[run, 0, 0], start[run]].astype(np.float32)
    if run.all():
        return R01[..., :P], R01[..., 1:]
    R0, R1 = np.empty((2, len(start), P, P), np.float32)
    R0[run], R1[run] = R01[..., :P], R01[..., 1:]
    R0[~run], R1[~run] = right[rows[~run], x0[~run]], right[rows[~run], x0[~run] + 1]
    return R0, R1


SUBPIXEL = {"linear": _refine_linear, "bspline": _refine_bspline}  # VoConfig.subpixel
