"""Relative poses between frames: the camera -> body conjugation of Eq. 36 with its covariance."""

from __future__ import annotations

import numpy as np

from measurements.so3 import skew


def conjugate(
    R_xy: np.ndarray, t_xy: np.ndarray, R: np.ndarray, p: np.ndarray, cov: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Z' = X Z X^-1 (Eq. 36 with X = T_bc: camera -> body) and cov' = A cov A^T.

    ``cov`` is over (translation, rotation) with the rotation error right-multiplied. With R' = R_x R R_x^T,
    A = [[R_x, R' [t_x]x R_x], [0, R_x]].
    """
    R_new = R_xy.dot(R).dot(R_xy.T)  # ndarray.dot: the BLAS calls of @ with less per-call overhead
    p_new = R_xy.dot(p) + t_xy - R_new.dot(t_xy)
    A = np.zeros((6, 6))
    A[0:3, 0:3] = R_xy
    A[0:3, 3:6] = R_new.dot(skew(t_xy)).dot(R_xy)
    A[3:6, 3:6] = R_xy
    return R_new, p_new, A.dot(cov).dot(A.T)


def inverse(R_xy: np.ndarray, t_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """X^-1 of a rigid transform (R, t)."""
    return R_xy.T, -R_xy.T @ t_xy
