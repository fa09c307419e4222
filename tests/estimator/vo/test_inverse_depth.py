"""Multi-view inverse-depth filter (Sec. 3.3, Eq. 3-6)."""

import numpy as np

from estimator.vo import inverse_depth as idf
from measurements import so3

P = idf.InverseDepthParams(fx_px=327.0, fy_px=327.0, baseline_m=0.41, sigma_d_px=1.0, sigma_u1_px=2.0)
FB = P.fx_px * P.baseline_m


def _geometry(n: int, depth_m: float, rng: np.random.Generator):
    P0 = np.column_stack([rng.uniform(-0.6, 0.6, n), rng.uniform(-0.1, 0.7, n), np.ones(n)])
    rho0 = 1.0 / (depth_m * rng.uniform(0.9, 1.1, n))
    return P0, rho0


def _motion(k: int):
    R_10 = so3.exp(np.array([0.002 * k, -0.003 * k, 0.001 * k]))
    t_10 = -np.array([0.6 * k, 0.1 * k, 1.0 * k])  # camera moves right and forward: points shift left, closer
    return R_10, t_10


def test_eq4_eq5_exact_without_noise() -> None:
    rng = np.random.default_rng(0)
    P0, rho0 = _geometry(50, 80.0, rng)
    R_10, t_10 = _motion(5)
    P1 = P0 / rho0[:, None] @ R_10.T + t_10
    R = np.broadcast_to(R_10, (50, 3, 3))
    t = np.broadcast_to(t_10, (50, 3))
    rho_s, _ = idf.stereo_observation(1.0 / P1[:, 2], P0, R, t, P)
    rho_x, _ = idf.pseudo_baseline_observation(P1[:, 0] / P1[:, 2], P0, R, t, 0, P.fx_px, 2.0)
    rho_y, _ = idf.pseudo_baseline_observation(P1[:, 1] / P1[:, 2], P0, R, t, 1, P.fy_px, 2.0)
    for rho in (rho_s, rho_x, rho_y):
        np.testing.assert_allclose(rho, rho0, rtol=1e-9)


def test_eq5_variance_matches_monte_carlo() -> None:
    rng = np.random.default_rng(1)
    P0 = np.tile([[0.3, 0.2, 1.0]], (20000, 1))
    rho0 = np.full(20000, 1 / 60.0)
    R_10, t_10 = _motion(8)
    P1 = P0 / rho0[:, None] @ R_10.T + t_10
    x1 = P1[:, 0] / P1[:, 2] + rng.normal(0, 2.0 / P.fx_px, 20000)
    rho, var = idf.pseudo_baseline_observation(
        x1, P0, np.broadcast_to(R_10, (20000, 3, 3)), np.broadcast_to(t_10, (20000, 3)), 0, P.fx_px, 2.0
    )
    assert abs(np.std(rho) / np.sqrt(np.median(var)) - 1.0) < 0.1


def test_filter_converges_at_200m_where_static_stereo_cannot() -> None:
    """200 m: true disparity 0.67 px. The static-stereo prior has sigma_rho / rho = 1.5 (even its sign is
    unknown) and 30 frames of static stereo alone still leave ~0.27; the filter reaches < 0.1 and the truth."""
    rng = np.random.default_rng(2)
    n = 200
    P0, rho_true = _geometry(n, 200.0, rng)
    d0 = rho_true * FB + rng.normal(0, 0.3, n)
    rho, var = idf.stereo_prior(d0, P, min_rho=1e-4)
    assert np.median(np.sqrt(var) / rho_true) > 1.0
    rho_stereo_only, var_stereo_only = rho.copy(), var.copy()
    for k in range(1, 31):
        R_10, t_10 = _motion(k)
        P1 = P0 / rho_true[:, None] @ R_10.T + t_10
        xy1 = P1[:, :2] / P1[:, 2:] + rng.normal(0, 0.3 / P.fx_px, (n, 2))
        d1 = FB / P1[:, 2] + rng.normal(0, 0.3, n)
        R = np.broadcast_to(R_10, (n, 3, 3))
        t = np.broadcast_to(t_10, (n, 3))
        rho, var, _ = idf.update(rho, var, P0, R, t, xy1, d1, P)
        rs, vs = idf.stereo_observation(d1 / FB, P0, R, t, P)
        rho_stereo_only, var_stereo_only, _ = idf.fuse(rho_stereo_only, var_stereo_only, rs, vs, np.inf)
    rel_sigma = np.sqrt(var) / rho
    assert np.median(rel_sigma) < 0.1
    assert np.median(np.sqrt(var_stereo_only) * 200.0) > 0.2
    assert np.median(np.abs(rho - rho_true) / rho_true) < 0.05
    assert np.mean(np.abs(rho - rho_true) < 3 * np.sqrt(var)) > 0.95


def test_chi2_gate_rejects_outlier() -> None:
    rho, var, ok = idf.fuse(np.array([0.01]), np.array([1e-6]), np.array([0.02]), np.array([1e-6]), 3.841)
    assert not ok[0] and rho[0] == 0.01 and var[0] == 1e-6
    rho, var, ok = idf.fuse(np.array([0.01]), np.array([1e-6]), np.array([0.0105]), np.array([1e-6]), 3.841)
    assert ok[0] and np.isclose(rho[0], 0.01025) and np.isclose(var[0], 5e-7)
