"""The GPS update's control (estimator/updates/gps_control.py: health, recovery policy, timeouts) apart from its
fusion (estimator/updates/gps_fusion.py: model, gated update, reset arithmetic), as PX4 EKF2's gps_control /
gps_fusion: fusion alone never resets; control resets only as its policy says."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np

from estimator.alignment import initial_state
from estimator.bench import matching_config
from estimator.config import GpsConfig
from estimator.state import GpsRecovery
from estimator.state_helper import StateHelper
from estimator.synthetic import SyntheticConfig
from estimator.updates import gps_fusion
from estimator.updates.gps_control import update_gps
from estimator.updates.gps_fusion import GpsObservation, fuse_gps

GATE = 13.28  # chi2(0.99, 4)


def _setup(last_accept_t_s: float, rejections: int = 0, armed: bool = False):
    cfg = matching_config(SyntheticConfig())
    helper = StateHelper(cfg.imu, cfg.min_eigenvalue)
    x, P = initial_state(0.0, np.zeros(3), np.array([0.0, 0.0, -9.8]), np.zeros(3), 1.0, cfg.init)
    return helper, x._replace(gps=GpsRecovery(rejections, last_accept_t_s, armed)), P


def _far_fix(t_s: float, trusted: bool = True) -> GpsObservation:
    return GpsObservation(t_s, np.array([80.0, -60.0, 0.0]), np.zeros(3), 0.5, 0.1, trusted)


def test_fusion_rejects_and_never_resets() -> None:
    helper, x, P = _setup(last_accept_t_s=0.0)
    x1, P1, rec = fuse_gps(helper, x, P, _far_fix(100.0), np.zeros(3), GATE)
    assert not rec.accepted and rec.reason == "chi2"
    assert x1 is x and P1 is P  # a rejected update leaves state and covariance as they were


def test_control_resets_after_the_streak_an_outage_began() -> None:
    cfg = GpsConfig(recovery_rejections=2, recovery_min_outage_s=5.0, t_bg_m=(0.0, 0.0, 0.0))
    obs = _far_fix(100.0)
    helper, x, P = _setup(last_accept_t_s=0.0)  # 100 s since the last accepted fix: an outage
    x1, _, rec = update_gps(helper, x, P, obs, cfg, GATE)
    assert rec.reason == "chi2" and x1.gps == GpsRecovery(1, 0.0, True)  # armed, counting
    x2, _, rec2 = update_gps(helper, x1, P, obs._replace(t_s=100.25), cfg, GATE)
    assert rec2.accepted and rec2.reason == "reset" and x2.gps == GpsRecovery(0, 100.25, False)
    np.testing.assert_allclose(x2.p_nb[:2], obs.p_ng[:2])


def test_control_only_rejects_a_jump_right_after_accepted_fixes_and_untrusted_fixes() -> None:
    cfg = GpsConfig(recovery_rejections=1, recovery_min_outage_s=5.0, recovery_lockout_s=30.0, t_bg_m=(0.0, 0.0, 0.0))
    helper, x, P = _setup(last_accept_t_s=99.0)  # a multipath jump, 1 s after an accepted fix
    x1, _, rec = update_gps(helper, x, P, _far_fix(100.0), cfg, GATE)
    assert rec.reason == "chi2" and not rec.accepted and x1.gps == GpsRecovery(1, 99.0, False)
    _, _, rec2 = update_gps(helper, x, P, _far_fix(130.0), cfg, GATE)  # rejected for the lock-out time
    assert rec2.reason == "reset"
    helper, x, P = _setup(last_accept_t_s=0.0)
    x3, _, rec3 = update_gps(helper, x, P, _far_fix(100.0, trusted=False), cfg, GATE)
    assert rec3.reason == "chi2" and x3 is x  # an untrusted fix counts towards nothing


def test_fusion_knows_no_policy() -> None:
    tree = ast.parse(Path(gps_fusion.__file__).read_text())
    names = {a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) for a in n.names}
    assert not names & {"GpsConfig", "GpsRecovery"}, sorted(names)
