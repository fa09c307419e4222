"""Statistics over seeds, gates on a statistic, and the Monte Carlo NEES against its chi^2(3N) band."""

from __future__ import annotations

import numpy as np
import pytest

from evaluation.gates import Gate
from evaluation.synthetic import random_walk_track
from evaluation.trajectory_io import write_estimate, write_ground_truth
from measurements import EstimateTrack
from scenarios.campaign.aggregate import (
    BOOTSTRAP_MIN_SEEDS,
    bootstrap_interval,
    campaign_gates,
    monte_carlo_nees,
    results,
    statistic,
    summary,
)


def test_statistics_and_summary() -> None:
    vals = [1.0, 2.0, 3.0, 4.0, 10.0]
    assert statistic(vals, "median") == 3.0 and statistic(vals, "mean") == 4.0
    assert statistic(vals, "p90") == pytest.approx(np.percentile(vals, 90)) and statistic(vals, "max") == 10.0
    s = summary({3: 2.0, 1: 1.0, 2: None, 4: 4.0})
    assert (s["n"], s["median"], s["min"], s["max"]) == (3, 2.0, 1.0, 4.0)
    assert s["iqr"] == [1.5, 3.0] and list(s["per_seed"]) == ["1", "2", "3", "4"] and s["per_seed"]["2"] is None
    assert summary({1: None})["median"] is None


def _doc(x: float, paper_x: float | None = None) -> dict:
    w = {"rmse_m": {"x": x, "y": 1.0, "z": 0.5}, "rmse_horizontal_m": x + 1.0}
    if paper_x is not None:
        w["truth"] = {"paper": {"rmse_m": {"x": paper_x, "y": 1.0, "z": 0.2}}}
    return {"variants": {"ekf": {"windows": {"gps_outage": w}}}}


def test_results_per_variant_window_metric_and_gates_on_a_statistic() -> None:
    docs = {1: _doc(1.0, 0.5), 2: _doc(3.0, 0.7), 3: _doc(2.0, 4.0)}
    res = results(docs)["ekf"]["gps_outage"]
    assert res["rmse_m.x"]["median"] == 2.0 and res["truth.paper.rmse_m.x"]["max"] == 4.0
    assert "nees_pos_mean" not in res  # no seed has it
    gates = [
        Gate("ekf", "gps_outage", "rmse_m.x", 2.5),  # median 2.0: passes although seed 2 alone would fail
        Gate("ekf", "gps_outage", "rmse_m.x", 2.5, stat="max"),
        Gate("ekf", "gps_outage", "rmse_m.x", 1.0, truth="paper", stat="p25"),
    ]
    median, worst, paper = campaign_gates("base", gates, docs)
    assert (median["value"], median["passed"]) == (2.0, True) and median["per_seed"] == {"1": 1.0, "2": 3.0, "3": 2.0}
    assert (worst["value"], worst["passed"]) == (3.0, False)
    assert paper["value"] == pytest.approx(0.6) and paper["passed"] and paper["truth"] == "paper"
    assert median["message"] == "[base] PASS ekf/gps_outage median(rmse_m.x) = 2 <= 2.5"  # 3 seeds: no interval
    assert median["interval_95"] is None and median["decisive"] is None
    # A seed without the value (a run not scored against the paper's truth) fails the gate, whatever the others.
    (missing,) = campaign_gates("base", gates[2:], {**docs, 4: _doc(0.1)})
    assert missing["value"] is None and not missing["passed"] and missing["per_seed"]["4"] is None


def test_bootstrap_interval_of_a_statistic_repeats_and_covers_its_population_value() -> None:
    rng = np.random.default_rng(3)
    vals = rng.lognormal(0.0, 0.5, size=10).tolist()
    lo, hi = bootstrap_interval(vals, "median")
    assert lo < statistic(vals, "median") < hi and bootstrap_interval(vals, "median") == [lo, hi]
    assert bootstrap_interval(vals[: BOOTSTRAP_MIN_SEEDS - 1], "median") is None
    assert bootstrap_interval([2.0] * 10, "p90") == [2.0, 2.0]
    # Over many draws of ten seeds from one population the 95 % interval of the median holds the population
    # median about 95 % of the time (94.5 % over 2,000 such draws; 300 here).
    draws = rng.lognormal(0.0, 0.5, size=(300, 10))
    cover = np.mean([lo <= 1.0 <= hi for lo, hi in (bootstrap_interval(d.tolist(), "median") for d in draws)])
    assert 0.90 <= cover <= 0.995, cover


def test_a_gate_says_whether_its_interval_decides_it() -> None:
    tight = {s: _doc(1.0 + 0.01 * s) for s in range(1, 11)}  # x 1.01-1.10
    spread = {s: _doc(x) for s, x in enumerate([0.3, 0.5, 0.8, 1.0, 1.2, 1.4, 2.0, 3.0, 5.0, 8.0], 1)}
    gate = Gate("ekf", "gps_outage", "rmse_m.x", 1.5)
    (sure,) = campaign_gates("base", [gate], tight)
    (luck,) = campaign_gates("base", [gate], spread)
    assert sure["passed"] and sure["decisive"] and sure["interval_95"][1] <= 1.10
    assert sure["message"].endswith(", decisive)")
    assert luck["passed"] and luck["decisive"] is False  # median 1.3 passes, but 1.5 lies inside its interval
    lo, hi = luck["interval_95"]
    assert lo < 1.3 < 1.5 < hi and "undecided: the threshold lies inside it" in luck["message"]
    (fails,) = campaign_gates("base", [Gate("ekf", "gps_outage", "rmse_m.x", 0.9)], tight)
    assert not fails["passed"] and fails["decisive"]  # failed, and would on any resample


def _runs(tmp_path, n_seeds: int, scale: float) -> dict[int, object]:
    """Run folders whose estimate error is N(0, scale^2 sigma^2) with reported covariance sigma^2 I."""
    gt = random_walk_track(200.0, 20.0, seed=1)
    dirs = {}
    for seed in range(1, n_seeds + 1):
        rng = np.random.default_rng(seed)
        sigma = 0.5 + 0.01 * gt.t_s  # growing, as in an outage
        err = rng.normal(size=gt.p_nb_m.shape) * sigma[:, None] * scale
        P = np.einsum("n,ij->nij", sigma**2, np.eye(3))
        est = EstimateTrack(gt.t_s, gt.p_nb_m + err, gt.R_nb, gt.v_n_m_s, P)
        d = tmp_path / f"scale{scale}" / f"seed_{seed}"
        d.mkdir(parents=True)
        write_ground_truth(d, gt)
        write_estimate(d, "ekf", est)
        dirs[seed] = d
    return dirs


def test_monte_carlo_nees_of_a_consistent_and_an_overconfident_filter(tmp_path) -> None:
    windows = {"full": (0.0, 200.0), "gps_outage": (100.0, 200.0)}
    ok = monte_carlo_nees(_runs(tmp_path, 10, 1.0), "ekf", windows)
    assert ok["dof"] == 30 and ok["band_95"] == pytest.approx([16.79 / 10, 46.98 / 10], abs=0.01)
    assert len(ok["t_s"]) == len(ok["anees"]) == 201
    assert ok["windows"]["full"]["anees_mean"] == pytest.approx(3.0, rel=0.1)
    assert 0.88 <= ok["windows"]["full"]["fraction_in_band"] <= 1.0  # 95 % expected
    bad = monte_carlo_nees(_runs(tmp_path, 10, 2.0), "ekf", windows)  # errors twice what the filter claims
    assert bad["windows"]["full"]["anees_mean"] == pytest.approx(12.0, rel=0.1)
    assert bad["windows"]["gps_outage"]["fraction_in_band"] < 0.05
