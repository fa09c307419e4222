"""Rodrigues' formula and 3x3 products on python floats: the hot loop's rotation maths.

Matrices are row-major 9-tuples (``M[3 * i + j]``). On 3-vectors and 3x3 matrices numpy's per-call overhead
is several times the arithmetic, so the propagation step does its small products here (``measurements.so3``
everywhere else).
"""

from __future__ import annotations

import math

import numpy as np

from measurements import so3

Mat3 = tuple[float, float, float, float, float, float, float, float, float]
Vec3 = tuple[float, float, float]


def exp_rows(wx: float, wy: float, wz: float) -> Mat3:
    """exp([w]x) for the rotation vector (wx, wy, wz), row-major."""
    th2 = wx * wx + wy * wy + wz * wz
    if th2 < 1e-12:
        a = 1.0 - th2 / 6.0
        b = 0.5 - th2 / 24.0
    else:
        th = math.sqrt(th2)
        a = math.sin(th) / th
        b = (1.0 - math.cos(th)) / th2
    bxy, bxz, byz = b * wx * wy, b * wx * wz, b * wy * wz
    return (
        1.0 - b * (wy * wy + wz * wz),
        bxy - a * wz,
        bxz + a * wy,
        bxy + a * wz,
        1.0 - b * (wx * wx + wz * wz),
        byz - a * wx,
        bxz - a * wy,
        byz + a * wx,
        1.0 - b * (wx * wx + wy * wy),
    )


def exp_so3(wx: float, wy: float, wz: float) -> np.ndarray:
    """exp([w]x) as a (3, 3) array, about 4x faster than ``so3.exp`` on small arrays."""
    return np.array(exp_rows(wx, wy, wz)).reshape(3, 3)


def matmul(A: Mat3, B: Mat3) -> Mat3:
    """A B."""
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = A
    b0, b1, b2, b3, b4, b5, b6, b7, b8 = B
    return (
        a0 * b0 + a1 * b3 + a2 * b6,
        a0 * b1 + a1 * b4 + a2 * b7,
        a0 * b2 + a1 * b5 + a2 * b8,
        a3 * b0 + a4 * b3 + a5 * b6,
        a3 * b1 + a4 * b4 + a5 * b7,
        a3 * b2 + a4 * b5 + a5 * b8,
        a6 * b0 + a7 * b3 + a8 * b6,
        a6 * b1 + a7 * b4 + a8 * b7,
        a6 * b2 + a7 * b5 + a8 * b8,
    )


def matvec(A: Mat3, x: float, y: float, z: float) -> Vec3:
    """A (x, y, z)."""
    return (A[0] * x + A[1] * y + A[2] * z, A[3] * x + A[4] * y + A[5] * z, A[6] * x + A[7] * y + A[8] * z)


def matvec_t(A: Mat3, x: float, y: float, z: float) -> Vec3:
    """A^T (x, y, z)."""
    return (A[0] * x + A[3] * y + A[6] * z, A[1] * x + A[4] * y + A[7] * z, A[2] * x + A[5] * y + A[8] * z)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two (3,) arrays (``np.cross`` costs ~10 us on 3-vectors)."""
    ax, ay, az = a.tolist()
    bx, by, bz = b.tolist()
    return np.array((ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx))


def log_vec(R: np.ndarray) -> np.ndarray:
    """Rotation vector of R: ``so3.log`` on floats (it handles the rotations within 1e-5 rad of pi)."""
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = R.ravel().tolist()
    cos_t = min(1.0, max(-1.0, (r0 + r4 + r8 - 1.0) * 0.5))
    if cos_t < -1.0 + 1e-10:
        return so3.log(R)
    wx, wy, wz = r7 - r5, r2 - r6, r3 - r1
    if cos_t > 1.0 - 1e-10:
        c = 0.5
    else:
        theta = math.acos(cos_t)
        c = theta / (2.0 * math.sin(theta))
    return np.array((c * wx, c * wy, c * wz))


def right_jacobian_inv(phi: np.ndarray) -> np.ndarray:
    """J_r(phi)^-1 of SO(3) (``so3.right_jacobian_inv`` on floats): I + [phi]x / 2 + c [phi]x^2."""
    x, y, z = phi.tolist()
    th2 = x * x + y * y + z * z
    if th2 < 1e-12:
        c = 1.0 / 12.0
    else:
        th = math.sqrt(th2)
        c = 1.0 / th2 - (1.0 + math.cos(th)) / (2.0 * th * math.sin(th))
    hx, hy, hz = 0.5 * x, 0.5 * y, 0.5 * z
    cxy, cxz, cyz = c * (x * y), c * (x * z), c * (y * z)
    return np.array(
        (
            1.0 - c * (y * y + z * z),
            cxy - hz,
            cxz + hy,
            cxy + hz,
            1.0 - c * (x * x + z * z),
            cyz - hx,
            cxz - hy,
            cyz + hx,
            1.0 - c * (x * x + y * y),
        )
    ).reshape(3, 3)
