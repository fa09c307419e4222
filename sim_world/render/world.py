"""The render-only MuJoCo world: textured terrain heightfield (plus an outer coarse ring for the horizon),
merged object meshes, a sun, and a mocap body carrying the stereo camera. No physics lives here.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import mujoco
import numpy as np

from sim_world.render.config import CameraConfig, RenderWorldConfig
from sim_world.render.objects import MATERIALS, MergedMesh, build_objects
from sim_world.render.texture import build_look
from sim_world.terrain import Terrain

ZNEAR_M = 0.2
ZFAR_M = 20000.0
GROUP_VISIBLE, GROUP_HIDDEN = 1, 3  # objects in the hidden group are culled (not drawn)
_RING_TEXTURE_PX = 2048
_TILE_PAD_PX = 16  # neighbour texels around each terrain tile's texture (clean filtering down to mip level 4)
_RING_DROP_M = 1.5  # the ring sits this far below the fine terrain, which covers it where both exist
_RING_OVERLAP_M = 30.0  # and reaches this far under the terrain's edge, so that no gap opens between them


@dataclass
class RenderWorld:
    """A compiled render model and what the renderer needs to drive it."""

    model: mujoco.MjModel
    data: mujoco.MjData
    camera_id: int
    mocap_id: int
    cull_geom_ids: np.ndarray  # (k,) geoms drawn only when in view: terrain tiles and merged object meshes
    cull_centres_m: np.ndarray  # (k, 3) bounding-sphere centres
    cull_radii_m: np.ndarray  # (k,)
    cull_max_range_m: np.ndarray  # (k,) not drawn beyond this distance (inf for terrain tiles)
    gray_textures: dict[int, np.ndarray]  # model texture id -> grey image to upload (emptied by the renderer)


def _add_hfield(
    spec: mujoco.MjSpec,
    name: str,
    heights_m: np.ndarray,
    half_m: tuple[float, float],
    centre_m: tuple[float, float, float],
    lo_m: float,
    span_m: float,
    material: str | None = None,
) -> None:
    """Heightfield geom from a (rows = y north, cols = x east) grid of world heights, normalised over
    [lo_m, lo_m + span_m] (shared by all terrain tiles, so that shared edge samples are bit-identical).

    The compiler rescales user data to [0, 1] per hfield, so the elevations go in after compiling
    (``_set_elevations``); the placeholder spans [0, 1] so that what the compiler derives stays right.
    """
    n_rows, n_cols = heights_m.shape
    hf = spec.add_hfield(name=name, size=[half_m[0], half_m[1], span_m, 1.0], nrow=n_rows, ncol=n_cols)
    hf.userdata = [0.0] * (n_rows * n_cols - 1) + [1.0]
    x, y, z = centre_m
    spec.worldbody.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_HFIELD,
        hfieldname=name,
        material=material or name,
        pos=[x, y, z + lo_m],
        contype=0,
        conaffinity=0,
        group=0,
    )


def _set_elevations(model: mujoco.MjModel, name: str, heights_m: np.ndarray, lo_m: float, span_m: float) -> None:
    """Write the normalised elevations of hfield ``name`` into the compiled model."""
    h = model.hfield(name)
    adr, n = int(model.hfield_adr[h.id]), int(h.nrow[0] * h.ncol[0])
    model.hfield_data[adr : adr + n] = ((heights_m - lo_m) / span_m).ravel()


def _add_texture(spec: mujoco.MjSpec, name: str, gray_map: np.ndarray, uploads: dict) -> None:
    """Grey texture ``gray_map`` (map order: row 0 = south).

    MuJoCo's classic renderer uploads only RGB(A) textures, three times the memory of grey in the model and
    on the GL side; so the model holds a 4x4 placeholder and the renderer uploads the grey image itself
    (``uploads[name]``, rows in MuJoCo's order: row 0 is the north edge of the hfield).
    """
    uploads[name] = np.ascontiguousarray(gray_map[::-1])
    tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_2D, width=4, height=4, nchannel=3)
    tex.data = bytes([128]) * (4 * 4 * 3)


def _add_material(spec: mujoco.MjSpec, name: str, texture: str, repeat_xy: tuple[float, float]) -> None:
    """Matte material mapping ``texture`` repeat_xy times over a plane or hfield."""
    mat = spec.add_material(name=name, texrepeat=list(repeat_xy), specular=0.0, shininess=0.0, reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = texture


def _add_terrain_tiles(
    spec: mujoco.MjSpec, terrain: Terrain, texture: np.ndarray, tiles: int, uploads: dict
) -> list[tuple]:
    """The terrain as tiles x tiles hfields sharing edge samples, so that tiles out of view cost nothing
    (terrain triangles are the renderer's main cost). Returns (name, centre, radius, heights, lo, span).

    MuJoCo maps an hfield's texture centred on the hfield, u = 1/2 + texrepeat * x_local / (2 half-size),
    and wraps it. Each tile gets its crop of the one texture padded by ``_TILE_PAD_PX`` texels of its
    neighbours, with texrepeat = T / (T + 2 pad), so that the crop maps exactly onto the tile and filtering at
    its edges reads the true neighbouring texels: no seams, and one texture laid once over the whole terrain.
    """
    H = terrain.heights_m
    n = H.shape[0]
    N = texture.shape[0]
    if (n - 1) % tiles or N % tiles:
        raise ValueError(f"terrain_tiles={tiles} must divide the {n - 1} terrain cells and the {N} texels per side")
    k, T, pad = (n - 1) // tiles, N // tiles, _TILE_PAD_PX
    padded = np.pad(texture, pad, mode="edge")
    size_m = terrain.config.size_m
    tile_m = size_m / tiles
    lo, span = float(H.min()), max(float(H.max() - H.min()), 1e-3)
    out = []
    for i in range(tiles):  # rows: south to north
        for j in range(tiles):  # columns: west to east
            name = f"terrain_{i}_{j}"
            block = H[i * k : (i + 1) * k + 1, j * k : (j + 1) * k + 1]
            centre = (-size_m / 2 + (j + 0.5) * tile_m, -size_m / 2 + (i + 0.5) * tile_m)
            crop = padded[i * T : (i + 1) * T + 2 * pad, j * T : (j + 1) * T + 2 * pad]
            _add_texture(spec, name, crop, uploads)
            _add_material(spec, name, name, (T / (T + 2 * pad),) * 2)
            _add_hfield(spec, name, block, (tile_m / 2, tile_m / 2), (*centre, 0.0), lo, span)
            z_mid = 0.5 * (float(block.min()) + float(block.max()))
            radius = float(np.hypot(tile_m / np.sqrt(2.0), 0.5 * (block.max() - block.min())))
            out.append((name, np.array([*centre, z_mid]), radius, block, lo, span))
    return out


def _add_ring(spec: mujoco.MjSpec, terrain: Terrain, texture: np.ndarray, uploads: dict) -> list[tuple]:
    """The horizon: four coarse hfield strips around the terrain square out to ring_size_m (at the spacing of
    ``Terrain.ring_heights_m``, sampled from the same height function), slightly under the terrain's edge.

    Strips, not one ring hfield under the terrain: that one would be rasterised again under every terrain
    pixel (about 15% of the render time). Returns (name, heights, lo, span) per strip.
    """
    c = terrain.config
    R, h = c.ring_size_m / 2, c.size_m / 2 - _RING_OVERLAP_M
    step = c.ring_size_m / (c.ring_samples - 1)
    band = np.linspace(h, R, max(2, int(np.ceil((R - h) / step)) + 1))
    full = np.linspace(-R, R, c.ring_samples)
    mid = np.linspace(-h, h, max(2, int(np.ceil(2 * h / step)) + 1))
    strips = {
        "ring_n": (full, band),
        "ring_s": (full, -band[::-1]),
        "ring_e": (band, mid),
        "ring_w": (-band[::-1], mid),
    }
    _add_texture(spec, "ring", cv2.resize(texture, (_RING_TEXTURE_PX,) * 2, interpolation=cv2.INTER_AREA), uploads)
    out = []
    for name, (xs, ys) in strips.items():
        X, Y = np.meshgrid(xs, ys)
        H = terrain.continuous_height_m(X, Y)
        lo, span = float(H.min()), max(float(H.max() - H.min()), 1e-3)
        half = ((xs[-1] - xs[0]) / 2, (ys[-1] - ys[0]) / 2)
        _add_material(spec, name, "ring", (2 * half[0] / c.size_m, 2 * half[1] / c.size_m))
        centre = ((xs[0] + xs[-1]) / 2, (ys[0] + ys[-1]) / 2, -_RING_DROP_M)
        _add_hfield(spec, name, H, half, centre, lo, span)
        out.append((name, H, lo, span))
    return out


def build_world(cfg: RenderWorldConfig, cam: CameraConfig, terrain: Terrain) -> RenderWorld:
    """Compile the render world for ``terrain`` (its height grid is the one source of truth)."""
    c = terrain.config
    spec = mujoco.MjSpec()
    spec.modelname = "render_world"
    spec.stat.extent = 1.0  # znear/zfar below are then in metres
    vis = spec.visual
    vis.global_.offwidth, vis.global_.offheight = 2 * cam.width_px, cam.height_px
    vis.map.znear, vis.map.zfar = ZNEAR_M, ZFAR_M
    vis.quality.offsamples = 0  # multisampling costs 2.2x on llvmpipe and smooths the sensor's aliasing away
    vis.headlight.active = 0
    vis.headlight.ambient = vis.headlight.diffuse = vis.headlight.specular = [0.0, 0.0, 0.0]

    look = build_look(cfg, c.size_m)
    uploads: dict[str, np.ndarray] = {}
    tiles = _add_terrain_tiles(spec, terrain, look.texture, cfg.terrain_tiles, uploads)
    ring = _add_ring(spec, terrain, look.texture, uploads) if cfg.ring and c.ring_size_m > c.size_m else []

    az, el = np.deg2rad(cfg.sun_azimuth_deg), np.deg2rad(cfg.sun_elevation_deg)
    sun_dir = -np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    spec.worldbody.add_light(
        name="sun",
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        dir=sun_dir.tolist(),
        pos=[0, 0, 1000],
        castshadow=0,
        ambient=[cfg.ambient] * 3,
        diffuse=[cfg.diffuse] * 3,
        specular=[0.0] * 3,
    )
    for name, grey in MATERIALS.items():
        spec.add_material(name=name, rgba=[grey, grey, grey, 1.0], specular=0.0, shininess=0.0, reflectance=0.0)
    meshes: list[MergedMesh] = build_objects(cfg, look, terrain)
    for mesh in meshes:
        spec.add_mesh(name=mesh.name, uservert=mesh.vertices.ravel().tolist(), userface=mesh.faces.ravel().tolist())
        spec.worldbody.add_geom(
            name=mesh.name,
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=mesh.name,
            material=mesh.material,
            contype=0,
            conaffinity=0,
            group=GROUP_VISIBLE,
        )
    spec.add_material(name="marker", rgba=[1.0, 1.0, 1.0, 1.0], emission=1.0, specular=0.0)
    for k, p in enumerate(cfg.markers_m):
        spec.worldbody.add_geom(
            name=f"marker_{k}",
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[cfg.marker_radius_m, 0, 0],
            pos=list(p),
            material="marker",
            contype=0,
            conaffinity=0,
            group=0,
        )
    body = spec.worldbody.add_body(name="stereo_rig", mocap=True, pos=[0, 0, 10])
    fovy_deg = float(np.rad2deg(2.0 * np.arctan(cam.height_px / (2.0 * cam.fx_px))))
    body.add_camera(name="stereo", fovy=fovy_deg, ipd=cam.baseline_m)
    model = spec.compile()
    for name, heights, lo, span in [(t[0], *t[3:]) for t in tiles] + ring:
        _set_elevations(model, name, heights, lo, span)
    tiles = [t[:3] for t in tiles]  # (name, centre, radius) for culling
    data = mujoco.MjData(model)
    ids = [model.geom(name).id for name, _, _ in tiles] + [model.geom(m.name).id for m in meshes]
    return RenderWorld(
        model=model,
        data=data,
        camera_id=model.camera("stereo").id,
        mocap_id=int(model.body("stereo_rig").mocapid[0]),
        cull_geom_ids=np.array(ids, dtype=int),
        cull_centres_m=np.array([c for _, c, _ in tiles] + [m.centre_m for m in meshes]).reshape(-1, 3),
        cull_radii_m=np.array([r for _, _, r in tiles] + [m.radius_m for m in meshes]),
        cull_max_range_m=np.r_[np.full(len(tiles), np.inf), np.full(len(meshes), cfg.cull_distance_m)],
        gray_textures={model.texture(name).id: img for name, img in uploads.items()},
    )
