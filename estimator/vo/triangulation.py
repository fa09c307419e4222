"""Static-stereo depth (Sec. 3.1, Eq. 1) and multi-view stereo triangulation (Sec. 3.2, Fig. 3)."""

from __future__ import annotations

import numpy as np

from estimator.vo.camera import StereoCamera
from measurements import so3


def stereo_depth_sigma(cam: StereoCamera, z_m: np.ndarray, sigma_d_px: float) -> np.ndarray:
    """Eq. 1: sigma_z = z^2 sigma_d / (f_x B)."""
    return z_m**2 * sigma_d_px / (cam.fx_px * cam.baseline_m)


def rays_from_stereo(cam: StereoCamera, T_mc: np.ndarray, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Left and right rays of stereo observations (u_l, v_l, u_r) from a camera at T_mc.

    Returns origins and unit directions, each (N, 2, 3), in the map frame.
    """
    R, p = T_mc[:3, :3], T_mc[:3, 3]
    dirs = np.stack([_bearings(cam, obs, 0), _bearings(cam, obs, 2)], axis=1) @ R.T
    dirs /= np.linalg.norm(dirs, axis=2, keepdims=True)
    o_r = p + R[:, 0] * cam.baseline_m
    origins = np.broadcast_to(np.stack([p, o_r]), dirs.shape)
    return origins, dirs


def intersect_rays(origins: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Least-squares intersection of K rays per point (Sec. 3.2): (N, K, 3) origins, unit dirs -> (N, 3).

    Minimises sum_k |(I - d_k d_k^T)(X - o_k)|^2.
    """
    A = np.eye(3) - np.einsum("nki,nkj->nkij", dirs, dirs)
    b = np.einsum("nkij,nkj->ni", A, origins)
    return np.linalg.solve(A.sum(axis=1), b[..., None])[..., 0]


def epipolar_distance_px(
    cam: StereoCamera, R_10: np.ndarray, t_10: np.ndarray, x0: np.ndarray, x1: np.ndarray
) -> np.ndarray:
    """Distance (px) of bearings x1 (N, 3) in view 1 to the epipolar lines of x0 (N, 3) from view 0.

    P_1 = R_10 P_0 + t_10; essential matrix E = [t_10]x R_10, x1^T E x0 = 0.
    """
    lines = x0 @ (so3.skew(t_10) @ R_10).T
    num = np.abs(np.einsum("ni,ni->n", x1, lines))
    return num / np.maximum(np.hypot(lines[:, 0], lines[:, 1]), 1e-12) * cam.fx_px


def triangulate_keyframe_pair(
    cam: StereoCamera,
    T_mk0: np.ndarray,
    obs0: np.ndarray,
    T_mk1: np.ndarray,
    obs1: np.ndarray,
    max_epipolar_px: float,
    min_parallax_rad: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Fig. 3: four rays (two keyframes x two cameras) -> (N, 3) map points and an (N,) validity mask.

    Valid where both the left-left and the right-right epipolar checks pass, the left rays have at least
    ``min_parallax_rad`` between them, and the point lies in front of both keyframes.
    """
    T_10 = np.linalg.inv(T_mk1) @ T_mk0
    R_10, t_10 = T_10[:3, :3], T_10[:3, 3]
    b = np.array([cam.baseline_m, 0.0, 0.0])
    o0, d0 = rays_from_stereo(cam, T_mk0, obs0)
    o1, d1 = rays_from_stereo(cam, T_mk1, obs1)
    x0_l, x1_l = _bearings(cam, obs0, 0), _bearings(cam, obs1, 0)
    x0_r, x1_r = _bearings(cam, obs0, 2), _bearings(cam, obs1, 2)
    ok = epipolar_distance_px(cam, R_10, t_10, x0_l, x1_l) < max_epipolar_px
    ok &= epipolar_distance_px(cam, R_10, R_10 @ b + t_10 - b, x0_r, x1_r) < max_epipolar_px
    ok &= np.einsum("ni,ni->n", d0[:, 0], d1[:, 0]) < np.cos(min_parallax_rad)
    P_m = intersect_rays(np.concatenate([o0, o1], axis=1), np.concatenate([d0, d1], axis=1))
    for T in (T_mk0, T_mk1):
        ok &= (P_m - T[:3, 3]) @ T[:3, 2] > 0.0
    return P_m, ok


def _bearings(cam: StereoCamera, obs: np.ndarray, u_col: int) -> np.ndarray:
    return np.stack(
        [(obs[:, u_col] - cam.cx_px) / cam.fx_px, (obs[:, 1] - cam.cy_px) / cam.fy_px, np.ones(len(obs))], axis=1
    )
