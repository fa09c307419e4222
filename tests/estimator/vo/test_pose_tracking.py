"""Motion-only LM (Eq. 8-14) on synthetic 3D points: accuracy, robustness, prior weight, honest covariance."""

import dataclasses

import numpy as np

from estimator.vo.camera import StereoCamera
from estimator.vo.pose_tracking import PosePrior, TrackingParams, apply_update, prior_residual, track_pose
from measurements import so3

CAM = StereoCamera(327.0, 327.0, 319.5, 239.5, 0.41)
PARAMS = TrackingParams(sigma_px=0.5, huber_k=2.45, reprojection_weight=0.5, max_iterations=15, min_variance_factor=0.0)


def _scene(rng: np.random.Generator, n: int = 150, z_max: float = 40.0):
    R = so3.exp(rng.normal(0, 0.2, 3))
    t = rng.normal(0, 1.0, 3)
    P_c = np.column_stack([rng.uniform(-10, 10, n), rng.uniform(-7, 7, n), rng.uniform(5, z_max, n)])
    P_m = (P_c - t) @ R
    return R, t, P_m, CAM.project(P_c)


def test_recovers_pose_from_perturbed_start_with_outliers() -> None:
    rng = np.random.default_rng(0)
    R, t, P_m, obs = _scene(rng)
    obs = obs + rng.normal(0, 0.5, obs.shape)
    obs[:15] += rng.uniform(20, 40, (15, 3))  # 10 % gross outliers
    R0, t0 = apply_update(R, t, np.array([0.03, -0.02, 0.02, 0.3, -0.2, 0.25]))
    res = track_pose(CAM, P_m, obs, np.ones(len(obs), bool), R0, t0, PARAMS)
    assert np.linalg.norm(so3.log(res.R_cm @ R.T)) < 2e-3
    assert np.linalg.norm(res.t_cm - t) < 0.05
    assert not res.inliers[:15].any()
    assert res.inliers[15:].mean() > 0.95


def test_prior_weight_pulls_towards_prior_only_in_the_eq8_ablation() -> None:
    """With ``prior_in_estimate`` (the paper's Eq. 8 blend) the prior pulls the answer; by default the answer is
    the vision-only one, bit for bit, whatever the prior says."""
    rng = np.random.default_rng(1)
    R, t, P_m, obs = _scene(rng, n=30)
    obs = obs + rng.normal(0, 0.5, obs.shape)
    R_p, t_p = apply_update(R, t, np.array([0.0, 0.0, 0.0, 0.5, 0.0, 0.0]))
    prior = PosePrior(R_p, t_p, np.eye(6) * 1e4)
    blend = dataclasses.replace(PARAMS, prior_in_estimate=True)
    far = track_pose(CAM, P_m, obs, np.ones(len(obs), bool), R, t, blend, prior=None)
    near = track_pose(CAM, P_m, obs, np.ones(len(obs), bool), R, t, blend, prior=prior)
    assert np.linalg.norm(prior_residual(near.R_cm, near.t_cm, prior)) < np.linalg.norm(
        prior_residual(far.R_cm, far.t_cm, prior)
    )
    vision = track_pose(CAM, P_m, obs, np.ones(len(obs), bool), R, t, PARAMS, prior=prior)
    assert vision.t_cm.tobytes() == far.t_cm.tobytes() and vision.cov.tobytes() == far.cov.tobytes()


def test_covariance_is_consistent_monte_carlo() -> None:
    """NEES of the solution over 60 noise draws has the chi-square(6) mean (6) within its spread."""
    rng = np.random.default_rng(2)
    R, t, P_m, clean = _scene(rng, n=60)
    nees = []
    for _ in range(60):
        obs = clean + rng.normal(0, 0.5, clean.shape)
        res = track_pose(CAM, P_m, obs, np.ones(len(obs), bool), R, t, PARAMS)
        e = np.concatenate([so3.log(res.R_cm @ R.T), res.t_cm - res.R_cm @ R.T @ t])
        nees.append(e @ np.linalg.solve(res.cov, e))
    assert 4.5 < np.mean(nees) < 7.5


def test_missing_right_rows_are_ignored() -> None:
    rng = np.random.default_rng(3)
    R, t, P_m, obs = _scene(rng)
    has_right = rng.random(len(obs)) > 0.5
    obs = obs.copy()
    obs[~has_right, 2] = 1e4  # garbage where no right match exists
    res = track_pose(CAM, P_m, obs, has_right, R, t + 0.1, PARAMS)
    assert np.linalg.norm(res.t_cm - t) < 1e-6


def test_point_uncertainty_enters_covariance_both_ways() -> None:
    """Map points with depth errors (Eq. 1): weighting by their covariance, or the sandwich covariance of the
    unweighted estimator, both give NEES near chi-square(6); ignoring the point covariance is far overconfident."""
    rng = np.random.default_rng(4)
    R, t, P_m, _ = _scene(rng, n=80, z_max=60.0)
    P_c = P_m @ R.T + t
    ray = P_c - np.array([4.0, 0.0, -8.0])  # triangulated from an earlier keyframe behind and to the side
    sigma_z = ray[:, 2] ** 2 * 0.25 / (CAM.fx_px * CAM.baseline_m)
    f = ray / ray[:, 2:]
    cov_c = np.einsum("ni,nj->nij", f, f) * sigma_z[:, None, None] ** 2
    cov_m = R.T @ cov_c @ R
    nees = {"weighted": [], "sandwich": [], "ignored": []}
    for _ in range(40):
        P_noisy = P_m + np.einsum(
            "nij,nj->ni", np.linalg.cholesky(cov_m + 1e-12 * np.eye(3)), rng.normal(size=P_m.shape)
        )
        obs = CAM.project(P_c) + rng.normal(0, PARAMS.sigma_px, P_c.shape)
        for name, cov, weighted in (("weighted", cov_m, True), ("sandwich", cov_m, False), ("ignored", None, True)):
            res = track_pose(CAM, P_noisy, obs, np.ones(len(obs), bool), R, t, PARAMS, cov, None, weighted)
            e = np.concatenate([so3.log(res.R_cm @ R.T), res.t_cm - res.R_cm @ R.T @ t])
            nees[name].append(e @ np.linalg.solve(res.cov, e))
    assert 3.5 < np.mean(nees["weighted"]) < 12.0  # linearised point covariance: slightly optimistic
    assert 3.0 < np.mean(nees["sandwich"]) < 12.0
    assert np.mean(nees["ignored"]) > 2 * np.mean(nees["sandwich"])


def test_disparity_rows_hold_the_scale_of_a_map_that_has_lost_it() -> None:
    """Far points (about 1 px of disparity, as at 130 m) with a 10 % depth sigma, tracked once against the true map
    and once against a map whose scale has walked 4 % short (same pixels): the share of the map's scale error that
    comes out in the translation. With independent rows the translation follows the map (about 70 %); with the
    right row modelled as u_l's error plus the matcher's 0.05 px disparity sigma the disparities hold it (about 20 %).
    """
    rng = np.random.default_rng(3)
    n = 300
    P_c = np.column_stack([rng.uniform(-80, 80, n), rng.uniform(-60, 60, n), rng.uniform(110, 150, n)])
    t = np.array([1.4, 0.0, 0.0])  # camera-from-map; the map frame is the previous camera's
    P_m = P_c - t
    obs = CAM.project(P_c)
    obs[:, :2] += rng.normal(0, 0.2, (n, 2))
    obs[:, 2] = obs[:, 0] - (CAM.fx_px * CAM.baseline_m / P_c[:, 2] + rng.normal(0, 0.05, n))
    params = dataclasses.replace(PARAMS, sigma_px=0.2, huber_k=10.0)

    def t_x(scale: float, sigma_d_px: float | None) -> float:
        P = scale * P_m
        ray = P / np.linalg.norm(P, axis=1)[:, None]
        cov = (0.1 * np.linalg.norm(P, axis=1))[:, None, None] ** 2 * ray[:, :, None] * ray[:, None, :]
        p = dataclasses.replace(params, sigma_d_px=sigma_d_px)
        return float(track_pose(CAM, P, obs, np.ones(n, bool), np.eye(3), 0.9 * t, p, cov + 1e-4 * np.eye(3)).t_cm[0])

    share = {sd: (t_x(1.0, sd) - t_x(0.96, sd)) / t_x(1.0, sd) / 0.04 for sd in (None, 0.05)}
    assert share[None] > 0.5
    assert share[0.05] < 0.4 * share[None]
