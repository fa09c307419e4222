"""Slow (renders ci_outage twice): the full system with images. The runner's ``ekf`` and an external variant
in one report, and ``estimator.run`` on the exported folder with its PNGs: the runner's ekf.tum byte for byte."""

from __future__ import annotations

import json

import pytest

from estimator.run import main as estimator_run
from scenarios.export import main as export
from scenarios.run import main as scenario_run
from scenarios.spec import TUNING_FILE

SCENARIO = """name: ci_outage
seed: 3
mission: {preset: ci_outage}
timeline: [{type: gps_outage, t0_s: 50.0, t1_s: 90.0}]
variants:
  - ekf
  - {name: gps_ext, command: "{python} tests/external_estimator.py {dataset} {out}/est.tum", output: est.tum}
"""


@pytest.mark.slow
def test_ekf_and_external_in_one_report_and_estimator_run_equals_runner(tmp_path) -> None:
    path = tmp_path / "ci_outage.yaml"
    path.write_text(SCENARIO)
    run = tmp_path / "run"
    assert scenario_run([str(path), "--out", str(run), "--no-progress"]) == 0
    doc = json.loads((run / "metrics.json").read_text())
    assert set(doc["variants"]) == {"ekf", "gps_ext"}
    report = (run / "report.md").read_text()
    assert "gps_ext" in report and "| ekf" in report
    ds = tmp_path / "ds"
    assert export(["ci_outage", "--out", str(ds), "--images", "--no-progress"]) == 0
    assert estimator_run([str(ds), "--out", str(tmp_path / "est"), "--config", str(TUNING_FILE)]) == 0
    for f in ("ekf.tum", "ekf.cov.csv"):
        assert (tmp_path / "est" / f).read_bytes() == (run / f).read_bytes(), f
