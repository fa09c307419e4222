"""The terrain grid as textured triangle meshes, in tiles with levels of detail.

Triangles are llvmpipe's main cost (vertices are shaded on one thread, twice for the two eyes), so each
tile of the grid exists at several levels of detail (every sample, every 2nd, 4th, ...) and the renderer
draws, per tile in view, the coarsest level whose height error looks smaller than ``lod_error_px`` from the
camera: the screen-space error test of chunked terrain LOD (Ulrich 2002). Each level hangs a skirt below
its edges, so that no crack opens where neighbouring tiles are drawn at different levels.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from sim_world.terrain import Terrain


def add_grid_mesh(
    spec: mujoco.MjSpec,
    name: str,
    xs_m: np.ndarray,
    ys_m: np.ndarray,
    heights_m: np.ndarray,
    material: str,
    texture_span_m: float,
    skirt_m: float = 0.0,
) -> None:
    """Textured mesh geom over a (rows = y north, cols = x east) grid of world heights.

    Each cell is split along the same diagonal as MuJoCo's heightfield (the physics terrain), so that the
    finest level is the flown ground. Only the top surface exists (an hfield geom also draws walls and a
    bottom: 15% slower from 150 m), plus, with ``skirt_m`` > 0, an outward-facing curtain that deep under
    the edges. Vertex normals come from the grid's slopes; texture coordinates map world (x, y) onto the
    texture laid once over ``texture_span_m`` centred on the origin (row 0 = north), repeating beyond it.
    """
    n_rows, n_cols = heights_m.shape
    X, Y = np.meshgrid(xs_m, ys_m)
    dz_dy, dz_dx = np.gradient(heights_m, ys_m, xs_m)
    normals = np.stack([-dz_dx, -dz_dy, np.ones_like(heights_m)], axis=-1)
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    verts = np.stack([X, Y, heights_m], axis=-1).reshape(-1, 3)
    normals = normals.reshape(-1, 3)
    uv = np.stack([X / texture_span_m + 0.5, 0.5 - Y / texture_span_m], axis=-1).reshape(-1, 2)
    idx = np.arange(n_rows * n_cols).reshape(n_rows, n_cols)
    sw, se, nw, ne = idx[:-1, :-1], idx[:-1, 1:], idx[1:, :-1], idx[1:, 1:]
    faces = [np.stack([sw, se, ne], -1).reshape(-1, 3), np.stack([sw, ne, nw], -1).reshape(-1, 3)]
    if skirt_m > 0.0:
        # The edge loop counter-clockwise seen from above, and its copy skirt_m lower.
        loop = np.r_[idx[0, :-1], idx[:-1, -1], idx[-1, :0:-1], idx[:0:-1, 0]]
        low = verts.shape[0] + np.arange(len(loop))
        verts = np.vstack([verts, verts[loop] - [0.0, 0.0, skirt_m]])
        normals, uv = np.vstack([normals, normals[loop]]), np.vstack([uv, uv[loop]])
        a, b = loop, np.roll(loop, -1)
        a_low, b_low = low, np.roll(low, -1)
        faces += [np.stack([a, a_low, b_low], -1), np.stack([a, b_low, b], -1)]  # counter-clockwise seen from outside
    mesh = spec.add_mesh(
        name=name,
        uservert=verts.ravel().tolist(),
        usernormal=normals.ravel().tolist(),
        usertexcoord=uv.ravel().tolist(),
        userface=np.concatenate(faces).ravel().tolist(),
    )
    mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL  # an open surface has no volume
    spec.worldbody.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=name,
        material=material,
        contype=0,
        conaffinity=0,
        group=0,
    )


def decimation_error_m(heights_m: np.ndarray, step: int) -> float:
    """Largest vertical distance between the grid and its every-``step``-th-sample mesh, at the grid's samples
    (each coarse cell split along the same diagonal, sw to ne)."""
    if step == 1:
        return 0.0
    H = heights_m
    c = H[::step, ::step]
    n_r, n_c = H.shape
    r, q = np.divmod(np.arange(n_r - 1), step)
    s, p = np.divmod(np.arange(n_c - 1), step)
    fy, fx = (q / step)[:, None], (p / step)[None, :]
    h_sw, h_se = c[r][:, s], c[r][:, s + 1]
    h_nw, h_ne = c[r + 1][:, s], c[r + 1][:, s + 1]
    lower = h_sw + fx * (h_se - h_sw) + fy * (h_ne - h_se)  # triangle sw, se, ne (fx >= fy)
    upper = h_sw + fy * (h_nw - h_sw) + fx * (h_ne - h_nw)  # triangle sw, ne, nw
    approx = np.where(fx >= fy, lower, upper)
    return float(np.abs(approx - H[:-1, :-1]).max())


def box_sphere(lo_m: np.ndarray, hi_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centre(s) and radius (radii) of the sphere around axis-aligned box(es) with corners lo_m, hi_m (..., 3)."""
    return 0.5 * (lo_m + hi_m), 0.5 * np.linalg.norm(hi_m - lo_m, axis=-1)


@dataclass(frozen=True)
class TerrainLod:
    """Terrain tiles (rows south to north, then columns west to east) at ``levels`` levels of detail."""

    geom_names: tuple[tuple[str, ...], ...]  # [tile][level]; level 0 has every sample
    box_lo_m: np.ndarray  # (tiles, 3) bounding box corners
    box_hi_m: np.ndarray  # (tiles, 3)
    error_m: np.ndarray  # (tiles, levels) largest height error of each level

    def levels_for(self, p_w: np.ndarray, fx_px: float, max_error_px: float) -> np.ndarray:
        """(tiles,) the coarsest level per tile whose error, seen from ``p_w`` at its nearest point, looks
        no larger than ``max_error_px``: fx * error / distance <= max_error_px."""
        nearest = np.clip(p_w, self.box_lo_m, self.box_hi_m)
        dist = np.linalg.norm(nearest - p_w, axis=1)
        ok = fx_px * self.error_m <= max_error_px * dist[:, None]
        ok[:, 0] = True
        return ok.shape[1] - 1 - np.argmax(ok[:, ::-1], axis=1)


def add_terrain(spec: mujoco.MjSpec, terrain: Terrain, tiles: int, levels: int, material: str) -> TerrainLod:
    """Add the terrain's tiles x tiles tiles at ``levels`` levels of detail (geoms in group 0)."""
    H, g = terrain.heights_m, terrain.grid_xy_m
    cells = H.shape[0] - 1
    if cells % tiles:
        raise ValueError(f"terrain_tiles={tiles} must divide the {cells} terrain cells per side")
    k = cells // tiles
    coarsest = 2 ** (levels - 1)
    if k % coarsest:
        raise ValueError(
            f"terrain_lod_levels={levels}: each of the {tiles}x{tiles} tiles has {k} cells per side, which "
            f"the coarsest level (every {coarsest}th sample) must divide; use fewer levels or tiles"
        )
    blocks = []
    for i in range(tiles):  # rows: south to north
        for j in range(tiles):  # columns: west to east
            rows, cols = slice(i * k, (i + 1) * k + 1), slice(j * k, (j + 1) * k + 1)
            blocks.append((f"terrain_{i}_{j}", g[cols], g[rows], H[rows, cols]))
    error = np.array([[decimation_error_m(block, 2**lv) for lv in range(levels)] for *_, block in blocks])
    skirt_m = float(error.max()) + 0.5  # deeper than any step between neighbouring levels
    names = []
    for name, xs, ys, block in blocks:
        names.append(tuple(f"{name}_l{lv}" for lv in range(levels)))
        for lv, level_name in enumerate(names[-1]):
            s = 2**lv
            add_grid_mesh(spec, level_name, xs[::s], ys[::s], block[::s, ::s], material, terrain.config.size_m, skirt_m)
    lo = np.array([[xs[0], ys[0], block.min()] for _, xs, ys, block in blocks])
    hi = np.array([[xs[-1], ys[-1], block.max()] for _, xs, ys, block in blocks])
    return TerrainLod(
        geom_names=tuple(names),
        box_lo_m=lo,
        box_hi_m=hi,
        error_m=error,
    )
