"""The terrain's look: one unique, seeded, procedural grayscale texture mapped once over the heightfield.

Land cover is a domain-warped Voronoi tessellation into patches (crop fields with rows, meadow, forest,
bare soil, rock), with multi-octave value noise from 400 m down to 1.5 m wavelength and per-texel grain, so
the ground has corners at every range from 10 m to 150 m above it; roads are polylines drawn on top. The
``repetitive`` variant tiles one small crop of it (the paper's Fig. 10f, "similar texture").

Arrays are in map order: row index = y north (row 0 = south edge), column = x east, as ``Terrain.heights_m``.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from scipy import sparse
from scipy.spatial import cKDTree

from measurements.io import atomic_open
from sim_world.render.config import RenderWorldConfig
from sim_world.rng import stream

FIELD, MEADOW, FOREST, SOIL, ROCK = range(5)
CLASS_P = np.array([0.34, 0.22, 0.22, 0.14, 0.08])
# Per class: mean albedo (DN), albedo jitter between patches, coarse-noise, fine-noise, grain, row amplitude.
CLASS_LOOK = np.array(
    [
        [120.0, 30.0, 12.0, 12.0, 24.0, 22.0],  # crop field: rows
        [135.0, 20.0, 16.0, 16.0, 28.0, 0.0],  # meadow
        [66.0, 10.0, 8.0, 36.0, 22.0, 0.0],  # forest canopy: dark blotchy crowns
        [150.0, 25.0, 18.0, 18.0, 32.0, 0.0],  # bare soil
        [170.0, 20.0, 26.0, 28.0, 36.0, 0.0],  # rock
    ],
    dtype=np.float32,
)
_VERSION = 4  # bump when the generator changes: invalidates cached textures
_BAND = 512
_LOOK_KEYS = ("texture", "seed", "texture_px", "repeat_tile_px", "field_patches", "roads")  # what the look depends on


@dataclass(frozen=True)
class TerrainLook:
    """Texture (map order, uint8) plus what object placement needs: the land-cover class map and roads."""

    texture: np.ndarray  # (N, N) uint8
    classes: np.ndarray  # (L, L) uint8 land cover at lower resolution, same extent
    roads_m: tuple[np.ndarray, ...]  # road centre polylines, (k, 2) world x east, y north in metres
    size_m: float


def build_look(cfg: RenderWorldConfig, size_m: float) -> TerrainLook:
    """The look for a square terrain of side ``size_m`` centred on the origin, from the cache when present."""
    inputs = {k: getattr(cfg, k) for k in _LOOK_KEYS}
    key = hashlib.sha256(json.dumps([_VERSION, inputs, size_m], sort_keys=True).encode()).hexdigest()[:16]
    path = Path(cfg.cache_dir) / f"look_{key}.npz" if cfg.cache_dir else None
    if path is not None and path.exists():
        with np.load(path) as z:
            roads = tuple(z[f"road{i}"] for i in range(int(z["n_roads"])))
            return TerrainLook(z["texture"], z["classes"], roads, float(z["size_m"]))
    look = _generate(cfg, size_m)
    if path is not None:
        with atomic_open(path, "wb") as f:
            roads = {f"road{i}": r for i, r in enumerate(look.roads_m)}
            np.savez(f, texture=look.texture, classes=look.classes, n_roads=len(look.roads_m), size_m=size_m, **roads)
    return look


def _generate(cfg: RenderWorldConfig, size_m: float) -> TerrainLook:
    N = cfg.texture_px
    L = max(64, N // 8)
    rng = stream(cfg.seed, "render_texture")
    labels, cell_class = _patches(rng, cfg.field_patches, L)
    classes = cell_class[labels].astype(np.uint8)
    if cfg.texture == "repetitive":
        return TerrainLook(_repetitive(rng, cfg, N, size_m / N), classes, (), size_m)
    P = cell_class.size
    look = CLASS_LOOK[cell_class]
    angle = rng.uniform(0.0, np.pi, P)
    wavenumber = 2.0 * np.pi * (size_m / N) / rng.uniform(1.6, 4.0, P)  # crop rows 1.6-4 m apart, rad per texel
    cells = {
        "albedo": look[:, 0] + look[:, 1] * rng.standard_normal(P).astype(np.float32),
        "a_coarse": look[:, 2],
        "a_fine": look[:, 3],
        "a_grain": look[:, 4],
        "a_rows": look[:, 5],
        "kx": (wavenumber * np.cos(angle)).astype(np.float32),
        "ky": (wavenumber * np.sin(angle)).astype(np.float32),
    }
    octaves = _octave_grids(rng, size_m, N)
    tex = np.empty((N, N), np.uint8)
    for r0 in range(0, N, _BAND):
        r1 = min(N, r0 + _BAND)
        tex[r0:r1] = _band(rng, r0, r1, N, L, labels, cells, octaves)
    roads = _roads(rng, cfg.roads, size_m)
    _draw_roads(tex, roads, size_m)
    return TerrainLook(tex, classes, roads, size_m)


def _repetitive(rng: np.random.Generator, cfg: RenderWorldConfig, N: int, texel_m: float) -> np.ndarray:
    """A seamless (periodic) meadow-like tile repeated over the whole texture: the same texture everywhere.

    The tile is white noise band-passed in the Fourier domain (wavelengths 1.5 m to the tile size, amplitude
    ~ wavelength**0.5), so it wraps without seams; plus per-texel grain as in the natural look.
    """
    T = min(cfg.repeat_tile_px, N)
    f = np.hypot(*np.meshgrid(np.fft.fftfreq(T), np.fft.fftfreq(T)))  # cycles per texel
    lam_m = texel_m / np.maximum(f, 1e-12)
    gain = np.where((lam_m >= 1.5) & (f > 0), lam_m**0.5, 0.0)
    field = np.fft.ifft2(np.fft.fft2(rng.standard_normal((T, T))) * gain).real
    field *= 22.0 / max(field.std(), 1e-9)
    look = CLASS_LOOK[MEADOW]
    tile = np.clip(look[0] + field + look[4] * rng.standard_normal((T, T)), 8.0, 247.0).astype(np.uint8)
    reps = -(-N // T)
    return np.ascontiguousarray(np.tile(tile, (reps, reps))[:N, :N])


def _patches(rng: np.random.Generator, n: int, L: int) -> tuple[np.ndarray, np.ndarray]:
    """Domain-warped Voronoi labels (L, L) and a land-cover class per cell."""
    pts = rng.uniform(0.0, L, (n, 2))
    g = np.arange(L, dtype=np.float32) + 0.5
    X, Y = np.meshgrid(g, g)
    warp = L / 40.0
    wx = cv2.resize(rng.standard_normal((12, 12)).astype(np.float32), (L, L), interpolation=cv2.INTER_CUBIC)
    wy = cv2.resize(rng.standard_normal((12, 12)).astype(np.float32), (L, L), interpolation=cv2.INTER_CUBIC)
    q = np.stack([(X + warp * wx).ravel(), (Y + warp * wy).ravel()], axis=1)
    _, lab = cKDTree(pts).query(q, workers=1)
    return lab.reshape(L, L).astype(np.int32), rng.choice(len(CLASS_P), n, p=CLASS_P)


def _cubic_matrix(n_out: int, n_src: int) -> sparse.csr_matrix:
    """(n_out, n_src) Catmull-Rom interpolation weights: output sample i at source coordinate
    (i + 0.5) * (n_src - 1) / n_out, clamped at the ends."""
    x = (np.arange(n_out) + 0.5) * ((n_src - 1) / n_out)
    i0 = np.floor(x).astype(int)
    t = x - i0
    w = [
        0.5 * (-(t**3) + 2 * t**2 - t),
        0.5 * (3 * t**3 - 5 * t**2 + 2),
        0.5 * (-3 * t**3 + 4 * t**2 + t),
        0.5 * (t**3 - t**2),
    ]
    rows = np.repeat(np.arange(n_out), 4)
    cols = np.clip(i0[:, None] + np.arange(-1, 3)[None, :], 0, n_src - 1).ravel()
    vals = np.stack(w, axis=1).ravel().astype(np.float32)
    return sparse.csr_matrix((vals, (rows, cols)), shape=(n_out, n_src))


def _octave_grids(rng: np.random.Generator, size_m: float, N: int) -> list[tuple[sparse.csr_matrix, np.ndarray, bool]]:
    """Value-noise octaves from 400 m to 1.5 m wavelength, separably interpolated (bicubic) to N x N:
    (row weights, lattice already interpolated along columns, True for the fine (< 15 m) octaves)."""
    out = []
    lam = 400.0
    while lam >= 1.5:
        s = max(2, round(size_m / lam))
        amp = (lam / 400.0) ** 0.25
        grid = (amp * rng.standard_normal((s + 1, s + 1))).astype(np.float32)
        A = _cubic_matrix(N, s + 1)
        out.append((A, np.ascontiguousarray((A @ grid.T).T), lam < 15.0))
        lam /= 2.0
    return out


def _band(rng, r0, r1, N, L, labels, cells, octaves) -> np.ndarray:
    """Texture rows r0..r1 (all columns); ``cells`` holds the per-cell look (albedo, amplitudes, row wave)."""
    rows = np.arange(r0, r1, dtype=np.float32) + 0.5
    cols = np.arange(N, dtype=np.float32) + 0.5
    lab = labels[(rows * (L / N)).astype(np.int32)[:, None], (cols * (L / N)).astype(np.int32)[None, :]]
    coarse = np.zeros(lab.shape, np.float32)
    fine = np.zeros(lab.shape, np.float32)
    for A, grid_cols, is_fine in octaves:
        (fine if is_fine else coarse).__iadd__(A[r0:r1] @ grid_cols)
    phase = cols[None, :] * cells["kx"][lab] + rows[:, None] * cells["ky"][lab]
    v = cells["albedo"][lab]
    v += cells["a_coarse"][lab] * coarse
    v += cells["a_fine"][lab] * fine
    v += cells["a_grain"][lab] * rng.standard_normal(lab.shape, dtype=np.float32)
    v += cells["a_rows"][lab] * np.clip(2.5 * np.sin(phase), -1.0, 1.0)
    return np.clip(v, 8.0, 247.0).astype(np.uint8)


def _roads(rng: np.random.Generator, n: int, size_m: float) -> tuple[np.ndarray, ...]:
    """Smooth random-walk polylines that cross the terrain (world metres)."""
    half = size_m / 2.0
    out = []
    for _ in range(n):
        p = rng.uniform(-half, half, 2)
        heading = rng.uniform(0.0, 2.0 * np.pi)
        pts = [p.copy()]
        turn = 0.0
        for _ in range(int(2 * size_m / 20.0)):
            turn = 0.9 * turn + rng.normal(0.0, 0.02)
            heading += turn
            p = p + 20.0 * np.array([np.cos(heading), np.sin(heading)])
            if np.any(np.abs(p) > half * 1.05):
                break
            pts.append(p.copy())
        if len(pts) > 5:
            out.append(np.array(pts))
    return tuple(out)


def _draw_roads(tex: np.ndarray, roads: tuple[np.ndarray, ...], size_m: float) -> None:
    """Asphalt with bright verges and a dashed centre line; in place, map order."""
    N = tex.shape[0]
    px_per_m = N / size_m
    shift = 4  # cv2 fixed-point sub-pixel bits
    for i, road in enumerate(roads):
        pix = np.round((road + size_m / 2.0) * px_per_m * (1 << shift)).astype(np.int32).reshape(-1, 1, 2)
        width_m = 6.0 if i % 3 else 9.0
        cv2.polylines(tex, [pix], False, 200, max(1, round((width_m + 1.6) * px_per_m)), cv2.LINE_AA, shift)
        cv2.polylines(tex, [pix], False, 70, max(1, round(width_m * px_per_m)), cv2.LINE_AA, shift)
        for k in range(0, len(pix) - 1, 2):  # dashed centre line: half of every other 20 m segment
            mid = (pix[k, 0] + pix[k + 1, 0]) // 2
            cv2.line(tex, tuple(pix[k, 0]), tuple(mid), 190, max(1, round(0.25 * px_per_m)), cv2.LINE_AA, shift)
