"""Ground truth in the nav frame: pymap3d round trip, tangent-plane rotation, orientation and velocity; the
paper's truth (GPS and barometer relative to take-off)."""

from __future__ import annotations

import numpy as np
import pymap3d
import pytest

from evaluation.frames import R_n_w, gps_fixes_in_nav, ground_truth_in_nav, paper_truth_in_nav
from measurements import BaroSample, GpsFix, GroundTruthTrack, atmosphere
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


def _flight_with_rest(duration_s: float = 60.0, rest_s: float = 5.0) -> GroundTruthTrack:
    """At rest, then a climbing circle (radius 20 m, 2 m/s) with the heading along the path; 200 Hz."""
    t = np.arange(0.0, duration_s, 0.005)
    tau = np.clip(t - rest_s, 0.0, None)
    w = 0.1
    p_w = np.column_stack([20.0 * np.sin(w * tau), 20.0 * (1 - np.cos(w * tau)), 0.2 * tau])
    v_w = np.gradient(p_w, t, axis=0)
    # Yaw only (FRD body in ENU world): roll and pitch zero keep the lever arm's vertical part constant.
    yaw_ned = np.pi / 2 - w * tau
    R_wb = np.einsum("ij,njk->nik", R_NED_ENU.T, np.stack([R_from_euler_zyx(0.0, 0.0, y) for y in yaw_ned]))
    z = np.zeros((t.size, 3))
    return GroundTruthTrack(t, p_w, R_wb, v_w, z, z, z, z, *ORIGIN)


def test_paper_truth_is_the_true_track_when_gps_has_a_constant_error_and_baro_an_offset() -> None:
    gt = _flight_with_rest()
    t_bg = np.array([0.1, 0.0, -0.3])
    p_ant_w = gt.p_wb_m + np.einsum("nij,j->ni", gt.R_wb, t_bg)
    bias_enu = np.array([2.0, -1.5, 3.0])  # the receiver's (slowly varying) error, constant here
    k = np.arange(0, gt.t_s.size, 50)  # 4 Hz
    lat, lon, h = pymap3d.enu2geodetic(*(p_ant_w[k] + bias_enu).T, *ORIGIN)
    fixes = [
        GpsFix(gt.t_s[i], gt.t_s[i], la, lo, hh, np.zeros(3), 1.0, 2.0, 9)
        for i, la, lo, hh in zip(k, lat, lon, h, strict=True)
    ]
    kb = np.arange(0, gt.t_s.size, 4)  # 50 Hz; a 4 m offset of the barometer's absolute height
    pressure = atmosphere.pressure_pa_from_height_m(ORIGIN[2] + gt.p_wb_m[kb, 2] + 4.0)
    baro = [BaroSample(gt.t_s[i], gt.t_s[i], p, 288.0) for i, p in zip(kb, pressure, strict=True)]
    nav_origin = (fixes[0].lat_deg, fixes[0].lon_deg, fixes[0].height_m)  # the estimator's: the first fix

    true_origin = pymap3d.enu2geodetic(*p_ant_w[0], *ORIGIN)  # the antenna's true position at the first fix
    true_nav = ground_truth_in_nav(gt, true_origin)
    paper = paper_truth_in_nav(fixes, baro, true_nav, nav_origin, t_bg)
    # Minus the first fix, the constant GPS error cancels; minus the rest height, the baro offset does.
    inside = paper.t_s <= fixes[-1].t_s  # after the last fix the reference holds its last value
    np.testing.assert_allclose(paper.p_nb_m[inside], true_nav.p_nb_m[inside], atol=0.01)
    np.testing.assert_array_equal(paper.t_s, true_nav.t_s)


def test_paper_truth_needs_fixes_and_baro() -> None:
    gt = ground_truth_in_nav(_flight_with_rest(10.0), ORIGIN)
    with pytest.raises(ValueError, match="paper truth"):
        paper_truth_in_nav([], [], gt, ORIGIN, (0.0, 0.0, 0.0))
