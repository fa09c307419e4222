"""SO(3) and frame helpers shared by simulator, estimator, VO and evaluation (numpy only).

Rotation vectors use the exponential map exp([phi]x); the right Jacobian J_r satisfies
exp([phi + d]x) ~= exp([phi]x) exp([J_r(phi) d]x).
"""

from __future__ import annotations

import numpy as np

# World ENU -> nav NED: v_n = R_NED_ENU @ v_w (swap x/y, negate z).
R_NED_ENU = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
# Body FLU (MuJoCo body: x forward, y left, z up) -> body FRD (IMU): v_frd = R_FRD_FLU @ v_flu.
R_FRD_FLU = np.diag([1.0, -1.0, -1.0])

_EPS = 1e-8


def skew(v: np.ndarray) -> np.ndarray:
    """[v]x, so that skew(a) @ b = a x b."""
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def exp(phi: np.ndarray) -> np.ndarray:
    """Rodrigues: rotation vector -> rotation matrix."""
    theta2 = float(phi @ phi)
    K = skew(phi)
    if theta2 < _EPS * _EPS:
        return np.eye(3) + K + 0.5 * K @ K
    theta = np.sqrt(theta2)
    return np.eye(3) + (np.sin(theta) / theta) * K + ((1.0 - np.cos(theta)) / theta2) * K @ K


def log(R: np.ndarray) -> np.ndarray:
    """Rotation matrix -> rotation vector (robust near 0 and pi)."""
    cos_t = np.clip((np.trace(R) - 1.0) * 0.5, -1.0, 1.0)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if cos_t > 1.0 - 1e-10:
        return 0.5 * w
    theta = np.arccos(cos_t)
    if cos_t < -1.0 + 1e-10:
        # Near pi: axis from the symmetric part.
        B = 0.5 * (R + np.eye(3))
        axis = np.sqrt(np.clip(np.diag(B), 0.0, None))
        i = int(np.argmax(axis))
        axis = B[i] / axis[i]
        axis /= np.linalg.norm(axis)
        if w @ axis < 0:
            axis = -axis
        return theta * axis
    return theta / (2.0 * np.sin(theta)) * w


def right_jacobian(phi: np.ndarray) -> np.ndarray:
    """J_r(phi) of SO(3)."""
    theta2 = float(phi @ phi)
    K = skew(phi)
    if theta2 < 1e-12:
        return np.eye(3) - 0.5 * K + K @ K / 6.0
    theta = np.sqrt(theta2)
    return np.eye(3) - ((1.0 - np.cos(theta)) / theta2) * K + ((theta - np.sin(theta)) / (theta2 * theta)) * K @ K


def right_jacobian_inv(phi: np.ndarray) -> np.ndarray:
    """J_r(phi)^-1 of SO(3)."""
    theta2 = float(phi @ phi)
    K = skew(phi)
    if theta2 < 1e-12:
        return np.eye(3) + 0.5 * K + K @ K / 12.0
    theta = np.sqrt(theta2)
    coef = 1.0 / theta2 - (1.0 + np.cos(theta)) / (2.0 * theta * np.sin(theta))
    return np.eye(3) + 0.5 * K + coef * K @ K


def project(R: np.ndarray) -> np.ndarray:
    """Nearest rotation matrix (SVD), to remove numerical drift."""
    U, _, Vt = np.linalg.svd(R)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def quat_xyzw_from_R(R: np.ndarray) -> np.ndarray:
    """Hamilton quaternion (x, y, z, w), w >= 0, from one (3,3) or many (N,3,3) rotation matrices.

    Shepperd's method, vectorised: per row the largest of (trace, R00, R11, R22) picks the stable branch.
    """
    m = np.asarray(R, dtype=float).reshape(-1, 3, 3)
    tr = np.trace(m, axis1=1, axis2=2)
    k = np.argmax(np.stack([m[:, 0, 0], m[:, 1, 1], m[:, 2, 2], tr], axis=1), axis=1)
    d21, d02, d10 = m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]
    s01, s02, s12 = m[:, 0, 1] + m[:, 1, 0], m[:, 0, 2] + m[:, 2, 0], m[:, 1, 2] + m[:, 2, 1]
    diag = np.stack(
        [1.0 + m[:, 0, 0] - m[:, 1, 1] - m[:, 2, 2], 1.0 + m[:, 1, 1] - m[:, 0, 0] - m[:, 2, 2],
         1.0 + m[:, 2, 2] - m[:, 0, 0] - m[:, 1, 1], 1.0 + tr], axis=1
    )  # fmt: skip
    s = 2.0 * np.sqrt(np.clip(diag[np.arange(len(k)), k], 1e-300, None))
    cand = np.stack(
        [
            np.stack([0.25 * s, s01 / s, s02 / s, d21 / s], axis=1),
            np.stack([s01 / s, 0.25 * s, s12 / s, d02 / s], axis=1),
            np.stack([s02 / s, s12 / s, 0.25 * s, d10 / s], axis=1),
            np.stack([d21 / s, d02 / s, d10 / s, 0.25 * s], axis=1),
        ],
        axis=0,
    )
    q = cand[k, np.arange(len(k))]
    q[q[:, 3] < 0] *= -1.0
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q[0] if np.asarray(R).ndim == 2 else q


def R_from_quat_xyzw(q: np.ndarray) -> np.ndarray:
    """Rotation matrix (or (N,3,3) stack) from Hamilton quaternion(s) (x, y, z, w)."""
    qs = np.asarray(q, dtype=float).reshape(-1, 4)
    qs = qs / np.linalg.norm(qs, axis=1, keepdims=True)
    x, y, z, w = qs.T
    R = np.empty((qs.shape[0], 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - z * w)
    R[:, 0, 2] = 2 * (x * z + y * w)
    R[:, 1, 0] = 2 * (x * y + z * w)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - x * w)
    R[:, 2, 0] = 2 * (x * z - y * w)
    R[:, 2, 1] = 2 * (y * z + x * w)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R[0] if np.asarray(q).ndim == 1 else R


def euler_zyx_from_R(R: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) in rad of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    roll = float(np.arctan2(R[2, 1], R[2, 2]))
    pitch = float(-np.arcsin(np.clip(R[2, 0], -1.0, 1.0)))
    yaw = float(np.arctan2(R[1, 0], R[0, 0]))
    return roll, pitch, yaw


def R_from_euler_zyx(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )
