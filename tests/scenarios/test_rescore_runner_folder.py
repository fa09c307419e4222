"""metrics.json is written once, by evaluation/: a folder the runner wrote re-scores to the same document."""

from __future__ import annotations

import json

import pytest
from cheap_scenario import CHEAP

from evaluation.pipeline import rescore_run
from scenarios.run import main


def _paths(node, prefix=()) -> set[tuple]:
    if not isinstance(node, dict):
        return {prefix}
    return {prefix} | {p for k, v in node.items() for p in _paths(v, (*prefix, k))}


def test_rescore_a_runner_folder_keeps_every_key(tmp_path) -> None:
    path = tmp_path / "cheap.yaml"
    path.write_text(CHEAP + "variants: [ekf_no_vo, ekf_ideal_vo]\n")
    out = tmp_path / "run"
    assert main([str(path), "--out", str(out), "--no-progress"]) == 0
    first = json.loads((out / "metrics.json").read_text())
    for key in ("nav_origin_fix_error_m", "controller_tracking", "stages_s"):
        assert key in first, key
    assert set(first["stages_s"]) == {
        *("dataset_s", "estimation_s", "scoring_s"),
        *("dataset_cpu_s", "estimation_cpu_s", "render_worker_cpu_s", "scoring_cpu_s"),
    }
    assert first["stages_s"]["render_worker_cpu_s"] == 0.0  # no frame variant: no worker
    timing = first["variants"]["ekf_no_vo"]["timing"]
    assert timing["ekf_cpu_us_per_imu_median"] > 0 and "ekf_cpu_us_per_imu_median" not in first["variants"]["ekf_no_vo"]
    again = rescore_run(out)
    assert json.loads((out / "metrics.json").read_text()) == json.loads(json.dumps(again))  # what it returned
    missing = _paths(first) - _paths(again)
    assert not missing, sorted(missing)[:5]
    extra = {p for p in _paths(again) - _paths(first)}
    assert not extra, sorted(extra)[:5]
    for key in ("nav_origin_fix_error_m", "controller_tracking", "stages_s", "wall_s", "passed"):
        assert again[key] == first[key], key
    for name, v in first["variants"].items():
        assert again["variants"][name]["counters"] == v["counters"]
        assert again["variants"][name]["timing"] == v["timing"]
        for wname, w in v["windows"].items():
            w2 = again["variants"][name]["windows"][wname]
            assert w2["rmse_m"] == pytest.approx(w["rmse_m"], rel=1e-5), (name, wname)
