"""World ENU <-> WGS84 geodetic <-> local NED: thin wrappers around pymap3d.

The world frame ``w`` is the local tangent plane (ENU) at the take-off point, whose geodetic position is a
:class:`GeodeticOrigin`. The default origin is the paper's test site, Fort Indiantown Gap, Pennsylvania
(Sec. 5.1): about 40.437 N, -76.578 E, with an ellipsoidal height of about 140 m (approximate, chosen for
realism; nothing depends on the exact numbers).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pymap3d

from measurements.so3 import R_NED_ENU


@dataclass(frozen=True)
class GeodeticOrigin:
    """WGS84 position of the world origin: latitude/longitude in degrees, ellipsoidal height in metres."""

    lat_deg: float = field(default=40.437, metadata={"range": (-90.0, 90.0)})
    lon_deg: float = field(default=-76.578, metadata={"range": (-180.0, 180.0)})
    height_m: float = field(default=140.0, metadata={"range": (-500.0, 9000.0)})


def world_to_geodetic(p_w_m: np.ndarray, origin: GeodeticOrigin) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(N, 3) world ENU points -> (lat_deg, lon_deg, height_m) arrays of shape (N,)."""
    p = np.atleast_2d(p_w_m)
    lat, lon, h = pymap3d.enu2geodetic(p[:, 0], p[:, 1], p[:, 2], origin.lat_deg, origin.lon_deg, origin.height_m)
    return np.asarray(lat), np.asarray(lon), np.asarray(h)


def geodetic_to_world(
    lat_deg: np.ndarray, lon_deg: np.ndarray, height_m: np.ndarray, origin: GeodeticOrigin
) -> np.ndarray:
    """Geodetic arrays -> (N, 3) world ENU points about ``origin``."""
    e, n, u = pymap3d.geodetic2enu(lat_deg, lon_deg, height_m, origin.lat_deg, origin.lon_deg, origin.height_m)
    return np.column_stack([np.atleast_1d(e), np.atleast_1d(n), np.atleast_1d(u)])


def geodetic_to_ned(
    lat_deg: np.ndarray, lon_deg: np.ndarray, height_m: np.ndarray, origin: GeodeticOrigin
) -> np.ndarray:
    """Geodetic arrays -> (N, 3) local NED points about ``origin`` (e.g. the first GPS fix, DESIGN.md §2)."""
    n, e, d = pymap3d.geodetic2ned(lat_deg, lon_deg, height_m, origin.lat_deg, origin.lon_deg, origin.height_m)
    return np.column_stack([np.atleast_1d(n), np.atleast_1d(e), np.atleast_1d(d)])


def ned_to_geodetic(p_n_m: np.ndarray, origin: GeodeticOrigin) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(N, 3) local NED points about ``origin`` -> (lat_deg, lon_deg, height_m) arrays."""
    p = np.atleast_2d(p_n_m)
    lat, lon, h = pymap3d.ned2geodetic(p[:, 0], p[:, 1], p[:, 2], origin.lat_deg, origin.lon_deg, origin.height_m)
    return np.asarray(lat), np.asarray(lon), np.asarray(h)


def world_velocity_to_local_ned(
    v_w_m_s: np.ndarray, origin: GeodeticOrigin, lat_deg: np.ndarray, lon_deg: np.ndarray
) -> np.ndarray:
    """(N, 3) world ENU velocities -> NED velocities in the local level frame at each (lat, lon).

    What a receiver reports: the velocity in its own local NED, which is tilted against the world tangent
    plane by the earth's curvature (about 0.01 deg per km).
    """
    v = np.atleast_2d(v_w_m_s)
    u, vv, w = pymap3d.enu2uvw(v[:, 0], v[:, 1], v[:, 2], origin.lat_deg, origin.lon_deg)
    e, n, up = pymap3d.uvw2enu(u, vv, w, lat_deg, lon_deg)
    return np.column_stack([np.atleast_1d(e), np.atleast_1d(n), np.atleast_1d(up)]) @ R_NED_ENU.T
