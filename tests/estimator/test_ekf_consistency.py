"""Filter consistency on synthetic flights: Monte Carlo NEES (ideal VO), 3-sigma coverage with GPS,
and Remark 2 (a relative VO update lowers P below propagation but not below the previous step)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import chi2

from estimator.alignment import initial_state
from estimator.bench import matching_config
from estimator.config import EkfConfig
from estimator.pipeline import run_estimator
from estimator.state import IDX
from estimator.state_helper import StateHelper
from estimator.synthetic import SyntheticConfig, generate, position_error_n
from estimator.updates.vo_pseudo_absolute import update_vo_pseudo_absolute
from estimator.updates.vo_relative import update_vo_relative
from measurements import so3
from measurements.config import load, merge, to_dict

SEEDS = range(10)


def _run(sc: SyntheticConfig, config: EkfConfig | None = None):
    flight = generate(sc)
    result = run_estimator(flight.records, config or matching_config(sc))
    err = position_error_n(flight, result.track.t_s, result.track.p_nb_m, result.nav_origin)
    return result, err


def _config_with_drawn_heading_error(sc: SyntheticConfig, seed: int) -> EkfConfig:
    """Initial sigmas that match the synthetic flight's actual initial errors; heading error drawn from them."""
    base = matching_config(sc)
    sigma_yaw_deg = 2.0
    heading_error = float(np.random.default_rng(1000 + seed).normal(0.0, sigma_yaw_deg))
    init = {
        "heading_deg": base.init.heading_deg,
        "heading_error_deg": heading_error,
        "sigma_yaw_deg": sigma_yaw_deg,
        "sigma_roll_pitch_deg": float(np.degrees(sc.accel_bias_sigma_m_s2 / 9.81)),
        "sigma_ba_m_s2": sc.accel_bias_sigma_m_s2,
        "sigma_bg_rad_s": 3.0 * sc.gyroscope_noise_density,
        "sigma_v_m_s": 0.01,
    }
    return load(EkfConfig, merge(to_dict(base), {"init": init}))


def test_monte_carlo_nees_with_ideal_vo_is_inside_95_band() -> None:
    """IMU + ideal VO + barometer (no GPS after the initial fix): mean NEES over 10 seeds in the chi2 band."""
    nees_runs = []
    for seed in SEEDS:
        sc = SyntheticConfig(duration_s=15.0, seed=seed, gps_outage_s=(0.5, 1e9))  # one fix: the nav origin
        result, err = _run(sc, _config_with_drawn_heading_error(sc, seed))
        sample = slice(None, None, 20)  # 10 Hz
        P = result.track.P_p_nb_m2[sample]
        e = err[sample]
        nees_runs.append(np.einsum("ni,nij,nj->n", e, np.linalg.inv(P), e))
    n = min(len(r) for r in nees_runs)
    mc_nees = np.mean([r[:n] for r in nees_runs], axis=0)  # average over runs at each time
    m = len(nees_runs)
    lo, hi = chi2.ppf(0.025, 3 * m) / m, chi2.ppf(0.975, 3 * m) / m
    print(f"MC NEES {np.mean(mc_nees):.2f} in ({lo:.2f}, {hi:.2f})")
    assert lo < float(np.mean(mc_nees)) < hi, (float(np.mean(mc_nees)), lo, hi)
    assert np.mean((mc_nees > lo / 2) & (mc_nees < 2 * hi)) > 0.9


@pytest.mark.parametrize("baro_bias_state", [False, True])
def test_position_error_within_3_sigma_with_gps(baro_bias_state: bool) -> None:
    """IMU + GPS + baro + VO: each axis inside its 3-sigma band in at least 95% of samples (pooled seeds).

    The paper's filter (no baro bias state) treats the barometer reference, an average of the readings at
    rest, as exact; its error (sigma / sqrt(n), up to ~0.2 m) makes z overconfident on some seeds, so z is
    checked with the optional bias state, here a constant with that prior (no random walk).
    """
    inside = []
    for seed in SEEDS:
        sc = SyntheticConfig(duration_s=15.0, seed=seed)
        baro = {"bias_state": baro_bias_state, "bias_random_walk_m_sqrt_s": 0.0, "bias_sigma_m": 0.1}
        result, err = _run(sc, load(EkfConfig, merge(to_dict(matching_config(sc)), {"baro": baro})))
        sigma = np.sqrt(np.einsum("nii->ni", result.track.P_p_nb_m2))
        inside.append(np.abs(err) <= 3.0 * sigma)
    frac = np.concatenate(inside).mean(axis=0)
    print("within 3 sigma", frac)
    axes = slice(None) if baro_bias_state else slice(0, 2)
    assert np.all(frac[axes] >= 0.95), frac


def _vo_step(helper: StateHelper, x, P, n_steps: int, rng: np.random.Generator):
    gyro, accel = np.array([0.05, -0.02, 0.1]), np.array([0.3, 0.1, -9.81])
    for _ in range(n_steps):
        x, P = helper.propagate(x, P, gyro, accel, 0.005)
    R_rel = x.R_nl.T @ x.R_nb @ so3.exp(rng.normal(0, 1e-3, 3))
    p_rel = x.R_nl.T @ (x.p_nb - x.p_nl) + rng.normal(0, 0.01, 3)
    return x, P, R_rel, p_rel


@pytest.mark.parametrize("mode", ["relative", "pseudo_absolute"])
def test_remark2_vo_update_bounds(mode: str) -> None:
    """Relative mode keeps both Remark 2 properties; the pseudo-absolute mode breaks the second one."""
    sc = SyntheticConfig()
    cfg = matching_config(sc)
    helper = StateHelper(cfg.imu, cfg.min_eigenvalue)
    rng = np.random.default_rng(0)
    x, P = initial_state(0.0, np.zeros(3), np.array([0.0, 0.0, -9.81]), np.zeros(3), 1.0, cfg.init)
    cov = np.diag([0.01**2] * 3 + [1e-3**2] * 3)
    update = update_vo_relative if mode == "relative" else update_vo_pseudo_absolute
    broke_lower_bound = False
    for _ in range(30):
        P_prev = P.copy()  # P(k): right after the previous update and clone
        x, P, R_rel, p_rel = _vo_step(helper, x, P, 20, rng)
        P_prop = P.copy()  # P(k+1|k)
        x, P, rec = update(helper, x, P, R_rel, p_rel, cov, x.t_s, 1e9)
        assert rec.accepted
        pos = IDX.p_nb
        assert np.trace(P[pos, pos]) < np.trace(P_prop[pos, pos])  # property (1)
        grew = np.linalg.eigvalsh(P[pos, pos] - P_prev[pos, pos]).min() >= -1e-12
        if mode == "relative":
            assert grew  # property (2): above the previous step's covariance
        broke_lower_bound |= not grew
        x, P = helper.clone(x, P)
    if mode == "pseudo_absolute":
        assert broke_lower_bound
