"""The replay layer: each short ci_* scenario end to end (simulate, render, VO, EKF, score) over ten seeds,
through the campaign code, with its gates on the median across the seeds.

This is what makes CI fail when a change makes the estimator worse: one seed cannot tell a regression from
luck, and nor could three (docs/tuning.md: the 3-seed medians of these flights fail gates set at 1.3x the
ten-seed medians on a third to nine tenths of the 3-seed subsets). The seeds share the flight and its clean
renders (only the noise differs): later seeds render nothing, and two run at a time.
"""

from __future__ import annotations

import json

import pytest
from rerun.chunk import RrdReader

from scenarios.campaign.__main__ import main as campaign_main
from scenarios.registry import known_scenarios
from scenarios.run import EXIT_OK, main

CI_SCENARIOS = [n for n in known_scenarios() if n.startswith("ci_")]
# The seeds the gates' medians were measured over (the scenario files say at which commit).
CI_SEEDS = "1-10"
CI_RUNS = 10


def test_there_are_ci_scenarios() -> None:
    assert set(CI_SCENARIOS) >= {"ci_outage", "ci_low_altitude", "ci_high_altitude"}


@pytest.mark.render
@pytest.mark.parametrize("name", CI_SCENARIOS)
def test_ci_scenario_passes_its_gates_on_the_median_of_10_seeds(name: str, tmp_path, capsys) -> None:
    out = tmp_path / name
    rc = campaign_main([name, "--seeds", CI_SEEDS, "--jobs", "2", "--out", str(out)])
    summary = capsys.readouterr().out
    with capsys.disabled():  # in the CI log, pass or fail: every gate line with its median and its interval
        gate_lines = [line for line in summary.splitlines() if "] PASS " in line or "] FAIL " in line]
        print(f"\n{name}, ten seeds:", *gate_lines, sep="\n")
    print(summary)  # shown by pytest on failure: the whole campaign's output
    doc = json.loads((out / "campaign.json").read_text())
    assert doc["gates"], f"{name} has no gates"
    assert all(g["stat"] == "median" for g in doc["gates"])
    assert [r["status"] for r in doc["runs"]] == ["ok"] * CI_RUNS, doc["runs"]
    assert rc == EXIT_OK, summary
    # where each run's time went: every stage's CPU beside its wall time, the VO's apart from the EKF's
    for run in doc["cost"]["runs"]:
        stages = run["stages_s"]
        assert {"dataset_cpu_s", "estimation_cpu_s", "render_worker_cpu_s", "scoring_cpu_s"} <= set(stages)
        assert stages["estimation_cpu_s"] > 0 and stages["render_worker_cpu_s"] > 0  # noise is added per seed
    metrics = json.loads((out / "runs" / "base" / "seed_1" / "metrics.json").read_text())
    timing = metrics["variants"]["ekf"]["timing"]
    assert timing["vo_cpu_s"] > 0 and timing["ekf_cpu_s"] > 0
    assert metrics["variants"]["ekf_no_vo"]["timing"]["vo_cpu_s"] is None


@pytest.mark.render
def test_a_ci_run_writes_the_camera_and_vo_into_run_rrd(tmp_path, capsys) -> None:
    out = tmp_path / "ci_low_altitude"
    main(["ci_low_altitude", "--out", str(out), "--no-progress", "--rerun"])  # gates: the campaign test's job
    print(capsys.readouterr().out)
    entities = set(RrdReader(out / "run.rrd").store().schema().entity_paths())
    assert {"/camera/left", "/camera/left/features", "/vo/mode", "/nav/ekf", "/nav/gps"} <= entities
