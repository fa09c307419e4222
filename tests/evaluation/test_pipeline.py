"""evaluate_run writes a complete run folder; rescore_run reproduces its metrics from the files alone."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from evaluation.pipeline import evaluate_run, rescore_run
from evaluation.synthetic import estimate_from_truth


def test_evaluate_then_rescore(scored, tmp_path: Path) -> None:
    run = scored.run
    vo_only = estimate_from_truth(run.gt, 100.0, (1.0, 1.0, 1.0), seed=9)
    estimates = {**run.estimates, "vo_only": vo_only}
    timing = {"ekf": {"ekf_us_per_imu_median": 50.0, "vo_hz": 20.0}}
    args = ("gps_outage_500s", 7, 10.0, run.gt, estimates, scored.windows, scored.gates)
    doc = evaluate_run(tmp_path, *args, updates=run.updates, timing=timing, rrd=True)
    for name in ("metrics.json", "report.md", "run.rrd", "ground_truth.tum", "ekf.tum", "ekf.cov.csv", "vo_only.tum"):
        assert (tmp_path / name).stat().st_size > 0, name
    assert (tmp_path / "plots" / "paths_ne.png").exists()
    assert doc["passed"] is False and doc["variants"]["ekf"]["timing"]["vo_hz"] == 20.0
    assert doc["variants"]["ekf_no_vo"]["timing"] == {"ekf_us_per_imu_median": None, "vo_hz": None}
    again = rescore_run(tmp_path)
    for name, v in doc["variants"].items():
        for wname, w in v["windows"].items():
            w2 = again["variants"][name]["windows"][wname]
            assert w2["rmse_m"] == pytest.approx(w["rmse_m"], rel=1e-5), (name, wname)
            assert w2["nees_pos_mean"] == pytest.approx(w["nees_pos_mean"], rel=1e-4)
    assert [g["passed"] for g in again["gates"]] == [g["passed"] for g in doc["gates"]]
    assert json.loads((tmp_path / "metrics.json").read_text())["variants"].keys() == doc["variants"].keys()
