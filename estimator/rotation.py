"""Rodrigues' formula on python floats: the hot loop's exp (``measurements.so3.exp`` everywhere else)."""

from __future__ import annotations

import math

import numpy as np


def exp_so3(wx: float, wy: float, wz: float) -> np.ndarray:
    """exp([w]x) for the rotation vector (wx, wy, wz), about 4x faster than ``so3.exp`` on small arrays."""
    th2 = wx * wx + wy * wy + wz * wz
    if th2 < 1e-12:
        a = 1.0 - th2 / 6.0
        b = 0.5 - th2 / 24.0
    else:
        th = math.sqrt(th2)
        a = math.sin(th) / th
        b = (1.0 - math.cos(th)) / th2
    bxy, bxz, byz = b * wx * wy, b * wx * wz, b * wy * wz
    return np.array(
        [
            [1.0 - b * (wy * wy + wz * wz), bxy - a * wz, bxz + a * wy],
            [bxy + a * wz, 1.0 - b * (wx * wx + wz * wz), byz - a * wx],
            [bxz - a * wy, byz + a * wx, 1.0 - b * (wx * wx + wy * wy)],
        ]
    )


def exp_vec(w: np.ndarray) -> np.ndarray:
    """exp([w]x) of a (3,) array."""
    return exp_so3(float(w[0]), float(w[1]), float(w[2]))
