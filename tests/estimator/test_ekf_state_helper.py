"""The covariance owner: cloning, gated Joseph-form update, reset; and the bench CLI runs."""

from __future__ import annotations

import numpy as np

from estimator import bench
from estimator.alignment import initial_state
from estimator.bench import matching_config
from estimator.state import IDX
from estimator.state_helper import MeasurementModel, StateHelper
from estimator.synthetic import SyntheticConfig

CFG = matching_config(SyntheticConfig())


def _propagated(n: int = 50):
    helper = StateHelper(CFG.imu, CFG.min_eigenvalue)
    x, P = initial_state(0.0, np.zeros(3), np.array([0.0, 0.0, -9.81]), np.zeros(3), 1.0, CFG.init)
    for _ in range(n):
        x, P = helper.propagate(x, P, np.array([0.01, 0.02, 0.3]), np.array([0.5, 0.0, -9.81]), 0.005)
    return helper, x, P


def test_propagation_keeps_clone_and_grows_current_pose() -> None:
    _, _, P0 = _propagated(0)
    _, x, P = _propagated(50)
    np.testing.assert_array_equal(P[IDX.clone, IDX.clone], P0[IDX.clone, IDX.clone])  # Eq. 27: clone is constant
    assert np.trace(P[IDX.p_nb, IDX.p_nb]) > np.trace(P0[IDX.p_nb, IDX.p_nb])
    assert abs(x.t_s - 0.25) < 1e-12
    np.testing.assert_allclose(P, P.T, atol=1e-15)


def test_clone_copies_pose_blocks() -> None:
    helper, x, P = _propagated()
    xc, Pc = helper.clone(x, P)
    np.testing.assert_array_equal(xc.p_nl, x.p_nb)
    np.testing.assert_array_equal(xc.R_nl, x.R_nb)
    assert xc.t_clone_s == x.t_s
    np.testing.assert_array_equal(Pc[IDX.clone, IDX.clone], P[np.ix_(IDX.pose, IDX.pose)])
    np.testing.assert_array_equal(Pc[IDX.clone, IDX.core], P[IDX.pose, IDX.core])


def test_update_joseph_form_and_gate() -> None:
    helper, x, P = _propagated()
    H = np.zeros((1, IDX.dim))
    H[0, 0] = 1.0
    ok = MeasurementModel("test", x.t_s, np.array([0.1]), H, np.array([[0.04]]), 3.84)
    x1, P1, rec = helper.update(x, P, ok)
    assert rec.accepted and rec.reason == "ok"
    s = P[0, 0] + 0.04
    assert np.isclose(rec.nis, 0.01 / s) and np.isclose(rec.innovation_cov[0, 0], s)
    assert np.isclose(P1[0, 0], P[0, 0] * 0.04 / s)  # scalar Kalman: P (1 - K)
    assert np.isclose(x1.p_nb[0], x.p_nb[0] + 0.1 * P[0, 0] / s)
    far = ok._replace(residual=np.array([100.0]))
    x2, P2, rec2 = helper.update(x, P, far)
    assert not rec2.accepted and rec2.reason == "chi2" and rec2.nis > rec2.gate
    assert x2 is x and P2 is P
    bad = ok._replace(residual=np.array([np.nan]))
    assert helper.update(x, P, bad)[2].reason == "nan"


def test_reset_decorrelates_directions() -> None:
    helper, x, P = _propagated()
    U = np.zeros((IDX.dim, 1))
    U[0, 0] = 1.0
    _, P1 = helper.reset(x, P, U, np.array([[0.25]]))
    assert P1[0, 0] == 0.25
    np.testing.assert_array_equal(P1[0, 1:], 0.0)
    np.testing.assert_allclose(P1[1:, 1:], P[1:, 1:], rtol=1e-12, atol=1e-15)


def test_bench_cli_runs(capsys) -> None:
    assert bench.main(["--duration", "6"]) == 0
    out = capsys.readouterr().out
    assert "per IMU sample" in out and "gps" in out
