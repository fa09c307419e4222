"""The render-only MuJoCo world: the terrain grid as textured meshes (plus an outer coarse ring for the
horizon), merged object meshes, a sun, and a mocap body carrying the stereo camera. No physics lives here.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import mujoco
import numpy as np

from sim_world.render.config import CameraConfig, RenderWorldConfig
from sim_world.render.objects import MATERIALS, MergedMesh, build_objects
from sim_world.render.terrain_mesh import TerrainLod, add_grid_mesh, add_terrain, box_sphere
from sim_world.render.texture import build_look
from sim_world.terrain import Terrain

ZNEAR_M = 0.2
ZFAR_M = 20000.0
GROUP_VISIBLE, GROUP_HIDDEN = 1, 3  # objects in the hidden group are culled (not drawn)
_RING_TEXTURE_PX = 2048
_RING_DROP_M = 1.5  # the ring sits this far below the fine terrain, which covers it where both exist
_RING_OVERLAP_M = 30.0  # and reaches this far under the terrain's edge, so that no gap opens between them
_RING_SEGMENT_CELLS = 4  # ring cells per culled segment


@dataclass
class RenderWorld:
    """A compiled render model and what the renderer needs to drive it."""

    model: mujoco.MjModel
    data: mujoco.MjData
    camera_id: int
    mocap_id: int
    terrain: TerrainLod  # the terrain tiles and their levels of detail
    terrain_geom_ids: np.ndarray  # (tiles, levels) geom of each tile at each level
    cull_geom_ids: np.ndarray  # (k,) geoms drawn only when in view: ring segments and merged object meshes
    cull_centres_m: np.ndarray  # (k, 3) bounding-sphere centres
    cull_radii_m: np.ndarray  # (k,)
    cull_max_range_m: np.ndarray  # (k,) not drawn beyond this distance (inf for the ring)
    gray_textures: dict[int, np.ndarray]  # model texture id -> grey image to upload (emptied by the renderer)


def _add_texture(spec: mujoco.MjSpec, name: str, gray_map: np.ndarray, uploads: dict) -> None:
    """Grey texture ``gray_map`` (map order: row 0 = south) with its matte material of the same name.

    MuJoCo's classic renderer uploads only RGB(A) textures, three times the memory of grey in the model and
    on the GL side; so the model holds a 4x4 placeholder and the renderer uploads the grey image itself
    (``uploads[name]``, rows in texture order: row 0 is the north edge).
    """
    uploads[name] = np.ascontiguousarray(gray_map[::-1])
    tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_2D, width=4, height=4, nchannel=3)
    tex.data = bytes([128]) * (4 * 4 * 3)
    mat = spec.add_material(name=name, specular=0.0, shininess=0.0, reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = name


def _add_ring(
    spec: mujoco.MjSpec, terrain: Terrain, texture: np.ndarray, uploads: dict
) -> list[tuple[str, np.ndarray, float]]:
    """The horizon: four coarse mesh strips around the terrain square out to ring_size_m (at the spacing of
    ``Terrain.ring_heights_m``, sampled from the same height function), slightly under the terrain's edge,
    textured with a downsized copy of the terrain's texture repeating with its period.

    Strips, not one ring under the terrain: that one would be rasterised again under every terrain pixel.
    Each strip is cut into segments of ``_RING_SEGMENT_CELLS`` cells, culled when out of view (the ring's
    triangles cost as much as the terrain's at its levels of detail). Returns (name, centre, radius).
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
        along_x = len(xs) >= len(ys)
        cells = (len(xs) if along_x else len(ys)) - 1
        for k, a in enumerate(range(0, cells, _RING_SEGMENT_CELLS)):
            part = slice(a, min(a + _RING_SEGMENT_CELLS, cells) + 1)
            seg_x, seg_y = (xs[part], ys) if along_x else (xs, ys[part])
            X, Y = np.meshgrid(seg_x, seg_y)
            H = terrain.continuous_height_m(X, Y) - _RING_DROP_M
            add_grid_mesh(spec, f"{name}_{k}", seg_x, seg_y, H, "ring", c.size_m)
            lo, hi = np.array([seg_x[0], seg_y[0], H.min()]), np.array([seg_x[-1], seg_y[-1], H.max()])
            centre, radius = box_sphere(lo, hi)
            out.append((f"{name}_{k}", centre, float(radius)))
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
    _add_texture(spec, "terrain", look.texture, uploads)
    lod = add_terrain(spec, terrain, cfg.terrain_tiles, cfg.terrain_lod_levels, "terrain")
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
    data = mujoco.MjData(model)
    return RenderWorld(
        model=model,
        data=data,
        camera_id=model.camera("stereo").id,
        mocap_id=int(model.body("stereo_rig").mocapid[0]),
        terrain=lod,
        terrain_geom_ids=np.array([[model.geom(n).id for n in tile] for tile in lod.geom_names], dtype=int),
        cull_geom_ids=np.array([model.geom(n).id for n, _, _ in ring] + [model.geom(m.name).id for m in meshes]),
        cull_centres_m=np.array([c for _, c, _ in ring] + [m.centre_m for m in meshes]).reshape(-1, 3),
        cull_radii_m=np.array([r for _, _, r in ring] + [m.radius_m for m in meshes]),
        cull_max_range_m=np.r_[np.full(len(ring), np.inf), np.full(len(meshes), cfg.cull_distance_m)],
        gray_textures={model.texture(name).id: img for name, img in uploads.items()},
    )
