"""Motion-only pose tracking with the IMU-integral constraint (paper Sec. 3.5, Eq. 8-14).

Levenberg-Marquardt on the Eq. 14 chart of the camera-from-map pose, vectorised over features.
Each feature contributes the three stereo reprojection rows of Eq. 12 (left u, v and right u; the right
row is dropped where the stereo match failed), whitened by the pixel noise (``camera.pixel_noise_cov``: three
independent rows of sigma_px, or the right row as the left's error plus the matcher's disparity sigma) and, where
the map point carries a covariance, by that covariance mapped into pixels (a deviation from Eq. 8 that lets
not-yet-converged long-range points constrain rotation without corrupting translation). A Huber kernel bounds
outliers.

The IMU prior (Sec. 3.5) always starts the optimiser and guides matching (the caller predicts the features
from it). By default it does not enter the estimate: the returned pose and its covariance are vision-only,
because the EKF that made the prior fuses the result, and a blended estimate would hand the EKF its own
prediction back as vision (counted twice, its velocity error becoming the map's scale). The paper's Eq. 8
blend, (1 - w)||I_imu - (R, t)||^2 whitened by the prior's covariance, is the ablation
``prior_in_estimate=True``; its covariance is then still the vision term's alone, as the paper reports it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from estimator.vo.camera import (
    StereoCamera,
    pixel_noise_cov,
    residual_jacobian_point,
    residual_jacobian_pose,
    residual_whitening,
)
from measurements import so3

_MIN_DEPTH_M = 0.1


@dataclass(frozen=True, slots=True)
class PosePrior:
    """Predicted camera-from-map pose (from the IMU integral) and its information over X = (dtheta, dt)."""

    R_cm: np.ndarray
    t_cm: np.ndarray
    info: np.ndarray  # (6, 6)


@dataclass(frozen=True, slots=True)
class TrackingResult:
    R_cm: np.ndarray
    t_cm: np.ndarray
    cov: np.ndarray  # (6, 6) over X = (dtheta, dt), from the visual information only (prior excluded)
    inliers: np.ndarray  # (N,) bool
    nis: np.ndarray  # (N,) whitened squared reprojection error at the solution
    variance_factor: float  # a-posteriori variance of unit weight used to scale cov
    iterations: int


@dataclass(frozen=True, slots=True)
class TrackingParams:
    sigma_px: float
    huber_k: float
    reprojection_weight: float  # the paper's w in Eq. 8 (used only with prior_in_estimate)
    max_iterations: int
    min_variance_factor: float
    prior_in_estimate: bool = False  # Eq. 8's blend (ablation); False: vision-only estimate
    sigma_d_px: float | None = None  # the matcher's disparity sigma (``pixel_noise_cov``); None: independent rows
    sigma_d_per_px: float = 0.0  # its growth with the disparity (``pixel_noise_cov``)


def apply_update(R: np.ndarray, t: np.ndarray, dX: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 14: R <- exp(dtheta) R, t <- exp(dtheta) t + dt."""
    dR = so3.exp(dX[:3])
    return dR @ R, dR @ t + dX[3:]


def prior_residual(R: np.ndarray, t: np.ndarray, prior: PosePrior) -> np.ndarray:
    """I_imu - (R, t) in the Eq. 14 chart: the X with (R, t) = exp-update(prior, X). Jacobian ~ I (Eq. 10)."""
    dR = R @ prior.R_cm.T
    return np.concatenate([so3.log(dR), t - dR @ prior.t_cm])


def whitening(
    cam: StereoCamera,
    P_c: np.ndarray,
    R_cm: np.ndarray,
    has_right: np.ndarray,
    sigma_px: float,
    cov_P_m: np.ndarray | None,
    sigma_d_px: float | None = None,
    sigma_d_per_px: float = 0.0,
) -> np.ndarray:
    """(N, 3, 3) L^-1 with L L^T = S_px + J_P cov_P J_P^T (S_px: ``pixel_noise_cov`` at each point's predicted
    disparity); rows of missing right matches zeroed."""
    P_c = P_c.copy()
    P_c[:, 2] = np.maximum(P_c[:, 2], _MIN_DEPTH_M)
    S_px = pixel_noise_cov(sigma_px, sigma_d_px)
    S = pixel_noise_cov(sigma_px, sigma_d_px, sigma_d_per_px, cam.fx_px * cam.baseline_m / P_c[:, 2])
    if cov_P_m is not None:
        J = residual_jacobian_point(cam, P_c, R_cm)
        S += J @ cov_P_m @ np.transpose(J, (0, 2, 1))
    return residual_whitening(S, has_right, float(np.linalg.eigvalsh(S_px)[0]))


def track_pose(
    cam: StereoCamera,
    P_m: np.ndarray,
    obs: np.ndarray,
    has_right: np.ndarray,
    R0: np.ndarray,
    t0: np.ndarray,
    params: TrackingParams,
    cov_P_m: np.ndarray | None = None,
    prior: PosePrior | None = None,
    weight_by_point_cov: bool = True,
) -> TrackingResult:
    """Minimise the reprojection error (Eq. 8 with w = 1; the full Eq. 8 with ``params.prior_in_estimate``)
    over the camera-from-map pose, starting from (R0, t0).

    ``P_m`` (N, 3) map points, ``obs`` (N, 3) measured (u_l, v_l, u_r), ``has_right`` (N,) whether u_r is
    valid, ``cov_P_m`` optional (N, 3, 3) point covariances in the map frame. With ``weight_by_point_cov``
    False the points are treated as exact in the optimisation (the static-baseline variant), and their
    covariance enters only the reported pose covariance, as the sandwich H^-1 (J^T S J) H^-1 of that
    unweighted estimator under the true residual covariance S.
    """
    if not params.prior_in_estimate:
        prior = None  # vision only: the prior has already given (R0, t0) and the matching
    w = params.reprojection_weight if prior is not None else 1.0
    dof = np.where(has_right, 3, 2)
    L_inv = whitening(
        cam,
        P_m @ R0.T + t0,
        R0,
        has_right,
        params.sigma_px,
        cov_P_m if weight_by_point_cov else None,
        params.sigma_d_px,
        params.sigma_d_per_px,
    )
    k = params.huber_k

    def evaluate(R: np.ndarray, t: np.ndarray) -> tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        P_c = P_m @ R.T + t
        front = P_c[:, 2] > _MIN_DEPTH_M
        P_c[~front, 2] = _MIN_DEPTH_M
        e = obs - cam.project(P_c)
        e[~has_right, 2] = 0.0
        r = np.einsum("nij,nj->ni", L_inv, e)
        s = np.linalg.norm(r, axis=1)
        rho = np.where(s <= k, s * s, 2.0 * k * s - k * k)
        weight = np.where(s <= k, 1.0, k / np.maximum(s, 1e-12)) * front
        cost = w * float(np.sum(rho * front) + 4.0 * k * k * np.sum(~front))
        if prior is not None:
            ep = prior_residual(R, t, prior)
            cost += (1.0 - w) * float(ep @ prior.info @ ep)
        return cost, r, weight, L_inv @ residual_jacobian_pose(cam, P_c), s * s * front + 1e6 * ~front

    R, t = R0, t0
    cost, r, weight, J, nis = evaluate(R, t)
    lam = 1e-4
    it = 0
    for it in range(1, params.max_iterations + 1):  # noqa: B007
        Jw = J * weight[:, None, None]
        H = w * np.einsum("nki,nkj->ij", Jw, J)
        g = w * np.einsum("nki,nk->i", Jw, r)
        if prior is not None:
            H += (1.0 - w) * prior.info
            g += (1.0 - w) * prior.info @ prior_residual(R, t, prior)
        improved = False
        while lam < 1e8:
            try:
                dX = np.linalg.solve(H + lam * np.diag(np.diag(H) + 1e-9), -g)
            except np.linalg.LinAlgError:
                lam *= 10.0
                continue
            R_new, t_new = apply_update(R, t, dX)
            new = evaluate(R_new, t_new)
            if new[0] < cost:
                R, t = so3.project(R_new), t_new
                cost, r, weight, J, nis = new
                lam = max(lam / 10.0, 1e-7)
                improved = True
                break
            lam *= 10.0
        if not improved or float(np.abs(dX).max()) < 1e-7:
            break
    gate = np.where(dof == 3, 7.815, 5.991)
    inliers = nis < gate
    J_in = J[inliers]
    H_vis = np.einsum("nki,nkj->ij", J_in, J_in)
    n_rows = int(dof[inliers].sum())
    factor = float(nis[inliers].sum()) / max(n_rows - 6, 1)
    factor = max(factor, params.min_variance_factor)
    if cov_P_m is None or weight_by_point_cov:
        return TrackingResult(R, t, _inv6(H_vis) * factor, inliers, nis, factor, it)
    # Sandwich of the Huber-IRLS estimate: (sum w J^T J)^-1 (sum w^2 J^T S J) (sum w J^T J)^-1, with S the
    # pixel noise at the configured sigma (the a-posteriori factor would count the point errors twice)
    # plus the point covariance mapped into the whitened residuals.
    P_c = P_m @ R.T + t
    P_c[:, 2] = np.maximum(P_c[:, 2], _MIN_DEPTH_M)
    JP = L_inv @ residual_jacobian_point(cam, P_c, R)
    S = max(1.0, params.min_variance_factor) * np.eye(3) + JP @ cov_P_m @ np.transpose(JP, (0, 2, 1))
    H_inv = _inv6(np.einsum("n,nki,nkj->ij", weight, J, J))
    M = np.einsum("n,nki,nkl,nlj->ij", weight**2, J, S, J)
    return TrackingResult(R, t, H_inv @ M @ H_inv, inliers, nis, factor, it)


def _inv6(H: np.ndarray) -> np.ndarray:
    """Inverse of a 6x6 information matrix; all-inf when singular (the caller reports tracking loss)."""
    try:
        return np.linalg.inv(H + 1e-12 * np.eye(6))
    except np.linalg.LinAlgError:
        return np.full((6, 6), np.inf)
