"""evaluate_run writes a complete run folder; rescore_run reproduces its metrics from the files alone."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from evaluation.frames import NavTrack
from evaluation.gates import Gate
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


def test_paper_truth_scored_beside_the_true_one_and_rescored_from_files(scored, tmp_path: Path) -> None:
    run = scored.run
    offset = np.array([1.0, -2.0, 0.5])  # a paper truth off the true one by a constant: its RMSE moves
    paper_gt = NavTrack(run.gt.t_s, run.gt.p_nb_m + offset, run.gt.R_nb)
    gates = [*scored.gates, Gate("ekf", "gps_outage", "rmse_m.x", 100.0, truth="paper")]
    doc = evaluate_run(
        tmp_path, "s", 1, 1.0, run.gt, run.estimates, scored.windows, gates, updates=run.updates, paper_gt=paper_gt
    )
    assert (tmp_path / "paper_truth.tum").exists()
    for name, v in doc["variants"].items():
        for wname, w in v["windows"].items():
            paper = w["truth"]["paper"]
            assert set(paper) >= {"rmse_m", "ate_rmse_m", "rmse_horizontal_m", "nees_pos_mean", "n_samples"}
            assert paper["rmse_m"] != w["rmse_m"], (name, wname)
    assert doc["gates"][-1]["truth"] == "paper" and doc["gates"][-1]["passed"]
    again = rescore_run(tmp_path)
    assert "paper_truth" not in again["variants"]  # the reference is not read back as a variant
    w, w2 = doc["variants"]["ekf"]["windows"]["gps_outage"], again["variants"]["ekf"]["windows"]["gps_outage"]
    assert w2["truth"]["paper"]["rmse_m"] == pytest.approx(w["truth"]["paper"]["rmse_m"], rel=1e-5)
    assert again["gates"][-1]["truth"] == "paper"
