"""The optional VO-scale state (beyond the paper, off by default): with GPS it learns a VO whose translations are
too long, and carries the correction through an outage; off, it is inert."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from estimator.bench import matching_config
from estimator.config import EkfConfig, VoFusionConfig
from estimator.ekf import Ekf, rotation_floor_cov, scale_walk_extra_var, scaled_translation_cov
from estimator.state import IDX
from estimator.synthetic import SyntheticConfig, generate, position_error_n
from measurements import ImuSample, RelativePose, so3
from measurements.config import load, merge, to_dict

SCALE_ERROR = 0.03  # the VO's translations are 3 % too long
OUTAGE_S = (50.0, 80.0)


def _run(scale_state: bool) -> tuple[Ekf, np.ndarray, np.ndarray]:
    """(filter at the end, horizontal error over the outage (N, 2), sigma of s_vo after each IMU sample)."""
    sc = SyntheticConfig(duration_s=80.0, seed=2, vo_scale_error=SCALE_ERROR, gps_outage_s=OUTAGE_S)
    flight = generate(sc)
    vo = {"scale_state": scale_state, "scale_sigma": 0.05, "scale_random_walk_per_sqrt_s": 1e-4}
    ekf = Ekf(load(EkfConfig, merge(to_dict(matching_config(sc)), {"vo": vo})))
    t, p, sig = [], [], []
    for rec in flight.records:
        ekf.process(rec)
        if isinstance(rec, ImuSample) and ekf.initialized:
            t.append(ekf.state.t_s)
            p.append(ekf.state.p_nb)
            sig.append(np.sqrt(ekf.covariance[IDX.s_vo, IDX.s_vo][0, 0]))
    ekf.flush()
    t_s = np.array(t)
    err = position_error_n(flight, t_s, np.array(p), ekf.nav_origin)
    return ekf, err[t_s >= OUTAGE_S[0], :2], np.array(sig)


def test_vo_scale_state_learns_the_scale_and_carries_it_through_an_outage() -> None:
    off, err_off, sig_off = _run(False)
    on, err_on, sig_on = _run(True)
    assert np.all(sig_off == 0.0) and off.state.s_vo == 0.0  # inert when off: the paper's filter
    assert abs(on.state.s_vo - SCALE_ERROR) < 3.0 * sig_on[-1] and sig_on[-1] < 0.01  # learnt while GPS was there
    h_off, h_on = (float(np.sqrt(np.mean(np.sum(e**2, axis=1)))) for e in (err_off, err_on))
    assert h_on < 0.5 * h_off  # the outage drift that the wrong scale caused is mostly gone


def test_scale_walk_extra_variance_is_the_rest_of_the_height_dependent_walk() -> None:
    q0, q1 = 3e-4, 3e-5
    assert scale_walk_extra_var(q0, q1, 100.0, 0.1) == pytest.approx(((q0 + 100.0 * q1) ** 2 - q0**2) * 0.1)
    assert scale_walk_extra_var(q0, q1, -5.0, 0.1) == 0.0  # below the take-off point: the walk at take-off
    assert scale_walk_extra_var(q0, 0.0, 100.0, 0.1) == 0.0  # q1 = 0: the propagation's constant walk alone
    assert scale_walk_extra_var(q0, q1, 100.0, -1e-9) == 0.0


def _scale_sigmas(q1: float, from_height_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(height above the nav origin [m], sigma of s_vo) after each IMU sample of a synthetic flight up to 16 m."""
    sc = SyntheticConfig(duration_s=60.0, seed=3)
    vo = {
        "scale_state": True,
        "scale_sigma": 0.01,
        "scale_random_walk_per_sqrt_s": 1e-3,
        "scale_random_walk_per_sqrt_s_per_m": q1,
        "scale_random_walk_from_height_m": from_height_m,
    }
    ekf = Ekf(load(EkfConfig, merge(to_dict(matching_config(sc)), {"vo": vo})))
    h, sig = [], []
    for rec in generate(sc).records:
        ekf.process(rec)
        if isinstance(rec, ImuSample) and ekf.initialized:
            h.append(-ekf.state.p_nb[2])
            sig.append(np.sqrt(ekf.covariance[IDX.s_vo, IDX.s_vo][0, 0]))
    return np.array(h), np.array(sig)


def test_scale_walk_grows_with_height() -> None:
    h, sig_flat = _scale_sigmas(0.0)
    _, sig_height = _scale_sigmas(2e-4)  # at 10 m: 3x the walk at take-off
    assert h.max() > 10.0
    assert np.all(sig_height >= sig_flat - 1e-12)
    assert sig_height[h > 10.0].mean() > 1.3 * sig_flat[h > 10.0].mean()


def test_scale_walk_grows_only_above_its_starting_height() -> None:
    h, sig_flat = _scale_sigmas(0.0)
    _, sig_never = _scale_sigmas(2e-4, from_height_m=h.max() + 1.0)
    np.testing.assert_array_equal(sig_never, sig_flat)  # never above it: the constant walk, to the bit
    _, sig_from_5 = _scale_sigmas(2e-4, from_height_m=5.0)
    _, sig_height = _scale_sigmas(2e-4)
    np.testing.assert_array_equal(sig_from_5[: int(np.argmax(h > 5.0))], sig_flat[: int(np.argmax(h > 5.0))])
    assert sig_flat[-1] < sig_from_5[-1] < sig_height[-1]


def _first_vo_innovation_cov(
    floor_rad: float, axes: str = "all", translation_cov_scale: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Innovation covariance of the first accepted VO update, and the attitude its floor was taken at."""
    sc = SyntheticConfig(duration_s=20.0, seed=4)
    vo = {
        "rotation_sigma_floor_rad": floor_rad,
        "rotation_sigma_floor_axes": axes,
        "translation_cov_scale": translation_cov_scale,
    }
    ekf = Ekf(load(EkfConfig, merge(to_dict(matching_config(sc)), {"vo": vo})))
    R_nb_at: dict[float, np.ndarray] = {}  # the attitude each relative pose's heading floor is taken at
    for rec in generate(sc).records:
        if isinstance(rec, RelativePose) and ekf.initialized:
            R_nb_at[rec.t_to_s] = ekf.state.R_nb.copy()
        ekf.process(rec)
    ekf.flush()
    first = next(u for u in ekf.updates if u.sensor == "vo" and u.accepted)
    return first.innovation_cov, R_nb_at[first.t_s]


def test_rotation_sigma_floor_adds_to_the_vo_rotation_covariance() -> None:
    (S0, _), (S1, _) = _first_vo_innovation_cov(0.0), _first_vo_innovation_cov(1e-3)
    np.testing.assert_allclose(S1 - S0, np.diag([0.0, 0.0, 0.0, 1e-6, 1e-6, 1e-6]), atol=1e-12)


def test_heading_floor_adds_only_about_the_vertical() -> None:
    """Rank one, along the nav frame's down axis in body coordinates: roll and pitch keep the VO's sigma."""
    (S0, _), (S1, R_nb) = _first_vo_innovation_cov(0.0), _first_vo_innovation_cov(1e-3, "heading")
    dS = S1 - S0
    u = R_nb[2]
    np.testing.assert_allclose(dS[:3], 0.0, atol=1e-12)
    np.testing.assert_allclose(dS[3:, 3:], 1e-6 * np.outer(u, u), atol=1e-9 * 1e-3)
    assert abs(u[2]) > 0.9  # near level: the floor sits mostly on the body z axis


def test_rotation_floor_cov_formula() -> None:
    """f0 + f1 h, h clamped at the nav origin; about every axis, or rank one about the nav vertical."""
    R_nb = so3.exp(np.array([0.3, -0.2, 1.1]))
    cfg = VoFusionConfig(rotation_sigma_floor_rad=2e-4, rotation_sigma_floor_rad_per_m=1e-5)
    assert rotation_floor_cov(VoFusionConfig(), R_nb, 0.0) is None
    np.testing.assert_allclose(rotation_floor_cov(cfg, R_nb, -5.0), 4e-8 * np.eye(3))
    np.testing.assert_allclose(rotation_floor_cov(cfg, R_nb, 50.0), 7e-4**2 * np.eye(3))
    heading = replace(cfg, rotation_sigma_floor_axes="heading")
    C = rotation_floor_cov(heading, R_nb, 50.0)
    u = R_nb.T @ np.array([0.0, 0.0, 1.0])
    np.testing.assert_allclose(C, 7e-4**2 * np.outer(u, u))
    np.testing.assert_allclose(C @ np.cross(u, [1.0, 0.0, 0.0]), 0.0, atol=1e-20)  # nothing about a level axis


def test_translation_cov_scale_scales_the_vo_translation_covariance() -> None:
    """k times the translation block, sqrt(k) times its cross terms, the rotation block untouched: the
    differences to k = 1 at k = 4 and k = 9 are (3, 1, 0) and (8, 2, 0) times the same blocks."""
    S1, _ = _first_vo_innovation_cov(0.0)
    (S4, _), (S9, _) = (
        _first_vo_innovation_cov(0.0, translation_cov_scale=4.0),
        _first_vo_innovation_cov(0.0, translation_cov_scale=9.0),
    )
    d4, d9 = S4 - S1, S9 - S1
    assert np.all(np.linalg.eigvalsh(d4[:3, :3]) > 0.0)
    np.testing.assert_allclose(d9[:3, :3], 8.0 / 3.0 * d4[:3, :3], rtol=1e-9)
    np.testing.assert_allclose(d9[:3, 3:], 2.0 * d4[:3, 3:], rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(d4[3:, 3:], 0.0, atol=1e-15)


def test_scaled_translation_cov_formula() -> None:
    """D C D, D = diag(sqrt(k) I3, I3); the same array at k = 1."""
    A = np.random.default_rng(3).normal(size=(6, 6))
    C = A @ A.T
    assert scaled_translation_cov(C, 1.0) is C
    D = np.diag([2.0, 2.0, 2.0, 1.0, 1.0, 1.0])
    np.testing.assert_allclose(scaled_translation_cov(C, 4.0), D @ C @ D)
