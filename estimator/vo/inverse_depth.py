"""Multi-view stereo inverse-depth filter for long-range candidates (paper Sec. 3.3, Eq. 3-6).

A candidate is anchored in a keyframe by its bearing P_0 = (x_0, y_0, 1) and inverse depth rho_0 with
the static-stereo prior N(rho_0, sigma_d^2 / (f_x B)^2). Each tracking frame, with motion
P_1 = R_10 P_0 / rho_0 + t_10 (Eq. 3), adds a static-stereo observation (Eq. 4) and pseudo-baseline
observations (Eq. 5); each one passing a chi-square test at 0.95 against the prior is multiplied in (Eq. 6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_CHI2_1DOF_95 = 3.841


@dataclass(frozen=True, slots=True)
class InverseDepthParams:
    fx_px: float
    fy_px: float
    baseline_m: float
    sigma_d_px: float  # paper: sigma_d^2 = 1
    sigma_u1_px: float  # paper: sigma_u1^2 = 4
    chi2_gate: float = _CHI2_1DOF_95


def stereo_prior(disparity_px: np.ndarray, p: InverseDepthParams, min_rho: float) -> tuple[np.ndarray, np.ndarray]:
    """Sec. 3.3 prior N(d / (f_x B), sigma_d^2 / (f_x B)^2); rho is floored at ``min_rho`` (1/m)."""
    fb = p.fx_px * p.baseline_m
    return np.maximum(disparity_px / fb, min_rho), np.full(disparity_px.shape, (p.sigma_d_px / fb) ** 2)


def stereo_observation(
    rho_1: np.ndarray, P_0: np.ndarray, R_10: np.ndarray, t_10: np.ndarray, p: InverseDepthParams
) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 4: the current frame's stereo inverse depth rho_1 mapped into the keyframe.

    From the last row of Eq. 3, 1/rho_1 = R_10(3) P_0 / rho_0 + t_z, so
    rho_0^s = R_10(3) P_0 rho_1 / (1 - t_z rho_1). (The printed Eq. 4 mean, (1/rho_1 - t_z)/(R_10(3) P_0),
    is the depth 1/rho_0^s; its printed variance is the one implemented.)
    Returns (rho_0^s, variance), NaN where the mapping is degenerate. Shapes: (N,), (N,3), (N,3,3), (N,3).
    """
    a = np.einsum("ni,ni->n", R_10[:, 2, :], P_0)
    den = 1.0 - t_10[:, 2] * rho_1
    ok = (den > 0.1) & (a > 1e-3)
    rho_0 = np.where(ok, a * rho_1 / np.where(ok, den, 1.0), np.nan)
    # (rho_0 / rho_1)^4 (1 / (R(3) P_0 f_x B))^2 sigma_d^2, with rho_0 / rho_1 = a / den (finite at rho_1 = 0)
    ratio = a / np.where(ok, den, 1.0)
    var = np.where(ok, ratio**4 * (p.sigma_d_px / (a * p.fx_px * p.baseline_m)) ** 2, np.nan)
    return rho_0, var


def pseudo_baseline_observation(
    x_1: np.ndarray, P_0: np.ndarray, R_10: np.ndarray, t_10: np.ndarray, row: int, f_px: float, sigma_u1_px: float
) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 5: inverse depth triangulated by the keyframe-to-frame motion from image row ``row`` of Eq. 3.

    ``row`` 0 uses x_1 (the printed Eq. 5); row 1 is its analogue with y_1, which matters for the forward
    and downward motion of a pitched camera. ``x_1`` (N,) is the normalised coordinate in the tracking frame.
    rho_0^e = (R(r) P_0 - R(3) P_0 x_1) / (t_z x_1 - t_r),
    sigma^2 = ((R(3) P_0 t_r - R(r) P_0 t_z) / ((t_z x_1 - t_r)^2 f))^2 sigma_u1^2.
    """
    a_r = np.einsum("ni,ni->n", R_10[:, row, :], P_0)
    a_3 = np.einsum("ni,ni->n", R_10[:, 2, :], P_0)
    t_r, t_z = t_10[:, row], t_10[:, 2]
    den = t_z * x_1 - t_r
    ok = np.abs(den) > 1e-9
    den = np.where(ok, den, 1.0)
    rho = np.where(ok, (a_r - a_3 * x_1) / den, np.nan)
    var = np.where(ok, ((a_3 * t_r - a_r * t_z) / (den**2 * f_px)) ** 2 * sigma_u1_px**2, np.nan)
    return rho, var


def fuse(
    rho: np.ndarray, var: np.ndarray, rho_obs: np.ndarray, var_obs: np.ndarray, chi2_gate: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. 6 for one observation: chi-square test against the prior, then the product of Gaussians.

    Returns (rho, var, accepted); rejected or NaN observations leave the prior unchanged.
    """
    innov = rho_obs - rho
    ok = np.isfinite(innov) & np.isfinite(var_obs) & (var_obs > 0)
    ok &= np.where(ok, innov**2 / np.where(ok, var + var_obs, 1.0), np.inf) < chi2_gate
    var_obs_safe = np.where(ok, var_obs, 1.0)
    var_new = np.where(ok, var * var_obs_safe / (var + var_obs_safe), var)
    rho_new = np.where(ok, var_new * (rho / var + np.where(ok, rho_obs, 0.0) / var_obs_safe), rho)
    return rho_new, var_new, ok


def update(
    rho: np.ndarray,
    var: np.ndarray,
    P_0: np.ndarray,
    R_10: np.ndarray,
    t_10: np.ndarray,
    xy_1: np.ndarray,
    disparity_1_px: np.ndarray,
    p: InverseDepthParams,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One tracking frame of Eq. 4-6 for N candidates; NaN disparity means no stereo match this frame.

    ``xy_1`` (N, 2) normalised coordinates in the tracking frame. Returns (rho, var, n_accepted (N,)).
    """
    n_acc = np.zeros(rho.shape, dtype=int)
    rho_1 = disparity_1_px / (p.fx_px * p.baseline_m)
    observations = [
        stereo_observation(rho_1, P_0, R_10, t_10, p),
        pseudo_baseline_observation(xy_1[:, 0], P_0, R_10, t_10, 0, p.fx_px, p.sigma_u1_px),
        pseudo_baseline_observation(xy_1[:, 1], P_0, R_10, t_10, 1, p.fy_px, p.sigma_u1_px),
    ]
    for rho_obs, var_obs in observations:
        rho, var, ok = fuse(rho, var, rho_obs, var_obs, p.chi2_gate)
        n_acc += ok
    return rho, var, n_acc


def ray_cov(P_0: np.ndarray, rho: np.ndarray, var: np.ndarray, R_mk: np.ndarray, lateral_var: np.ndarray) -> np.ndarray:
    """(N, 3, 3) map-frame covariance of a point on an anchor ray (a candidate, or a static-stereo point).

    var(rho) along the ray plus ``lateral_var`` (m^2) across it; P_k = P_0 / rho, so dP_k/drho = -P_0 / rho^2.
    With the static-stereo prior this is Eq. 1: sigma_z = z^2 sigma_d / (f_x B).
    """
    d = P_0 / rho[:, None] ** 2
    cov_k = np.einsum("ni,nj->nij", d, d) * var[:, None, None]
    cov_k[:, 0, 0] += lateral_var
    cov_k[:, 1, 1] += lateral_var
    return R_mk @ cov_k @ np.transpose(R_mk, (0, 2, 1))
