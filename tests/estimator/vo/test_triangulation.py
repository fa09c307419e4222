"""Static-stereo depth (Eq. 1) and four-ray multi-view triangulation (Sec. 3.2) on synthetic 3D points."""

import numpy as np

from estimator.vo.camera import StereoCamera
from estimator.vo.local_ba import refine_points
from estimator.vo.relative import inv_T, make_T
from estimator.vo.triangulation import stereo_depth_sigma, triangulate_keyframe_pair
from measurements import so3

CAM = StereoCamera(327.0, 327.0, 319.5, 239.5, 0.41)


def test_static_stereo_depth_sigma_matches_eq1() -> None:
    rng = np.random.default_rng(0)
    z_true, sigma_d = 20.0, 0.2
    d_true = CAM.fx_px * CAM.baseline_m / z_true
    d = d_true + rng.normal(0, sigma_d, 20000)
    z = CAM.triangulate_disparity(np.tile([319.5, 239.5], (len(d), 1)), d)[:, 2]
    expected = stereo_depth_sigma(CAM, np.array([z_true]), sigma_d)[0]
    assert abs(np.std(z) / expected - 1.0) < 0.05
    assert abs(np.mean(z) - z_true) < 3 * expected / np.sqrt(len(d)) + 0.02 * z_true  # second-order bias


def _two_keyframes(depth_m: float, n: int, rng: np.random.Generator):
    T_mk0 = np.eye(4)
    T_mk1 = make_T(so3.exp(np.array([0.0, 0.05, 0.0])), np.array([15.0, 2.0, 10.0]))
    P_m = np.column_stack([rng.uniform(-60, 60, n), rng.uniform(-40, 40, n), rng.uniform(0.8, 1.2, n) * depth_m])
    obs = [CAM.project(P_m @ inv_T(T)[:3, :3].T + inv_T(T)[:3, 3]) for T in (T_mk0, T_mk1)]
    return T_mk0, T_mk1, P_m, obs


def test_four_ray_triangulation_long_range_within_expected_sigma() -> None:
    """At 200 m (disparity ~0.67 px) the pseudo-baseline recovers depth to the accuracy its covariance states."""
    rng = np.random.default_rng(1)
    sigma_px = 0.3
    T0, T1, P_true, (o0, o1) = _two_keyframes(200.0, 300, rng)
    o0 = o0 + rng.normal(0, sigma_px, o0.shape)
    o1 = o1 + rng.normal(0, sigma_px, o1.shape)
    P, ok = triangulate_keyframe_pair(CAM, T0, o0, T1, o1, max_epipolar_px=3.0, min_parallax_rad=np.deg2rad(1.0))
    assert ok.mean() > 0.95
    n = len(P)
    T_c = [inv_T(T) for T in (T0, T1)]
    R_cm = np.concatenate([np.broadcast_to(T[:3, :3], (n, 3, 3)) for T in T_c])
    t_cm = np.concatenate([np.broadcast_to(T[:3, 3], (n, 3)) for T in T_c])
    P_ref, cov, good = refine_points(
        CAM, P, np.tile(np.arange(n), 2), R_cm, t_cm, np.concatenate([o0, o1]), np.ones(2 * n, bool), sigma_px, 10.0, 3
    )
    sel = ok & good
    err = P_ref[sel] - P_true[sel]
    nees = np.einsum("ni,ni->n", err, np.linalg.solve(cov[sel], err[..., None])[..., 0])
    assert 2.2 < nees.mean() < 4.0  # chi-square(3)
    depth_err = np.abs(err[:, 2])
    static_sigma = stereo_depth_sigma(CAM, P_true[sel, 2], sigma_px)
    assert np.median(depth_err / static_sigma) < 0.1  # far better than static stereo (Eq. 1)
    assert np.median(depth_err / P_true[sel, 2]) < 0.02


def test_epipolar_checks_reject_wrong_matches() -> None:
    rng = np.random.default_rng(2)
    T0, T1, _, (o0, o1) = _two_keyframes(100.0, 100, rng)
    o1 = o1.copy()
    o1[:50, 1] += 8.0  # wrong match: 8 px off the epipolar line (left and right)
    _, ok = triangulate_keyframe_pair(CAM, T0, o0, T1, o1, max_epipolar_px=2.0, min_parallax_rad=0.0)
    assert not ok[:50].any()
    assert ok[50:].all()
