"""The VO-statistics fits (scenarios.vo_statistics) recover the parameters of known drift processes."""

from __future__ import annotations

import numpy as np
import pytest
from cheap_scenario import CHEAP

from measurements import RelativePose, so3
from measurements.cli import EXIT_OK, EXIT_USAGE
from scenarios.vo_statistics import (
    PoseErrors,
    compose_jacobians,
    gauss_markov_fit,
    main,
    stated_sigma_fit,
    window_means,
    windowed_nees,
)
from sim_world.sensors.processes import gauss_markov


def _errors(n: int, rng: np.random.Generator) -> PoseErrors:
    """10 Hz, 1 m steps; scale: Gauss-Markov (1 %, 40 s) plus 0.5 % white; rotation rate: Gauss-Markov
    (0.3 mrad/s, 20 s) plus 0.1 mrad white per pose; stated sigma 0.4 cm + 2 cm per 100 m of height."""
    dt, height = 0.1, np.linspace(5.0, 150.0, n)
    scale = gauss_markov(n, dt, 0.01, 40.0, rng, dim=1)[:, 0] + 0.005 * rng.standard_normal(n)
    rot = gauss_markov(n, dt, 3e-4, 20.0, rng) * dt + 1e-4 * rng.standard_normal((n, 3))
    sigma = 0.004 + 2e-4 * height
    return PoseErrors(np.arange(1, n + 1) * dt, height, np.ones(n), np.full(n, dt), scale, rot, sigma, sigma,
                      np.full(n, 1.5e-4))  # fmt: skip


def test_fits_recover_the_processes() -> None:
    e = _errors(60_000, np.random.default_rng(11))
    w = window_means(e, 10.0)
    assert w.scale.size == 600
    sigma_s, tau_s = gauss_markov_fit(w.scale, w.scale_white_var, w.t_s, 10.0)
    assert sigma_s == pytest.approx(0.01, rel=0.15) and tau_s == pytest.approx(40.0, rel=0.3)
    sigma_b, tau_b = gauss_markov_fit(w.rate_rad_s, w.rate_white_var, w.t_s, 10.0)
    assert sigma_b == pytest.approx(3e-4, rel=0.15) and tau_b == pytest.approx(20.0, rel=0.3)
    floor, per_height, rot = stated_sigma_fit(e)
    assert (floor, per_height, rot) == pytest.approx((0.004, 2e-4, 1.5e-4), rel=0.05)


def test_white_noise_alone_fits_no_drift() -> None:
    rng = np.random.default_rng(12)
    n = 30_000
    e = PoseErrors(np.arange(1, n + 1) * 0.1, np.full(n, 20.0), np.ones(n), np.full(n, 0.1),
                   0.005 * rng.standard_normal(n), 1e-4 * rng.standard_normal((n, 3)), np.full(n, 0.005),
                   np.full(n, 0.005), np.full(n, 1e-4))  # fmt: skip
    w = window_means(e, 10.0)
    assert gauss_markov_fit(w.scale, w.scale_white_var, w.t_s, 10.0)[0] < 0.002  # the white 0.05 % of a window


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["nope"], "unknown scenario 'nope'"),
        (["ci_outage", "--variant", "ekf_no_vo"], "--variant 'ekf_no_vo': allowed: ekf, ekf_ideal_vo"),
        (["ci_outage", "--poses", "/nonexistent"], "--poses: /nonexistent/mav0/vo0/data.csv: missing"),
    ],
)
def test_bad_usage_is_one_line_and_exit_2(argv, message, capsys) -> None:
    assert main(argv) == EXIT_USAGE
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_measures_a_saved_stream_of_the_cheap_scenario(tmp_path, capsys) -> None:
    """The drifting ideal stream of a cheap scenario, saved and measured again from the saved folder."""
    path = tmp_path / "cheap.yaml"
    path.write_text(CHEAP + "variants: [ekf_ideal_vo_drift]\n")
    assert main([str(path), "--variant", "ekf_ideal_vo_drift", "--save", str(tmp_path / "s")]) == EXIT_OK
    first = capsys.readouterr().out
    assert "stated per-frame sigma: translation" in first and "scale drift (Gauss-Markov)" in first
    assert "windowed NEES of the accumulated relative pose" in first and "   1 frames:" in first
    assert main([str(path), "--variant", "ekf_ideal_vo_drift", "--poses", str(tmp_path / "s")]) == EXIT_OK
    assert capsys.readouterr().out == first


def _pose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def _stream(n: int, rng: np.random.Generator, scale_error: float = 0.0) -> tuple[np.ndarray, list[RelativePose]]:
    """True relative poses (1 m forward, turning 0.01 rad per frame) and measurements drawn from their stated
    covariance (1 cm, correlated across axes; 0.2 mrad), the translation optionally scaled by 1 + scale_error."""
    A = np.diag([0.01, 0.01, 0.01, 2e-4, 2e-4, 2e-4]) @ (np.eye(6) + 0.3 * rng.standard_normal((6, 6)) / 6)
    cov = A @ A.T
    R_step = so3.exp(np.array([0.0, 0.01, 0.002]))
    T_true = np.tile(_pose(R_step, np.array([0.1, 0.0, 1.0])), (n, 1, 1))
    poses = []
    for k in range(n):
        d = A @ rng.standard_normal(6)
        p_m = (1.0 + scale_error) * T_true[k, :3, 3] + d[:3]
        poses.append(RelativePose(0.1 * k, 0.1 * (k + 1), R_step @ so3.exp(d[3:]), p_m, cov))
    return T_true, poses


def test_windowed_nees_of_a_white_stream_is_inside_its_band() -> None:
    T_true, poses = _stream(6000, np.random.default_rng(21))
    rows = windowed_nees(T_true, poses)
    assert [(w.frames, w.count) for w in rows] == [(1, 6000), (10, 600), (100, 60), (300, 20)]
    for w in rows:
        assert w.band[0] <= w.translation <= w.band[1], w
        assert w.band[0] <= w.rotation <= w.band[1], w


def test_windowed_nees_grows_with_a_correlated_scale_error() -> None:
    """A 1 % scale error is 1 cm a frame against 1 cm of white noise, but metres over 300 frames.

    Over 300 frames the path turns 3 rad, so the error is 1 % of a 200 m chord against a σ that
    the rotation noise's lever arm widens to a few decimetres: NEES ~70, far outside the band.
    """
    T_true, poses = _stream(3000, np.random.default_rng(22), scale_error=0.01)
    by_frames = {w.frames: w for w in windowed_nees(T_true, poses)}
    assert by_frames[1].translation < 2 * by_frames[1].band[1]
    assert by_frames[300].translation > 10 * by_frames[300].band[1]


def test_windowed_nees_keeps_windows_inside_chains() -> None:
    """A gap (a pose that does not start where the previous one ended) starts a new chain."""
    T_true, poses = _stream(25, np.random.default_rng(23))
    poses[12] = RelativePose(poses[12].t_from_s + 0.05, *(getattr(poses[12], f) for f in
                             ("t_to_s", "R_c0c1", "p_c0c1_m", "cov")))  # fmt: skip
    assert [(w.frames, w.count) for w in windowed_nees(T_true, poses, (1, 10, 20))] == [(1, 25), (10, 2)]


def test_compose_jacobians_match_numerical_derivatives() -> None:
    rng = np.random.default_rng(24)
    T_a = _pose(so3.exp(rng.normal(0, 0.5, 3)), rng.normal(0, 2, 3))
    T_b = _pose(so3.exp(rng.normal(0, 0.5, 3)), rng.normal(0, 2, 3))

    def perturbed(T: np.ndarray, d: np.ndarray) -> np.ndarray:
        return _pose(T[:3, :3] @ so3.exp(d[3:]), T[:3, 3] + d[:3])

    def error(T: np.ndarray) -> np.ndarray:
        T0 = T_a @ T_b
        return np.concatenate([T[:3, 3] - T0[:3, 3], so3.log(T0[:3, :3].T @ T[:3, :3])])

    J_a, J_b = compose_jacobians(T_a, T_b)
    h = 1e-6
    for j in range(6):
        d = np.zeros(6)
        d[j] = h
        num_a = (error(perturbed(T_a, d) @ T_b) - error(perturbed(T_a, -d) @ T_b)) / (2 * h)
        num_b = (error(T_a @ perturbed(T_b, d)) - error(T_a @ perturbed(T_b, -d))) / (2 * h)
        np.testing.assert_allclose(J_a[:, j], num_a, atol=1e-6)
        np.testing.assert_allclose(J_b[:, j], num_b, atol=1e-6)
