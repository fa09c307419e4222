from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from measurements import so3

vec = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3).map(np.array)


@settings(max_examples=60, deadline=None)
@given(vec)
def test_exp_log_round_trip(phi: np.ndarray) -> None:
    if np.linalg.norm(phi) > np.pi - 1e-3:
        phi = phi / np.linalg.norm(phi) * (np.pi - 1e-3)
    R = so3.exp(phi)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.allclose(so3.log(R), phi, atol=1e-9)


def test_log_near_pi() -> None:
    axis = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
    R = so3.exp(axis * (np.pi - 1e-9))
    assert np.allclose(so3.exp(so3.log(R)), R, atol=1e-6)


@settings(max_examples=30, deadline=None)
@given(vec, vec)
def test_right_jacobian_numerically(phi: np.ndarray, d: np.ndarray) -> None:
    """exp(phi + eps d) ~= exp(phi) exp(J_r(phi) eps d); and J_r^-1 inverts J_r."""
    if np.linalg.norm(phi) > 2.5:
        phi = phi / np.linalg.norm(phi) * 2.5
    eps = 1e-6
    lhs = so3.log(so3.exp(phi).T @ so3.exp(phi + eps * d)) / eps
    assert np.allclose(lhs, so3.right_jacobian(phi) @ d, atol=1e-5)
    assert np.allclose(so3.right_jacobian_inv(phi) @ so3.right_jacobian(phi), np.eye(3), atol=1e-9)


def test_quaternion_round_trip_batch() -> None:
    rng = np.random.default_rng(0)
    Rs = np.array([so3.exp(rng.normal(size=3)) for _ in range(50)])
    q = so3.quat_xyzw_from_R(Rs)
    assert q.shape == (50, 4) and np.all(q[:, 3] >= 0)
    assert np.allclose(so3.R_from_quat_xyzw(q), Rs, atol=1e-12)
    # Hamilton convention: 90 deg about z maps x to y.
    qz = np.array([0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)])
    assert np.allclose(so3.R_from_quat_xyzw(qz) @ [1, 0, 0], [0, 1, 0])


def test_euler_round_trip_and_frames() -> None:
    R = so3.R_from_euler_zyx(0.1, -0.2, 2.0)
    assert np.allclose(so3.euler_zyx_from_R(R), (0.1, -0.2, 2.0))
    assert np.allclose(so3.R_NED_ENU @ [1.0, 2.0, 3.0], [2.0, 1.0, -3.0])
    assert np.isclose(np.linalg.det(so3.R_NED_ENU), 1.0) and np.isclose(np.linalg.det(so3.R_FRD_FLU), 1.0)
