"""Geodetic wrappers: round trips to the millimetre, and the local-level velocity rotation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from measurements.so3 import R_NED_ENU
from sim_world.sensors.geodetic import (
    GeodeticOrigin,
    geodetic_to_ned,
    geodetic_to_world,
    ned_to_geodetic,
    world_to_geodetic,
    world_velocity_to_local_ned,
)

ORIGIN = GeodeticOrigin()
_lat = st.floats(-80.0, 80.0)
_lon = st.floats(-179.0, 179.0)


@settings(max_examples=50, deadline=None)
@given(lat0=_lat, lon0=_lon, dlat=st.floats(-0.05, 0.05), dlon=st.floats(-0.05, 0.05), h=st.floats(-100.0, 3000.0))
def test_geodetic_ned_geodetic_round_trip_to_the_millimetre(lat0, lon0, dlat, dlon, h) -> None:
    origin = GeodeticOrigin(lat_deg=lat0, lon_deg=lon0, height_m=100.0)
    p_n = geodetic_to_ned(np.array([lat0 + dlat]), np.array([lon0 + dlon]), np.array([h]), origin)
    lat, lon, hh = ned_to_geodetic(p_n, origin)
    back = geodetic_to_ned(lat, lon, hh, origin)
    np.testing.assert_allclose(back, p_n, atol=1e-3)
    assert abs(lat[0] - (lat0 + dlat)) < 1e-8 and abs(lon[0] - (lon0 + dlon)) < 1e-8 and abs(hh[0] - h) < 1e-3


def test_world_geodetic_round_trip_and_the_default_origin() -> None:
    rng = np.random.default_rng(0)
    p_w = rng.uniform(-5000.0, 5000.0, size=(200, 3))
    lat, lon, h = world_to_geodetic(p_w, ORIGIN)
    np.testing.assert_allclose(geodetic_to_world(lat, lon, h, ORIGIN), p_w, atol=1e-3)
    lat0, lon0, h0 = world_to_geodetic(np.zeros((1, 3)), ORIGIN)
    np.testing.assert_allclose([lat0[0], lon0[0], h0[0]], [ORIGIN.lat_deg, ORIGIN.lon_deg, ORIGIN.height_m], atol=1e-9)
    # world ENU and the NED about the same origin differ by the axis swap only
    np.testing.assert_allclose(geodetic_to_ned(lat, lon, h, ORIGIN), p_w @ R_NED_ENU.T, atol=1e-3)


def test_velocity_at_the_origin_is_the_axis_swap_and_tilts_far_away() -> None:
    v_w = np.array([[3.0, 4.0, -1.0]])
    at_origin = world_velocity_to_local_ned(v_w, ORIGIN, np.array([ORIGIN.lat_deg]), np.array([ORIGIN.lon_deg]))
    np.testing.assert_allclose(at_origin, v_w @ R_NED_ENU.T, atol=1e-12)
    lat, lon, _ = world_to_geodetic(np.array([[10_000.0, 0.0, 0.0]]), ORIGIN)
    far = world_velocity_to_local_ned(np.array([[0.0, 0.0, 1.0]]), ORIGIN, lat, lon)
    assert np.linalg.norm(far) == pytest.approx(1.0, abs=1e-12)
    assert abs(far[0, 1]) > 1e-3  # 10 km east: "up" of the origin leans east by ~1.6 mrad
