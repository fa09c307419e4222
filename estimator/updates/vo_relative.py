"""VO relative-pose update through the clone (Eq. 31-35, Joseph form by the StateHelper, Eq. 38).

Model (Eq. 31), body frame: dp = R_nl^T (p_nb - p_nl), dR = R_nl^T R_nb. The measurement is the camera-frame
relative pose turned into the body frame with T_bc (Eq. 36, ``frames.conjugate``), with its rotation
noise right-multiplied: dR_vo = dR exp([n]x).

Deviations from Eq. 33-35 (DESIGN.md §5, checked by the numerical-Jacobian tests):
- Rotation residual r = log(dR_hat^T dR_vo) (Eq. 35, the right-hand form that matches the noise model).
  Its exact Jacobian is J_r(-r)^-1 [I (theta_nb), -dR_hat^T (theta_nl)]; Eq. 33's (R_nl^T R_nb_hat, -I) is the
  same residual expressed in the clone frame at r = 0.
- Eq. 34's ``0_{3x12}`` / ``-I_{3x6}`` are read against the state order of Eq. 26: the translation row is
  (R_nl^T, 0, 0, 0, 0, -R_nl^T, [R_nl^T (p_nb - p_nl)]x) (Eq. 32).
- Beyond the paper, with the optional VO-scale state s (``vo.scale_state``) the measured translation is
  (1 + s) dp: the translation rows are scaled by (1 + s) and gain dp in the s column (s = 0 and inert when
  the state is off, which gives Eq. 32-34 exactly).
"""

from __future__ import annotations

import numpy as np

from estimator.rotation import log_vec, right_jacobian_inv
from estimator.state import IDX, NavState
from estimator.state_helper import MeasurementModel, StateHelper
from measurements import UpdateRecord, so3


def predict_relative(x: NavState) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 31 at the estimate: (dR = R_nl^T R_nb, dp = R_nl^T (p_nb - p_nl)) from the clone to the current pose."""
    return x.R_nl.T.dot(x.R_nb), x.R_nl.T.dot(x.p_nb - x.p_nl)  # ndarray.dot: @ with less per-call overhead


def predicted_measurement(x: NavState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What the VO should measure at the estimate, (dR, (1 + s) dp) of Eq. 31, and H (6 x IDX.dim) of Eq. 32-34
    at zero rotation residual: the IMU-integral prior and its Jacobian (Eq. 34)."""
    dR, dp = predict_relative(x)
    return dR, _measured_translation(x, dp), _jacobian(x, dR, dp, np.zeros(3))


def _measured_translation(x: NavState, dp: np.ndarray) -> np.ndarray:
    """The translation the VO reports for a true ``dp``: (1 + s) dp (s = 0 without the VO-scale state)."""
    return (1.0 + x.s_vo) * dp


def _jacobian(x: NavState, dR: np.ndarray, dp: np.ndarray, r_theta: np.ndarray) -> np.ndarray:
    H = np.zeros((6, IDX.dim))
    k = 1.0 + x.s_vo
    H[0:3, IDX.p_nb] = k * x.R_nl.T
    H[0:3, IDX.p_nl] = -k * x.R_nl.T
    H[0:3, IDX.theta_nl] = k * so3.skew(dp)
    H[0:3, IDX.s_vo.start] = dp
    Jinv = right_jacobian_inv(-r_theta)
    H[3:6, IDX.theta_nb] = Jinv
    H[3:6, IDX.theta_nl] = (-Jinv).dot(dR.T)
    return H


def vo_relative_model(
    x: NavState, R_b0b1: np.ndarray, p_b0b1: np.ndarray, cov_b: np.ndarray, t_s: float, gate: float
) -> MeasurementModel:
    """Residual of Eq. 35 and H of Eq. 34 for a body-frame relative pose with covariance (trans, rot)."""
    dR, dp = predict_relative(x)
    r_theta = log_vec(dR.T.dot(R_b0b1))
    r = np.concatenate([p_b0b1 - _measured_translation(x, dp), r_theta])
    return MeasurementModel("vo", t_s, r, _jacobian(x, dR, dp, r_theta), cov_b, gate)


def update_vo_relative(
    helper: StateHelper,
    x: NavState,
    P: np.ndarray,
    R_b0b1: np.ndarray,
    p_b0b1: np.ndarray,
    cov_b: np.ndarray,
    t_s: float,
    gate: float,
) -> tuple[NavState, np.ndarray, UpdateRecord]:
    """Gated relative update; the caller re-clones afterwards (Sec. 4.3)."""
    return helper.update(x, P, vo_relative_model(x, R_b0b1, p_b0b1, cov_b, t_s, gate))
