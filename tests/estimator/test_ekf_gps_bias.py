"""The optional GPS position-error state (beyond the paper; ``gps.bias_state``): Jacobians by central
differences through the retraction, the exact Gauss-Markov discretisation, P(0) about the first fix, the
white/correlated split of R, inertness when off, and Monte Carlo consistency on Gauss-Markov GPS errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi2
from test_ekf_jacobians import G_N, _numerical_jacobian, _state

from estimator.alignment import initial_state
from estimator.bench import matching_config
from estimator.config import EkfConfig, GpsConfig, InitConfig, load_ekf_config
from estimator.pipeline import run_estimator
from estimator.propagation import ErrorJacobians, integrate
from estimator.state import IDX, local, retract
from estimator.state_helper import StateHelper
from estimator.synthetic import SyntheticConfig, gauss_markov_at, generate, position_error_n
from estimator.updates.gps_control import gps_sigmas
from estimator.updates.gps_fusion import GpsObservation, gps_model, reset_to_gps
from measurements import GpsFix
from measurements.config import ConfigError, load, merge, to_dict

SIGMA_B, TAU_B = 1.4, 180.0
NE = slice(0, 2)


def _fix(h_acc_m: float, num_sats: int = 12) -> GpsFix:
    return GpsFix(0.0, 0.1, 40.0, -76.0, 100.0, np.zeros(3), h_acc_m, 2.0 * h_acc_m, num_sats, 0.1)


def test_gps_jacobian_eq40_with_error_state() -> None:
    """Eq. 40 plus H_b = I, with a non-zero error estimate: -dr/ddx by central differences through retract."""
    x = _state(11)._replace(b_gps_m=np.array([0.8, -1.1]))
    t_bg = np.array([0.3, -0.2, -0.5])
    obs = GpsObservation(0.0, np.array([1.0, 2.0, 3.0]), np.array([0.5, -0.5, 0.1]), 0.3, 0.1, True)
    m = gps_model(x, obs, t_bg, 1e9)
    num = -_numerical_jacobian(lambda d: gps_model(retract(x, d), obs, t_bg, 1e9).residual, IDX.dim)
    np.testing.assert_allclose(m.H, num, atol=1e-6)
    np.testing.assert_allclose(m.H[0:2, IDX.b_gps], np.eye(2))
    z_p = x.p_nb + x.R_nb @ t_bg
    np.testing.assert_allclose(m.residual[0:2], obs.p_ng[NE] - z_p[NE] - x.b_gps_m, atol=1e-12)


def test_gauss_markov_block_of_transition_and_noise() -> None:
    """J_b = exp(-dt/tau) I equals the numerical derivative of the nominal step; L_b L_b^T = sigma^2 (1 - phi^2)."""
    x = _state(12)._replace(b_gps_m=np.array([0.5, -0.3]))
    gyro, accel, dt = np.array([0.1, -0.2, 0.3]), np.array([0.2, 0.1, -9.7]), 0.01
    x1, E = integrate(x, gyro, accel, dt, G_N, gps_tau_s=TAU_B)
    jac = ErrorJacobians(1e-3, 1e-2, 1e-4, 1e-3, 0.0, SIGMA_B, TAU_B)
    jac.fill(x.R_nb, x.v_b, x1.omega_b, E, dt, G_N)
    num = _numerical_jacobian(
        lambda d: local(x1, integrate(retract(x, d), gyro, accel, dt, G_N, None, TAU_B)[0]), IDX.dim
    )
    phi = math.exp(-dt / TAU_B)
    np.testing.assert_allclose(num[IDX.b_gps, IDX.b_gps], phi * np.eye(2), atol=1e-8)
    np.testing.assert_allclose(jac.J[IDX.b_gps, IDX.b_gps], phi * np.eye(2), rtol=1e-15)
    np.testing.assert_allclose(num[IDX.b_gps][:, np.r_[0 : IDX.b_gps.start]], 0.0, atol=1e-8)
    np.testing.assert_allclose(x1.b_gps_m, phi * x.b_gps_m, rtol=1e-15)
    LLt = jac.L @ jac.L.T
    np.testing.assert_allclose(LLt[IDX.b_gps, IDX.b_gps], SIGMA_B**2 * (1 - phi * phi) * np.eye(2), rtol=1e-12)
    assert np.abs(LLt[IDX.b_gps, : IDX.b_gps.start]).max() == 0.0


def test_stationary_variance_kept_and_decorrelation_over_tau() -> None:
    """From its stationary start, P_bb stays sigma^2 over many steps; its correlation with p decays as exp(-t/tau)."""
    cfg = matching_config(SyntheticConfig())
    helper = StateHelper(cfg.imu, cfg.min_eigenvalue, 0.0, SIGMA_B, TAU_B)
    x, P = initial_state(0.0, np.zeros(3), np.array([0.0, 0.0, -9.80665]), np.zeros(3), 1.5, cfg.init, 0.0, SIGMA_B)
    c0 = P[IDX.p_nb.start, IDX.b_gps.start]
    for _ in range(1000):  # 10 s at rest
        x, P = helper.propagate(x, P, np.zeros(3), np.array([0.0, 0.0, -9.80665]), 0.01)
    np.testing.assert_allclose(P[IDX.b_gps, IDX.b_gps], SIGMA_B**2 * np.eye(2), rtol=1e-9)
    assert P[IDX.p_nb.start, IDX.b_gps.start] == pytest.approx(c0 * math.exp(-10.0 / TAU_B), rel=1e-9)


def test_initial_covariance_about_the_first_fix() -> None:
    """Eq. 30 with the first fix as origin: b(0) = 0, var b = sigma_b^2, cov(p, b) = -sigma_b^2, p + b = white part."""
    x, P = initial_state(0.0, np.zeros(3), np.array([0.0, 0.0, -9.8]), np.zeros(3), 1.5, InitConfig(), 0.0, SIGMA_B)
    np.testing.assert_array_equal(x.b_gps_m, np.zeros(2))
    np.testing.assert_allclose(P[IDX.b_gps, IDX.b_gps], SIGMA_B**2 * np.eye(2))
    np.testing.assert_allclose(P[IDX.p_nb, IDX.b_gps][NE], -(SIGMA_B**2) * np.eye(2))
    np.testing.assert_allclose(P[IDX.p_nl, IDX.b_gps], P[IDX.p_nb, IDX.b_gps])  # the clone shares it (Eq. 30)
    T = np.zeros((2, IDX.dim))  # p + b: the antenna position the next fix measures, up to its white noise
    T[:, IDX.p_nb.start : IDX.p_nb.start + 2] = T[:, IDX.b_gps] = np.eye(2)
    np.testing.assert_allclose(T @ P @ T.T, (1.5**2 - SIGMA_B**2) * np.eye(2))
    assert np.linalg.eigvalsh(P).min() > -1e-12
    _, P_small = initial_state(0.0, np.zeros(3), np.array([0, 0, -9.8]), np.zeros(3), 0.5, InitConfig(), 0.0, SIGMA_B)
    assert np.linalg.eigvalsh(P_small).min() > -1e-12  # reported accuracy below sigma_b: p variance raised to it


def test_gps_sigmas_split_white_part() -> None:
    on = GpsConfig(bias_state=True, bias_sigma_m=SIGMA_B, bias_white_floor_m=0.3)
    assert gps_sigmas(_fix(1.5), GpsConfig(bias_state=False))[0] == 1.5
    assert gps_sigmas(_fix(1.5), on)[0] == pytest.approx(math.sqrt(1.5**2 - SIGMA_B**2))
    assert gps_sigmas(_fix(1.0), on)[0] == 0.3  # below sigma_b: the white floor
    assert gps_sigmas(_fix(1.5, num_sats=4), on)[0] == pytest.approx(math.sqrt(3.0**2 - SIGMA_B**2))  # health x2


def test_reset_keeps_the_error_state_consistent() -> None:
    """After the reset p = fix - b_hat: var(p_ne) = P_bb + sigma^2, cov(p_ne, b) = -P_bb, b itself untouched."""
    cfg = matching_config(SyntheticConfig())
    helper = StateHelper(cfg.imu, cfg.min_eigenvalue, 0.0, SIGMA_B, TAU_B)
    x, P = initial_state(0.0, np.zeros(3), np.array([0.0, 0.0, -9.8]), np.zeros(3), 1.5, cfg.init, 0.0, SIGMA_B)
    x = x._replace(b_gps_m=np.array([0.4, -0.2]))
    obs = GpsObservation(0.0, np.array([10.0, -5.0, 0.0]), np.array([1.0, 0.0, 0.0]), 0.5, 0.1, True)
    x_r, P_r = reset_to_gps(helper, x, P, obs, np.zeros(3))
    np.testing.assert_allclose(x_r.p_nb[NE], obs.p_ng[NE] - x.b_gps_m, atol=1e-12)
    np.testing.assert_allclose(P_r[IDX.p_nb, IDX.p_nb][NE, NE], (SIGMA_B**2 + 0.25) * np.eye(2), rtol=1e-12)
    np.testing.assert_allclose(P_r[IDX.p_nb, IDX.b_gps][NE], -(SIGMA_B**2) * np.eye(2), rtol=1e-12)
    np.testing.assert_allclose(P_r[IDX.b_gps, IDX.b_gps], P[IDX.b_gps, IDX.b_gps])
    assert np.linalg.eigvalsh(P_r).min() > -1e-9


def test_config_default_is_what_the_scenarios_fly_and_bad_values_are_named() -> None:
    assert EkfConfig().gps.bias_state  # on: scenarios/presets/tuning.yaml no longer switches it on
    with pytest.raises(ConfigError, match=r"ekf\.gps\.bias_tau_s"):
        load_ekf_config({"gps": {"bias_tau_s": 0.0}})
    with pytest.raises(ConfigError, match=r"ekf\.gps\.bias_sigma_m"):
        load_ekf_config({"gps": {"bias_sigma_m": -1.0}})
    with pytest.raises(ConfigError, match=r"ekf\.gps\.bias_sigmas"):
        load_ekf_config({"gps": {"bias_sigmas": 1.0}})


def test_off_state_stays_zero() -> None:
    sc = SyntheticConfig(duration_s=8.0, seed=1, with_vo=False, gps_markov_sigma_m=SIGMA_B, gps_h_acc_m=0.3)
    result = run_estimator(generate(sc).records, matching_config(sc))
    assert np.all(result.P_diag[:, IDX.b_gps] == 0.0)


def test_synthetic_gauss_markov_statistics() -> None:
    """The synthetic generator's Gauss-Markov error: stationary sigma and lag-tau correlation exp(-1)."""
    t = np.arange(20000) * 0.25
    b = gauss_markov_at(t, 1.4, 10.0, np.random.default_rng(0), 2)
    assert b.std() == pytest.approx(1.4, rel=0.05)
    lag = 40  # 10 s
    rho = np.mean([np.corrcoef(b[:-lag, i], b[lag:, i])[0, 1] for i in range(2)])
    assert rho == pytest.approx(math.exp(-1.0), abs=0.05)


# ---- Monte Carlo on Gauss-Markov GPS errors -------------------------------------------------------------

SEEDS = range(10)


def _mc(bias_state: bool, seeds: range) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-time MC-average horizontal NEES, the pooled fraction of |e| <= 3 sigma per horizontal axis and the
    NIS of every gated GPS update (4 dof)."""
    nees_runs, inside, nis = [], [], []
    for seed in seeds:
        sc = SyntheticConfig(
            duration_s=40.0, seed=seed, imu_rate_hz=100.0, with_vo=False, gps_h_acc_m=0.3, gps_markov_sigma_m=SIGMA_B
        )
        gps = {"bias_state": bias_state, "bias_sigma_m": SIGMA_B, "bias_tau_s": TAU_B, "bias_white_floor_m": 0.3}
        cfg = load(EkfConfig, merge(to_dict(matching_config(sc)), {"gps": gps}))
        flight = generate(sc)
        result = run_estimator(flight.records, cfg)
        e = position_error_n(flight, result.track.t_s, result.track.p_nb_m, result.nav_origin)[::10, NE]
        P = result.track.P_p_nb_m2[::10, NE, NE]
        nees_runs.append(np.einsum("ni,nij,nj->n", e, np.linalg.inv(P), e))
        inside.append(np.abs(e) <= 3.0 * np.sqrt(np.einsum("nii->ni", P)))
        nis += [u.nis for u in result.updates if u.sensor == "gps" and np.isfinite(u.nis)]
    n = min(len(r) for r in nees_runs)
    return np.mean([r[:n] for r in nees_runs], axis=0), np.concatenate(inside).mean(axis=0), np.array(nis)


def _band(m: int) -> tuple[float, float]:
    """95 % band of the mean of m chi-square(2) NEES samples."""
    return chi2.ppf(0.025, 2 * m) / m, chi2.ppf(0.975, 2 * m) / m


def test_monte_carlo_consistency_with_gauss_markov_gps() -> None:
    """10 seeds with the state on: mean horizontal NEES in the 95 % band, >= 95 % within 3 sigma per axis, and
    the GPS innovations consistent too (mean NIS ~ 4 = dof, about 5 % beyond the 0.95 gate)."""
    lo, hi = _band(len(SEEDS))
    nees, frac, nis = _mc(True, SEEDS)
    gate = chi2.ppf(0.95, 4)
    print(f"NEES {nees.mean():.2f} in ({lo:.2f}, {hi:.2f}); within 3 sigma {frac}; GPS NIS {nis.mean():.2f}")
    assert lo < float(nees.mean()) < hi, (float(nees.mean()), lo, hi)
    assert np.all(frac >= 0.95), frac
    assert 3.6 < float(nis.mean()) < 4.4
    assert 0.03 < float(np.mean(nis > gate)) < 0.08


def test_independent_fixes_are_overconfident_on_gauss_markov_gps() -> None:
    """The paper's filter (each fix independent, state off) on the same errors: NEES far above the band, and
    well under 95 % within 3 sigma (three seeds show it: NEES ~100)."""
    seeds = range(3)
    _, hi = _band(len(seeds))
    nees, frac, _ = _mc(False, seeds)
    print(f"NEES {nees.mean():.2f} (band top {hi:.2f}); within 3 sigma {frac}")
    assert float(nees.mean()) > 5.0 * hi
    assert np.all(frac < 0.9), frac
