"""3D objects for parallax at low altitude: trees in forest, buildings beside roads, cars on roads.

Each object is a low-poly triangle mesh placed on the terrain; objects are merged per square chunk and per
material into few meshes (one MuJoCo geom each), so that drawing costs per chunk, not per object, and far
chunks can be culled as a whole.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim_world.render.config import RenderWorldConfig
from sim_world.render.texture import FOREST, MEADOW, SOIL, TerrainLook
from sim_world.rng import stream
from sim_world.terrain import Terrain

MATERIALS = {"dark": 0.22, "mid": 0.45, "light": 0.75}  # grey albedo: foliage and roofs, bark and cars, walls


@dataclass(frozen=True)
class MergedMesh:
    """One chunk's objects of one material: vertices (n, 3) in world metres, triangles (m, 3)."""

    name: str
    material: str
    vertices: np.ndarray
    faces: np.ndarray
    centre_m: np.ndarray  # (3,) bounding-sphere centre
    radius_m: float


def _prism(
    n_sides: int, r_bottom: float, r_top: float, z0: float, z1: float, top: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Open-bottomed n-sided frustum (a cone when r_top == 0, a box when n_sides == 4); ``top``: close it.

    Bottoms stand on the ground and are never seen, so they carry no triangles (triangles cost render time).
    """
    a = np.arange(n_sides) * 2.0 * np.pi / n_sides + np.pi / n_sides
    ring = np.stack([np.cos(a), np.sin(a)], axis=1)
    i = np.arange(n_sides)
    j = (i + 1) % n_sides
    if r_top == 0.0:
        v = np.vstack([np.c_[r_bottom * ring, np.full(n_sides, z0)], [0.0, 0.0, z1]])
        return v, np.stack([i, j, np.full(n_sides, n_sides)], axis=1)
    v = np.vstack([np.c_[r_bottom * ring, np.full(n_sides, z0)], np.c_[r_top * ring, np.full(n_sides, z1)]])
    f = np.vstack([np.stack([i, j, n_sides + j], axis=1), np.stack([i, n_sides + j, n_sides + i], axis=1)])
    if top:
        f = np.vstack([f, np.stack([np.full(n_sides - 2, n_sides), n_sides + i[1:-1], n_sides + i[2:]], axis=1)])
    return v, f


def _tree(rng: np.random.Generator) -> list[tuple[str, np.ndarray, np.ndarray]]:
    h = rng.uniform(8.0, 22.0)
    r = rng.uniform(0.18, 0.3) * h
    crown = _prism(6, r, 0.0, 0.25 * h, h, top=False)
    trunk = _prism(4, 0.06 * r + 0.1, 0.06 * r + 0.1, -0.5, 0.3 * h, top=False)
    return [("dark", *crown), ("mid", *trunk)]


def _box(
    length_m: float, width_m: float, z0: float, z1: float, shrink_top: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Closed-top box (top face scaled by ``shrink_top``), its length along x."""
    s = np.sqrt(2) / 2
    v, f = _prism(4, s, shrink_top * s, z0, z1, top=True)
    return v * np.array([length_m, width_m, 1.0]), f


def _building(rng: np.random.Generator) -> list[tuple[str, np.ndarray, np.ndarray]]:
    w, d, h = rng.uniform(6.0, 18.0), rng.uniform(6.0, 14.0), rng.uniform(3.0, 12.0)
    walls = _box(w, d, -1.0, h)
    roof_v, roof_f = _prism(4, np.sqrt(2) / 2, 0.0, h, h + rng.uniform(1.5, 4.0), top=False)
    return [("light", *walls), ("dark", roof_v * np.array([w, d, 1.0]), roof_f)]


def _car(rng: np.random.Generator) -> list[tuple[str, np.ndarray, np.ndarray]]:
    length = rng.uniform(3.8, 4.8)
    return [("mid", *_box(length, 1.8, 0.0, 0.8)), ("light", *_box(0.55 * length, 1.6, 0.8, 1.4, 0.8))]


def _placements(cfg: RenderWorldConfig, look: TerrainLook, rng: np.random.Generator):
    """(kind, x_m, y_m, yaw_rad) for every object, from the land-cover map and the roads."""
    L = look.classes.shape[0]
    half = look.size_m / 2.0

    def sample_class(classes: tuple[int, ...], n: int) -> np.ndarray:
        out = np.empty((0, 2))
        while len(out) < n:
            xy = rng.uniform(-half, half, (4 * n + 16, 2))
            ij = np.clip(((xy + half) / look.size_m * L).astype(int), 0, L - 1)
            ok = np.isin(look.classes[ij[:, 1], ij[:, 0]], classes)
            out = np.vstack([out, xy[ok]])
        return out[:n]

    items = [("tree", x, y, rng.uniform(0, 2 * np.pi)) for x, y in sample_class((FOREST,), cfg.trees)]
    segs = [(r[i], r[i + 1]) for r in look.roads_m for i in range(len(r) - 1)]
    for kind, n, offset in (("building", cfg.buildings, (12.0, 30.0)), ("car", cfg.cars, (1.6, 1.6))):
        if not segs:
            xy = sample_class((MEADOW, SOIL), n)
            items += [(kind, x, y, rng.uniform(0, 2 * np.pi)) for x, y in xy]
            continue
        for k in rng.integers(0, len(segs), n):
            a, b = segs[k]
            d = (b - a) / np.linalg.norm(b - a)
            side = rng.choice([-1.0, 1.0]) * rng.uniform(*offset)
            p = a + rng.uniform(0, 1) * (b - a) + side * np.array([-d[1], d[0]])
            items.append((kind, p[0], p[1], np.arctan2(d[1], d[0])))
    return items


def build_objects(cfg: RenderWorldConfig, look: TerrainLook, terrain: Terrain) -> list[MergedMesh]:
    """All objects, merged per chunk and material; a car pair stands in the take-off field's view."""
    rng = stream(cfg.seed, "render_objects")
    items = _placements(cfg, look, rng)
    if cfg.cars:
        items += [("car", 30.0, 6.0, 0.3), ("car", 36.0, -3.0, 1.9)]  # the two cars of the low-altitude flight
    makers = {"tree": _tree, "building": _building, "car": _car}
    n = cfg.object_chunks
    half = look.size_m / 2.0
    parts: dict[tuple[int, int, str], list[tuple[np.ndarray, np.ndarray]]] = {}
    for kind, x, y, yaw in items:
        z = float(terrain.height_m(x, y))
        c, s = np.cos(yaw), np.sin(yaw)
        R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        key = tuple(np.clip(((np.array([x, y]) + half) / look.size_m * n).astype(int), 0, n - 1))
        for material, v, f in makers[kind](rng):
            w = v @ R.T + [x, y, z]
            base = v[:, 2] <= 0.0  # footing vertices follow the ground under them: nothing floats on a slope
            w[base, 2] = terrain.height_m(w[base, 0], w[base, 1]) + v[base, 2]
            parts.setdefault((*key, material), []).append((w, f))
    meshes = []
    for (i, j, material), pieces in sorted(parts.items()):
        offsets = np.cumsum([0] + [len(v) for v, _ in pieces[:-1]])
        V = np.vstack([v for v, _ in pieces])
        F = np.vstack([f + o for (_, f), o in zip(pieces, offsets, strict=True)])
        lo, hi = V.min(axis=0), V.max(axis=0)
        radius_m = float(np.linalg.norm(hi - lo) / 2)
        meshes.append(MergedMesh(f"obj_{i}_{j}_{material}", material, V, F, (lo + hi) / 2, radius_m))
    return meshes
