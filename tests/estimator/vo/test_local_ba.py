"""Structure-only local BA (Sec. 3.4, Eq. 7): multi-view left/right reprojection refines points."""

import numpy as np

from estimator.vo.camera import StereoCamera
from estimator.vo.local_ba import refine_points
from estimator.vo.relative import inv_T, make_T
from measurements import so3

CAM = StereoCamera(327.0, 327.0, 319.5, 239.5, 0.41)


def test_ba_reduces_point_error_and_reports_covariance() -> None:
    rng = np.random.default_rng(0)
    n, sigma = 200, 0.3
    P_true = np.column_stack([rng.uniform(-10, 10, n), rng.uniform(-5, 5, n), rng.uniform(15, 40, n)])
    poses = [make_T(so3.exp(rng.normal(0, 0.02, 3)), np.array([0.5 * k, 0.0, 1.0 * k])) for k in range(5)]
    idx, R_cm, t_cm, obs = [], [], [], []
    for T in poses:
        T_cm = inv_T(T)
        idx.append(np.arange(n))
        R_cm.append(np.broadcast_to(T_cm[:3, :3], (n, 3, 3)))
        t_cm.append(np.broadcast_to(T_cm[:3, 3], (n, 3)))
        obs.append(CAM.project(P_true @ T_cm[:3, :3].T + T_cm[:3, 3]) + rng.normal(0, sigma, (n, 3)))
    P0 = P_true + rng.normal(0, 1.0, (n, 3))
    P, cov, ok = refine_points(
        CAM, P0, np.concatenate(idx), np.concatenate(R_cm), np.concatenate(t_cm), np.concatenate(obs),
        np.ones(5 * n, bool), sigma, 10.0, 5,
    )  # fmt: skip
    assert ok.all()
    err = P - P_true
    assert np.sqrt((err**2).sum(1).mean()) < 0.3 * np.sqrt(((P0 - P_true) ** 2).sum(1).mean())
    nees = np.einsum("ni,ni->n", err, np.linalg.solve(cov, err[..., None])[..., 0])
    assert 2.4 < nees.mean() < 3.6
