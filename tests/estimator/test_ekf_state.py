"""The state's named layouts and safe defaults (estimator/state.py, estimator/propagation.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from estimator.propagation import W_IDX, ErrorJacobians
from estimator.state import IDX, NavPose, NavState, retract


def _state() -> NavState:
    z = np.zeros(3)
    return NavState(0.0, z, np.eye(3), z, z, z, z, np.eye(3), 0.0, z)


def test_the_gps_error_default_is_shared_but_read_only() -> None:
    a, b = _state(), _state()
    assert a.b_gps_m is b.b_gps_m  # a NamedTuple default is one object ...
    with pytest.raises(ValueError, match="read-only"):
        a.b_gps_m += 1.0  # ... so changing it in place is an error, not a change of every state
    np.testing.assert_array_equal(b.b_gps_m, np.zeros(2))
    dx = np.zeros(IDX.dim)
    dx[IDX.b_gps] = (0.5, -0.25)
    moved = retract(a, dx)
    np.testing.assert_array_equal(moved.b_gps_m, [0.5, -0.25])
    assert moved.b_gps_m.flags.writeable and not a.b_gps_m.flags.writeable


def test_the_vo_chain_pose_is_named() -> None:
    pose = NavPose(np.ones(3), np.eye(3))
    x = _state()._replace(T_vo=pose)
    p_nb, R_nb = x.T_vo  # unpacks as the (p, R) pair it replaced
    assert p_nb is pose.p_nb and R_nb is pose.R_nb and x.T_vo.R_nb is pose.R_nb


def test_the_noise_index_tiles_the_columns_of_L() -> None:
    names = ("n_g", "n_a", "r_g", "r_a", "baro", "gps", "vo_scale")
    cols = np.concatenate([np.arange(getattr(W_IDX, n).start, getattr(W_IDX, n).stop) for n in names])
    np.testing.assert_array_equal(cols, np.arange(W_IDX.dim))
    sg, sa, sbg, sba, sbaro, sgps, tau, svo, dt = 1e-3, 1e-2, 1e-4, 1e-3, 0.05, 0.7, 30.0, 2e-3, 0.01
    jac = ErrorJacobians(sg, sa, sbg, sba, sbaro, sgps, tau, svo)
    jac.fill(np.eye(3), np.zeros(3), np.zeros(3), np.eye(3), dt, np.array([0.0, 0.0, 9.81]))
    assert jac.L.shape == (IDX.dim, W_IDX.dim)
    r = math.sqrt(dt)
    for slot, noise, value in (
        (IDX.theta_nb, W_IDX.n_g, -sg * r),
        (IDX.v_b, W_IDX.n_a, -sa * r),
        (IDX.b_g, W_IDX.r_g, sbg * r),
        (IDX.b_a, W_IDX.r_a, sba * r),
        (IDX.b_baro, W_IDX.baro, sbaro * r),
        (IDX.b_gps, W_IDX.gps, sgps * math.sqrt(1.0 - math.exp(-2.0 * dt / tau))),
        (IDX.s_vo, W_IDX.vo_scale, svo * r),
    ):
        block = jac.L[slot, noise]
        np.testing.assert_allclose(block, value * np.eye(block.shape[0]), rtol=1e-12)
