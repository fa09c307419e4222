"""Frozen configs of the render world and the stereo camera (loaded with ``measurements.config.load``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal


@dataclass(frozen=True)
class RenderWorldConfig:
    """The look of the world: texture, 3D objects, light, sky, horizon ring."""

    texture: Literal["natural", "repetitive"] = "natural"  # "repetitive": Fig. 10f's similar texture
    seed: int = 1  # look of the world (texture, object placement); independent of the noise seed
    texture_px: int = field(default=8192, metadata={"range": (256, 16384)})  # one texture over the terrain
    repeat_tile_px: int = field(default=256, metadata={"range": (16, 4096)})  # tile side of the repetitive look
    field_patches: int = field(default=450, metadata={"range": (1, 20000)})  # Voronoi cells
    roads: int = field(default=10, metadata={"range": (0, 200)})
    trees: int = field(default=1200, metadata={"range": (0, 100000)})
    buildings: int = field(default=250, metadata={"range": (0, 20000)})
    cars: int = field(default=60, metadata={"range": (0, 5000)})
    object_chunks: int = field(default=12, metadata={"range": (1, 64)})  # merged meshes per side per material
    cull_distance_m: float = field(default=700.0, metadata={"range": (10.0, 1.0e5)})  # objects beyond: not drawn
    # Terrain tiles per side, each culled when out of view and drawn at its level of detail (terrain_mesh.py).
    terrain_tiles: int = field(default=8, metadata={"range": (1, 64)})
    terrain_lod_levels: int = field(default=4, metadata={"range": (1, 8)})  # every 1st, 2nd, 4th, ... sample
    # A tile is drawn at the coarsest level whose height error looks at most this large; 0: always every sample.
    terrain_lod_error_px: float = field(default=0.5, metadata={"range": (0.0, 100.0)})
    ring: bool = True  # coarse outer terrain ring for the horizon
    # Texture minification: "trilinear" (GL default, smooth) or "bilinear" (nearest mip level: about 5% faster on
    # llvmpipe from 150 m, with faint bands where the mip level changes).
    texture_filter: Literal["trilinear", "bilinear"] = "trilinear"
    sun_azimuth_deg: float = field(default=135.0, metadata={"range": (-360.0, 360.0)})  # from east, ccw
    sun_elevation_deg: float = field(default=50.0, metadata={"range": (5.0, 90.0)})
    ambient: float = field(default=0.35, metadata={"range": (0.0, 1.0)})
    diffuse: float = field(default=0.65, metadata={"range": (0.0, 1.0)})
    sky_zenith_dn: float = field(default=150.0, metadata={"range": (1.0, 255.0)})  # sky grey at the zenith
    sky_horizon_dn: float = field(default=225.0, metadata={"range": (1.0, 255.0)})  # and at the horizon
    cache_dir: str = ".cache/render"  # texture cache; "" disables it
    markers_m: tuple[tuple[float, float, float], ...] = ()  # bright calibration spheres at world points (ENU)
    marker_radius_m: float = field(default=0.15, metadata={"range": (0.001, 100.0)})


@dataclass(frozen=True)
class CameraConfig:
    """Forward-looking rectified stereo pair and its image-formation noise.

    Noise (per pixel, grey levels DN): variance = read_noise_dn**2 + shot_gain_dn * signal_dn, i.e. read
    noise plus Poisson shot noise with ``shot_gain_dn`` DN per electron.
    """

    width_px: int = field(default=640, metadata={"range": (16, 4096)})
    height_px: int = field(default=480, metadata={"range": (16, 4096)})
    fx_px: float = field(default=327.0, metadata={"range": (10.0, 10000.0)})  # = fy; 13.41 m * 10 px / 0.41 m
    pitch_deg: float = field(default=15.0, metadata={"range": (-90.0, 90.0)})  # down from the body x axis
    baseline_m: float = field(default=0.41, metadata={"range": (0.01, 5.0)})
    rate_hz: float = field(default=10.0, metadata={"range": (0.1, 1000.0)})
    position_b_m: tuple[float, float, float] = (0.15, 0.0, 0.05)  # centre of the pair in body FRD
    read_noise_dn: float = field(default=1.5, metadata={"range": (0.0, 50.0)})  # 1-sigma
    shot_gain_dn: float = field(default=0.05, metadata={"range": (0.0, 10.0)})  # DN per electron
    exposure_jitter: float = field(default=0.0, metadata={"range": (0.0, 0.5)})  # 1-sigma relative gain per image
    blur_exposure_s: float = field(default=0.0, metadata={"range": (0.0, 0.1)})  # motion blur; 0 = off
    blur_samples: int = field(default=4, metadata={"range": (2, 32)})  # renders averaged over the exposure
