"""Local bundle adjustment over the keyframe window, structure-only (paper Sec. 3.4, Eq. 7, Fig. 5).

Each map point is refined from its left and right reprojection errors in every window keyframe that
observes it. The paper's unary I_4x4 edges keep keyframe poses almost fixed; here they are held fixed
(the limit of a strong unary prior), so points are independent and each takes its own 3x3 Gauss-Newton
solve, vectorised over all points. A Huber kernel bounds outlier observations.
"""

from __future__ import annotations

import numpy as np

from estimator.vo.camera import (
    StereoCamera,
    pixel_noise_cov,
    residual_jacobian_point,
    residual_jacobian_pose,
    residual_whitening,
)


def refine_points(
    cam: StereoCamera,
    P_m: np.ndarray,
    point_index: np.ndarray,
    R_cm: np.ndarray,
    t_cm: np.ndarray,
    obs: np.ndarray,
    has_right: np.ndarray,
    sigma_px: float,
    huber_k: float,
    iterations: int,
    pose_cov: np.ndarray | None = None,
    sigma_d_px: float | None = None,
    sigma_d_per_px: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gauss-Newton on N points from M observations.

    ``point_index`` (M,) which point each observation sees; ``R_cm`` (M, 3, 3), ``t_cm`` (M, 3) the
    observing keyframe's camera-from-map pose; ``obs`` (M, 3) measured (u_l, v_l, u_r); ``has_right`` (M,);
    ``pose_cov`` optional (M, 6, 6) covariance of each observing pose (Eq. 14 chart): held fixed, the pose
    error is propagated into that observation's noise through the Eq. 13 Jacobian; ``sigma_d_px`` the stereo
    matcher's disparity sigma (``pixel_noise_cov``; None: independent rows of ``sigma_px``), ``sigma_d_per_px`` its
    growth with each observation's measured disparity u_l - u_r.
    Returns refined points (N, 3), their covariances (N, 3, 3) (inverse of J^T W J) and an (N,) mask of
    points whose solve was well-conditioned and stayed in front of every observing camera.
    """
    n = len(P_m)
    P = P_m.copy()
    ok = np.ones(n, dtype=bool)
    S_px = pixel_noise_cov(sigma_px, sigma_d_px)
    S = pixel_noise_cov(sigma_px, sigma_d_px, sigma_d_per_px, np.where(has_right, obs[:, 0] - obs[:, 2], 0.0))
    if pose_cov is not None:
        P_c0 = np.einsum("mij,mj->mi", R_cm, P[point_index]) + t_cm
        P_c0[:, 2] = np.maximum(P_c0[:, 2], 0.1)
        J_X = residual_jacobian_pose(cam, P_c0)
        S += J_X @ pose_cov @ np.transpose(J_X, (0, 2, 1))
    L_inv = residual_whitening(S, has_right, float(np.linalg.eigvalsh(S_px)[0]))
    H = np.zeros((n, 3, 3))
    for _ in range(max(iterations, 1)):
        P_c = np.einsum("mij,mj->mi", R_cm, P[point_index]) + t_cm
        front = P_c[:, 2] > 0.1
        np.logical_and.at(ok, point_index, front)
        P_c[~front, 2] = 0.1
        r = np.einsum("mij,mj->mi", L_inv, obs - cam.project(P_c))
        J = L_inv @ residual_jacobian_point(cam, P_c, R_cm)
        s = np.linalg.norm(r, axis=1)
        weight = np.where(s <= huber_k, 1.0, huber_k / np.maximum(s, 1e-12))
        H = np.zeros((n, 3, 3))
        g = np.zeros((n, 3))
        np.add.at(H, point_index, np.einsum("mki,mkj->mij", J, J) * weight[:, None, None])
        np.add.at(g, point_index, np.einsum("mki,mk->mi", J, r) * weight[:, None])
        well = np.linalg.cond(H) < 1e10
        ok &= well
        step = np.zeros((n, 3))
        step[well] = -np.linalg.solve(H[well], g[well][..., None])[..., 0]
        P = P + step
    cov = np.full((n, 3, 3), np.nan)
    cov[ok] = np.linalg.inv(H[ok])
    return P, cov, ok
