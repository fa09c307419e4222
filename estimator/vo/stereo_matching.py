"""Left-right matching along rectified rows with sub-pixel disparity (Sec. 3.1).

ZNCC over an integer disparity range per feature, then a 1-D Lucas-Kanade refinement along the row.
"""

from __future__ import annotations

import numpy as np


def match_rows(
    left: np.ndarray,
    right: np.ndarray,
    uv: np.ndarray,
    d_min_px: np.ndarray,
    d_max_px: np.ndarray,
    patch_radius_px: int,
    min_zncc: float,
    min_texture: float,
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
    offs = np.arange(-r, r + 1)
    rows = (vi[:, None] + offs)[:, :, None]  # (M, P, 1)
    L = left[rows, ui[:, None, None] + offs].reshape(len(idx), -1).astype(np.float32)
    Lz = L - L.mean(axis=1, keepdims=True)
    l_norm = np.linalg.norm(Lz, axis=1)
    n_d = int((d_hi - d_lo).max()) + 1
    d = d_lo[:, None] + np.arange(n_d)  # (M, D)
    valid_d = d <= d_hi[:, None]
    cols = np.clip(ui[:, None, None] - d[:, :, None] + offs, 0, w - 1)  # (M, D, P)
    Rp = right[rows[:, None, :, :], cols[:, :, None, :]].reshape(len(idx), n_d, -1).astype(np.float32)
    Rz = Rp - Rp.mean(axis=2, keepdims=True)
    score = np.einsum("mdp,mp->md", Rz, Lz) / np.maximum(np.linalg.norm(Rz, axis=2) * l_norm[:, None], 1e-6)
    score[~valid_d] = -2.0
    best = np.argmax(score, axis=1)
    m = np.arange(len(idx))
    good = (score[m, best] >= min_zncc) & (l_norm / np.sqrt(L.shape[1]) >= min_texture)
    good &= (best > 0) & (best < (d_hi - d_lo))
    d_sub = (d[m, best] + _parabola(score, best)).astype(float)
    d_sub = _refine_lk(left, right, ui, vi, d_sub, r)
    good &= np.abs(d_sub - d[m, best]) < 1.0
    out[idx[good]] = d_sub[good]
    return out


def _parabola(score: np.ndarray, best: np.ndarray) -> np.ndarray:
    m = np.arange(len(best))
    s_0 = score[m, best]
    s_m = score[m, np.maximum(best - 1, 0)]
    s_p = score[m, np.minimum(best + 1, score.shape[1] - 1)]
    den = s_m - 2.0 * s_0 + s_p
    return np.where(den < -1e-9, 0.5 * (s_m - s_p) / np.where(den < -1e-9, den, -1.0), 0.0)


def _refine_lk(
    left: np.ndarray, right: np.ndarray, ui: np.ndarray, vi: np.ndarray, d: np.ndarray, r: int, iterations: int = 3
) -> np.ndarray:
    """1-D Lucas-Kanade along the row: minimise sum (R(u - d + x) - L(u + x) - mean offset)^2 over d."""
    w = left.shape[1]
    offs = np.arange(-r, r + 1)
    rows = vi[:, None, None] + offs[:, None]  # (M, P, 1)
    L = left[rows, ui[:, None, None] + offs].astype(np.float32)
    L = L - L.mean(axis=(1, 2), keepdims=True)
    for _ in range(iterations):
        x = ui[:, None, None] - d[:, None, None] + offs  # (M, 1, P) float columns in the right image
        x0 = np.clip(np.floor(x).astype(int), 0, w - 2)
        a = (x - x0).astype(np.float32)
        R0 = right[rows, x0].astype(np.float32)
        R1 = right[rows, x0 + 1].astype(np.float32)
        Rv = R0 + a * (R1 - R0)
        e = Rv - Rv.mean(axis=(1, 2), keepdims=True) - L
        g = R1 - R0
        step = np.sum(g * e, axis=(1, 2)) / np.maximum(np.sum(g * g, axis=(1, 2)), 1e-6)
        d = d + step  # dR/dd = -g, Gauss-Newton step on d is +sum(g e)/sum(g^2)
    return d
