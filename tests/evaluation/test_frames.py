"""Ground truth in the nav frame: pymap3d round trip, tangent-plane rotation, orientation and velocity."""

from __future__ import annotations

import numpy as np
import pymap3d
import pytest

from evaluation.frames import R_n_w, gps_fixes_in_nav, ground_truth_in_nav
from measurements import GpsFix, GroundTruthTrack
from measurements.so3 import R_NED_ENU, R_from_euler_zyx

ORIGIN = (47.3977, 8.5456, 488.0)


def _gt(p_w: np.ndarray, R_wb: np.ndarray, v_w: np.ndarray) -> GroundTruthTrack:
    n = p_w.shape[0]
    z = np.zeros((n, 3))
    return GroundTruthTrack(np.arange(n) * 0.005, p_w, R_wb, v_w, z, z, z, z, *ORIGIN)


def test_same_origin_is_enu_to_ned_swap() -> None:
    p_w = np.array([[10.0, 20.0, 30.0], [-5.0, 3.0, 1.0]])
    R_wb = np.stack([np.eye(3), R_from_euler_zyx(0.1, 0.2, 0.3)])
    v_w = np.array([[1.0, 2.0, 3.0], [0.0, 0.0, 1.0]])
    nav = ground_truth_in_nav(_gt(p_w, R_wb, v_w), ORIGIN)
    np.testing.assert_allclose(nav.p_nb_m, p_w @ R_NED_ENU.T, atol=1e-6)
    np.testing.assert_allclose(nav.v_n_m_s, v_w @ R_NED_ENU.T, atol=1e-12)
    np.testing.assert_allclose(nav.R_nb, np.einsum("ij,njk->nik", R_NED_ENU, R_wb), atol=1e-12)


def test_offset_origin_matches_geodetic_round_trip() -> None:
    # Nav origin = geodetic point of world (3000 m E, -2000 m N, 40 m U); a few km away.
    lat0, lon0, h0 = pymap3d.enu2geodetic(3000.0, -2000.0, 40.0, *ORIGIN)
    p_w = np.array([[3000.0, -2000.0, 40.0], [3100.0, -1950.0, 60.0]])
    nav = ground_truth_in_nav(_gt(p_w, np.stack([np.eye(3)] * 2), np.zeros((2, 3))), (lat0, lon0, h0))
    np.testing.assert_allclose(nav.p_nb_m[0], 0.0, atol=1e-6)
    # Displacement between the two samples is rotated by the exact tangent-plane rotation.
    R = R_n_w(ORIGIN[:2], (lat0, lon0))
    np.testing.assert_allclose(nav.p_nb_m[1] - nav.p_nb_m[0], R @ (p_w[1] - p_w[0]), atol=1e-3)
    # The planes differ by micro-radians (km / earth radius), not zero.
    angle = np.arccos((np.trace(R_NED_ENU.T @ R) - 1) / 2)
    assert 1e-5 < angle < 1e-3
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)


def test_bad_nav_origin_is_named() -> None:
    gt = _gt(np.zeros((1, 3)), np.eye(3)[None], np.zeros((1, 3)))
    with pytest.raises(ValueError, match="nav_origin"):
        ground_truth_in_nav(gt, (123.0, 8.0, 0.0))


def test_gps_fixes_in_nav() -> None:
    lat, lon, h = pymap3d.ned2geodetic(10.0, -20.0, -30.0, *ORIGIN)
    fix = GpsFix(1.0, 1.1, lat, lon, h, np.zeros(3), 1.0, 2.0, 9)
    t, p = gps_fixes_in_nav([fix, fix], ORIGIN)
    np.testing.assert_allclose(t, [1.0, 1.0])
    np.testing.assert_allclose(p, [[10.0, -20.0, -30.0]] * 2, atol=1e-6)
    assert gps_fixes_in_nav([], ORIGIN)[1].shape == (0, 3)
