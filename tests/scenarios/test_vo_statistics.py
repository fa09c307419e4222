"""The VO-statistics fits (scenarios.vo_statistics) recover the parameters of known drift processes."""

from __future__ import annotations

import numpy as np
import pytest
from cheap_scenario import CHEAP

from measurements.cli import EXIT_OK, EXIT_USAGE
from scenarios.vo_statistics import PoseErrors, gauss_markov_fit, main, stated_sigma_fit, window_means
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
    assert main([str(path), "--variant", "ekf_ideal_vo_drift", "--poses", str(tmp_path / "s")]) == EXIT_OK
    assert capsys.readouterr().out == first
