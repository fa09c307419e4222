"""VO "pseudo-absolute" update ([4,19] in the paper, used for the first 220 s of Sec. 5.3).

The VO relative poses (body frame, Eq. 36) are chained into an absolute pose T_vo, anchored at the
EKF's cloned pose at the first VO frame, and T_vo updates the current pose as if it were absolute, with
only the per-frame covariance: the chain's drift is ignored, which makes the filter overconfident and
lets it reject GPS and barometer (Fig. 16). Residual (p_vo - p, log(R^T R_vo)); H = (I, J_r(-r)^-1).
"""

from __future__ import annotations

import numpy as np

from estimator.rotation import log_vec, right_jacobian_inv
from estimator.state import IDX, NavPose, NavState
from estimator.state_helper import MeasurementModel, StateHelper
from measurements import UpdateRecord


def chain_pose(
    x: NavState, R_b0b1: np.ndarray, p_b0b1: np.ndarray, cov_b: np.ndarray
) -> tuple[tuple[np.ndarray, np.ndarray], np.ndarray]:
    """T_vo(t1) = T_vo(t0) * T_b0b1 (T_vo(t0) := clone pose at the first frame); nav-frame covariance."""
    p0, R0 = x.T_vo if x.T_vo is not None else (x.p_nl, x.R_nl)
    A = np.eye(6)
    A[0:3, 0:3] = R0  # translation noise from the b0 frame into nav; rotation noise stays right-multiplied
    return (p0 + R0 @ p_b0b1, R0 @ R_b0b1), A @ cov_b @ A.T


def vo_pseudo_absolute_model(
    x: NavState, p_vo: np.ndarray, R_vo: np.ndarray, cov_n: np.ndarray, t_s: float, gate: float
) -> MeasurementModel:
    """Absolute pose residual and Jacobian (position rows, rotation rows)."""
    r_theta = log_vec(x.R_nb.T @ R_vo)
    H = np.zeros((6, IDX.dim))
    H[0:3, IDX.p_nb] = np.eye(3)
    H[3:6, IDX.theta_nb] = right_jacobian_inv(-r_theta)
    return MeasurementModel("vo", t_s, np.concatenate([p_vo - x.p_nb, r_theta]), H, cov_n, gate)


def update_vo_pseudo_absolute(
    helper: StateHelper,
    x: NavState,
    P: np.ndarray,
    R_b0b1: np.ndarray,
    p_b0b1: np.ndarray,
    cov_b: np.ndarray,
    t_s: float,
    gate: float,
) -> tuple[NavState, np.ndarray, UpdateRecord]:
    """Chain the relative pose into T_vo, then update the current pose with it; T_vo kept in the state."""
    (p_vo, R_vo), cov_n = chain_pose(x, R_b0b1, p_b0b1, cov_b)
    x_new, P_new, rec = helper.update(x, P, vo_pseudo_absolute_model(x, p_vo, R_vo, cov_n, t_s, gate))
    return x_new._replace(T_vo=NavPose(p_vo, R_vo)), P_new, rec
