"""Conversions between the EKF's RelativePose (translation, right rotation error) and the tracking
chart of Eq. 14 (left error on the camera-from-map pose)."""

from __future__ import annotations

import numpy as np

from estimator.vo.pose_tracking import PosePrior
from measurements import RelativePose, so3


def make_T(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def inv_T(T: np.ndarray) -> np.ndarray:
    R, p = T[:3, :3], T[:3, 3]
    return make_T(R.T, -R.T @ p)


def _prior_jacobian(R_c0c1: np.ndarray) -> np.ndarray:
    """X = A (dp, dtheta): the RelativePose error of T_c0c1 as the Eq. 14 error of T_c1c0 (and T_c1m)."""
    A = np.zeros((6, 6))
    A[:3, 3:] = -np.eye(3)
    A[3:, :3] = -R_c0c1.T
    return A


def prior_in_tracking_chart(
    prior: RelativePose, T_c0m: np.ndarray, floor_sigma_m: float = 0.0, floor_sigma_rad: float = 0.0
) -> PosePrior:
    """Predicted T_c1m = (T_c0c1)^-1 T_c0m with its information over X = (dtheta, dt).

    The floor variances are added to the prior's covariance first, so that an overconfident prior cannot
    pin the pose.
    """
    if prior.cov.shape != (6, 6) or not np.all(np.isfinite(prior.cov)):
        raise ValueError(f"prior.cov: expected a finite 6x6 covariance, got shape {prior.cov.shape}")
    T_c1m = inv_T(make_T(prior.R_c0c1, prior.p_c0c1_m)) @ T_c0m
    A = _prior_jacobian(prior.R_c0c1)
    floor = np.diag([floor_sigma_m**2] * 3 + [floor_sigma_rad**2] * 3)
    cov = A @ (prior.cov + floor) @ A.T
    return PosePrior(T_c1m[:3, :3], T_c1m[:3, 3], np.linalg.pinv(0.5 * (cov + cov.T)))


def relative_cov(T_c0c1: np.ndarray, cov_X1: np.ndarray, cov_X0: np.ndarray | None) -> np.ndarray:
    """Covariance over (translation, rotation) of T_c0c1 = T_c0m (T_c1m)^-1 from the two tracking covariances.

    The current frame's error X1 maps by B1 = [[0, -R], [-I, 0]], the previous frame's X0 by
    B0 = [[-[p]x, I], [R^T, 0]]; the two are added as if independent (conservative: both were tracked
    against the same map points, whose errors partly cancel in the relative pose).
    """
    R, p = T_c0c1[:3, :3], T_c0c1[:3, 3]
    B1 = np.zeros((6, 6))
    B1[:3, 3:] = -R
    B1[3:, :3] = -np.eye(3)
    cov = B1 @ cov_X1 @ B1.T
    if cov_X0 is not None:
        B0 = np.zeros((6, 6))
        B0[:3, :3] = -so3.skew(p)
        B0[:3, 3:] = np.eye(3)
        B0[3:, :3] = R.T
        cov = cov + B0 @ cov_X0 @ B0.T
    return 0.5 * (cov + cov.T)
