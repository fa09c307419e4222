"""The replay layer: each short ci_* scenario end to end (simulate, render, VO, EKF, score) with its gates.

This is what makes CI fail when a change makes the estimator worse.
"""

from __future__ import annotations

import json

import pytest
from rerun.chunk import RrdReader

from scenarios.run import EXIT_OK, main
from sim_world.spec import known_scenarios

CI_SCENARIOS = [n for n in known_scenarios() if n.startswith("ci_")]


def test_there_are_ci_scenarios() -> None:
    assert set(CI_SCENARIOS) >= {"ci_outage", "ci_low_altitude", "ci_high_altitude"}


@pytest.mark.render
@pytest.mark.parametrize("name", CI_SCENARIOS)
def test_ci_scenario_passes_its_gates(name: str, tmp_path, capsys) -> None:
    out = tmp_path / name
    rerun = name == "ci_low_altitude"  # one replay also writes run.rrd with the camera and VO
    rc = main([name, "--out", str(out), "--no-progress", *(["--rerun"] if rerun else [])])
    summary = capsys.readouterr().out
    print(summary)  # shown by pytest on failure: the per-variant RMSE and every gate line
    doc = json.loads((out / "metrics.json").read_text())
    assert doc["gates"], f"{name} has no gates"
    assert rc == EXIT_OK, summary
    if rerun:
        entities = set(RrdReader(out / "run.rrd").store().schema().entity_paths())
        assert {"/camera/left", "/camera/left/features", "/vo/mode", "/nav/ekf", "/nav/gps"} <= entities
