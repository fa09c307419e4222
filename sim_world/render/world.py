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
_RING_DROP_M = 1.5  # the ring sits this far below the fine terrain, which covers it where both exist


@dataclass
class RenderWorld:
    """A compiled render model and what the renderer needs to drive it."""

    model: mujoco.MjModel
    data: mujoco.MjData
    camera_id: int
    mocap_id: int
    object_geom_ids: np.ndarray  # (k,) geoms of merged object meshes
    object_centres_m: np.ndarray  # (k, 3)
    object_radii_m: np.ndarray  # (k,)


def _add_hfield(spec: mujoco.MjSpec, name: str, heights_m: np.ndarray, half_m: float, drop_m: float) -> None:
    """Heightfield geom from a (rows = y north, cols = x east) grid of world heights."""
    lo, hi = float(heights_m.min()), float(heights_m.max())
    span = max(hi - lo, 1e-3)
    n_rows, n_cols = heights_m.shape
    hf = spec.add_hfield(name=name, size=[half_m, half_m, span, 1.0], nrow=n_rows, ncol=n_cols)
    hf.userdata = ((heights_m - lo) / span).ravel().tolist()
    spec.worldbody.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_HFIELD,
        hfieldname=name,
        material=name,
        pos=[0, 0, lo - drop_m],
        contype=0,
        conaffinity=0,
        group=0,
    )


def _add_texture(spec: mujoco.MjSpec, name: str, gray_map: np.ndarray, repeat: float) -> None:
    """A grey texture (map order: row 0 = south) as RGB, and a matte material mapping it ``repeat`` times."""
    img = np.ascontiguousarray(gray_map[::-1])  # MuJoCo texture row 0 is the north edge of the hfield
    n_rows, n_cols = img.shape
    tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_2D, width=n_cols, height=n_rows, nchannel=3)
    rgb = np.empty((n_rows, n_cols, 3), np.uint8)
    rgb[...] = img[..., None]
    tex.data = rgb.tobytes()
    mat = spec.add_material(name=name, texrepeat=[repeat, repeat], specular=0.0, shininess=0.0, reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = name


def _ring_heights(terrain: Terrain) -> np.ndarray:
    """Ring grid with samples well inside the fine square pushed down, so only its outside shows."""
    c = terrain.config
    H = terrain.ring_heights_m.copy()
    g = np.linspace(-c.ring_size_m / 2, c.ring_size_m / 2, c.ring_samples)
    step = g[1] - g[0]
    inside = np.abs(g) < c.size_m / 2 - step
    H[np.ix_(inside, inside)] = terrain.min_height_m - 30.0
    return H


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
    _add_texture(spec, "terrain", look.texture, 1.0)
    _add_hfield(spec, "terrain", terrain.heights_m, c.size_m / 2, 0.0)
    if cfg.ring and c.ring_size_m > c.size_m:
        small = cv2.resize(look.texture, (_RING_TEXTURE_PX, _RING_TEXTURE_PX), interpolation=cv2.INTER_AREA)
        _add_texture(spec, "ring", small, c.ring_size_m / c.size_m)
        _add_hfield(spec, "ring", _ring_heights(terrain), c.ring_size_m / 2, _RING_DROP_M)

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
    ids = np.array([model.geom(m.name).id for m in meshes], dtype=int)
    return RenderWorld(
        model=model,
        data=data,
        camera_id=model.camera("stereo").id,
        mocap_id=int(model.body("stereo_rig").mocapid[0]),
        object_geom_ids=ids,
        object_centres_m=np.array([m.centre_m for m in meshes]).reshape(-1, 3),
        object_radii_m=np.array([m.radius_m for m in meshes]),
    )
