"""Conversions between RelativePose errors and the Eq. 14 tracking chart, checked by sampling."""

import numpy as np

from estimator.vo.pose_tracking import apply_update
from estimator.vo.relative import inv_T, make_T, prior_in_tracking_chart, relative_cov
from measurements import RelativePose, so3


def _assert_cov_matches(samples: np.ndarray, cov: np.ndarray) -> None:
    """Whitened by ``cov``, the samples' covariance is the identity (to 0.1: ~6 sampling sigmas at N=4000)."""
    white = np.linalg.solve(np.linalg.cholesky(cov), np.asarray(samples).T)
    np.testing.assert_allclose(np.cov(white), np.eye(6), atol=0.1)


def _random_T(rng: np.random.Generator) -> np.ndarray:
    return make_T(so3.exp(rng.normal(0, 0.5, 3)), rng.normal(0, 2, 3))


def test_prior_covariance_maps_to_tracking_chart() -> None:
    rng = np.random.default_rng(0)
    T_c0c1, T_c0m = _random_T(rng), _random_T(rng)
    L = rng.normal(0, 0.01, (6, 6))
    cov = L @ L.T + 1e-6 * np.eye(6)
    pp = prior_in_tracking_chart(RelativePose(0.0, 0.1, T_c0c1[:3, :3], T_c0c1[:3, 3], cov), T_c0m)
    X = []
    for dx in rng.multivariate_normal(np.zeros(6), cov, 4000):  # (dp, dtheta) of the RelativePose
        T = make_T(T_c0c1[:3, :3] @ so3.exp(dx[3:]), T_c0c1[:3, 3] + dx[:3])
        T_c1m = inv_T(T) @ T_c0m
        dR = T_c1m[:3, :3] @ pp.R_cm.T
        X.append(np.concatenate([so3.log(dR), T_c1m[:3, 3] - dR @ pp.t_cm]))
    _assert_cov_matches(np.array(X), np.linalg.inv(pp.info))


def test_relative_cov_from_two_tracking_covariances() -> None:
    rng = np.random.default_rng(1)
    T_c0m, T_c1m = _random_T(rng), _random_T(rng)
    L0, L1 = rng.normal(0, 0.01, (6, 6)), rng.normal(0, 0.01, (6, 6))
    S0, S1 = L0 @ L0.T, L1 @ L1.T
    T_c0c1 = T_c0m @ inv_T(T_c1m)
    errs = []
    X0 = rng.multivariate_normal(np.zeros(6), S0, 4000)
    X1 = rng.multivariate_normal(np.zeros(6), S1, 4000)
    for x0, x1 in zip(X0, X1, strict=True):
        R0, t0 = apply_update(T_c0m[:3, :3], T_c0m[:3, 3], x0)
        R1, t1 = apply_update(T_c1m[:3, :3], T_c1m[:3, 3], x1)
        T = make_T(R0, t0) @ inv_T(make_T(R1, t1))
        errs.append(np.concatenate([T[:3, 3] - T_c0c1[:3, 3], so3.log(T_c0c1[:3, :3].T @ T[:3, :3])]))
    _assert_cov_matches(np.array(errs), relative_cov(T_c0c1, S1, S0))
