"""Ground truth (world ENU, take-off origin) expressed in the estimator's nav frame (NED, first GPS fix).

The nav frame of the paper (Sec. 4) is a local NED tangent plane at the first GPS fix; ground truth lives
in the world ENU tangent plane at the take-off point. Positions go through geodetic coordinates (pymap3d,
WGS84), so the few-km offset between the two tangent planes is handled exactly; orientations and
velocities are rotated by ``R_n_w`` = (ENU at the take-off origin) -> (NED at the nav origin).
:func:`paper_truth_in_nav` builds the paper's own truth (GPS and barometer) for scoring beside the true one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pymap3d

from measurements import BaroSample, GpsFix, GroundTruthTrack, atmosphere


@dataclass(frozen=True, slots=True)
class NavTrack:
    """A pose track in the nav frame ``n`` (NED). ``v_n_m_s`` is None when only poses are known (TUM files)."""

    t_s: np.ndarray  # (N,)
    p_nb_m: np.ndarray  # (N, 3) body (IMU) origin in nav
    R_nb: np.ndarray  # (N, 3, 3) body FRD -> nav NED
    v_n_m_s: np.ndarray | None = None  # (N, 3)

    def __post_init__(self) -> None:
        n = np.shape(self.t_s)[0]
        for name, shape in (("p_nb_m", (n, 3)), ("R_nb", (n, 3, 3))):
            if np.shape(getattr(self, name)) != shape:
                raise ValueError(f"NavTrack.{name}: expected shape {shape}, got {np.shape(getattr(self, name))}")
        if self.v_n_m_s is not None and np.shape(self.v_n_m_s) != (n, 3):
            raise ValueError(f"NavTrack.v_n_m_s: expected shape {(n, 3)}, got {np.shape(self.v_n_m_s)}")
        if n > 1 and not np.all(np.diff(self.t_s) > 0):
            raise ValueError("NavTrack.t_s: timestamps must be strictly increasing")


def _R_ned_ecef(lat_deg: float, lon_deg: float) -> np.ndarray:
    """Rows are the north, east, down unit vectors at (lat, lon) in ECEF."""
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    sl, cl, so, co = np.sin(lat), np.cos(lat), np.sin(lon), np.cos(lon)
    return np.array([[-sl * co, -sl * so, cl], [-so, co, 0.0], [-cl * co, -cl * so, -sl]])


def _R_enu_ecef(lat_deg: float, lon_deg: float) -> np.ndarray:
    """Rows are the east, north, up unit vectors at (lat, lon) in ECEF."""
    ned = _R_ned_ecef(lat_deg, lon_deg)
    return np.stack([ned[1], ned[0], -ned[2]])


def R_n_w(world_origin_deg: tuple[float, float], nav_origin_deg: tuple[float, float]) -> np.ndarray:
    """Rotation of world-ENU vectors (tangent plane at ``world_origin``) into nav-NED (at ``nav_origin``)."""
    return _R_ned_ecef(*nav_origin_deg) @ _R_enu_ecef(*world_origin_deg).T


def ground_truth_in_nav(gt: GroundTruthTrack, nav_origin: tuple[float, float, float]) -> NavTrack:
    """Ground truth in the nav frame whose origin is the geodetic point ``nav_origin`` = (lat deg, lon deg, h m).

    p_nb: ENU -> geodetic -> NED (pymap3d, vectorised); R_nb = R_n_w R_wb; v_n = R_n_w v_w.
    """
    lat0, lon0, h0 = (float(x) for x in nav_origin)
    if not (-90.0 <= lat0 <= 90.0 and -180.0 <= lon0 <= 360.0 and np.isfinite(h0)):
        raise ValueError(f"nav_origin: {nav_origin!r} is not a geodetic point (lat deg, lon deg, height m)")
    p_w = np.asarray(gt.p_wb_m, dtype=float)
    lat, lon, h = pymap3d.enu2geodetic(
        p_w[:, 0], p_w[:, 1], p_w[:, 2], gt.origin_lat_deg, gt.origin_lon_deg, gt.origin_height_m
    )
    n, e, d = pymap3d.geodetic2ned(lat, lon, h, lat0, lon0, h0)
    R = R_n_w((gt.origin_lat_deg, gt.origin_lon_deg), (lat0, lon0))
    return NavTrack(
        t_s=np.asarray(gt.t_s, dtype=float),
        p_nb_m=np.column_stack([n, e, d]),
        R_nb=np.einsum("ij,njk->nik", R, gt.R_wb),
        v_n_m_s=np.asarray(gt.v_w_m_s) @ R.T,
    )


def gps_fixes_in_nav(fixes: Sequence[GpsFix], nav_origin: tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray]:
    """GPS antenna fixes as (t_s (N,), p_n_m (N, 3)) in the nav frame with origin ``nav_origin``."""
    if not fixes:
        return np.zeros(0), np.zeros((0, 3))
    lat, lon, h = (np.array([getattr(f, k) for f in fixes]) for k in ("lat_deg", "lon_deg", "height_m"))
    n, e, d = pymap3d.geodetic2ned(lat, lon, h, *nav_origin)
    return np.array([f.t_s for f in fixes]), np.column_stack([n, e, d])


def paper_truth_in_nav(
    fixes: Sequence[GpsFix],
    baro: Sequence[BaroSample],
    gt: NavTrack,
    nav_origin: tuple[float, float, float],
    t_bg_m: Sequence[float],
    rest_speed_m_s: float = 0.2,
) -> NavTrack:
    """The paper's ground truth (Fig. 13 caption: GPS and barometer minus their values at take-off) at the
    times of ``gt``, for the body (IMU) origin, in the nav frame with origin ``nav_origin`` (the first fix).

    x, y: the receiver's fixes (every one, those withheld in outages included) minus the first fix,
    interpolated linearly to the times of ``gt``; z: minus the barometer's ISA height above its mean while
    at rest (the samples before the true speed first exceeds ``rest_speed_m_s``; the first sample if none).
    The antenna lever arm is removed with the true attitude: p_b = p_g - R_nb t_bg (Eq. 39). Orientation
    is the true one (the paper's truth has none; only positions are scored against it).
    """
    if len(fixes) < 2 or not baro:
        raise ValueError("paper truth: needs at least two GPS reference fixes and one barometer sample")
    t_g, p_g = gps_fixes_in_nav(fixes, nav_origin)
    t_b = np.array([s.t_s for s in baro])
    h_b = np.asarray(atmosphere.height_m_from_pressure_pa(np.array([s.pressure_pa for s in baro])), float)
    t = gt.t_s
    speed = np.linalg.norm(gt.v_n_m_s, axis=1) if gt.v_n_m_s is not None else np.zeros(t.size)
    moving = np.flatnonzero(speed > rest_speed_m_s)
    t_move = t[moving[0]] if moving.size else t[-1]
    at_rest = t_b < t_move
    h_rest = float(np.mean(h_b[at_rest])) if np.any(at_rest) else float(h_b[0])
    p_ant = np.column_stack(
        [np.interp(t, t_g, p_g[:, 0]), np.interp(t, t_g, p_g[:, 1]), -(np.interp(t, t_b, h_b) - h_rest)]
    )
    p_b = p_ant - np.einsum("nij,j->ni", gt.R_nb, np.asarray(t_bg_m, float))
    return NavTrack(t_s=t, p_nb_m=p_b, R_nb=gt.R_nb, v_n_m_s=None)


def evaluation_origin(
    fixes: Sequence[GpsFix], gt: GroundTruthTrack, nav_origin: tuple[float, float, float], t_bg_m: Sequence[float]
) -> tuple[tuple[float, float, float], np.ndarray]:
    """The nav frame's origin for scoring: the antenna's TRUE position at the estimator's first GPS fix.

    The estimator puts its origin at the first fix as measured (``nav_origin``, the fix among ``fixes``);
    that fix's own error (up to metres, vertical twice horizontal) is a constant no estimator without an
    absolute reference can observe. As the paper does (its truth is GPS and barometer minus their values at
    take-off, Fig. 13), scores are taken relative to the true take-off position; the first fix's error is
    reported beside them (NED, metres). ``t_bg_m``: the antenna in body FRD.
    """
    finite = (f for f in fixes if np.isfinite(f.lat_deg) and np.isfinite(f.lon_deg))  # a NaN row places nothing
    fix = min(finite, key=lambda f: abs(f.lat_deg - nav_origin[0]) + abs(f.lon_deg - nav_origin[1]))
    i = int(np.argmin(np.abs(gt.t_s - fix.t_s)))
    p_ant_w = gt.p_wb_m[i] + gt.R_wb[i] @ np.asarray(t_bg_m, dtype=float)
    lat, lon, h = pymap3d.enu2geodetic(*p_ant_w, gt.origin_lat_deg, gt.origin_lon_deg, gt.origin_height_m)
    error_ned = np.array(pymap3d.geodetic2ned(*nav_origin, lat, lon, h))
    return (float(lat), float(lon), float(h)), error_ned
