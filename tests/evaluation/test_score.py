"""``python -m evaluation.score``: any trajectory against a dataset's truth or beside a run's variants."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cheap_scenario import CHEAP

from estimator.run import main as estimator_run
from evaluation.score import main
from measurements import so3
from scenarios.run import main as scenario_run


@pytest.fixture(scope="module")
def estimate(euroc_sequence, tmp_path_factory):
    out = tmp_path_factory.mktemp("est")
    assert estimator_run([str(euroc_sequence[0]), "--out", str(out)]) == 0
    return out / "ekf.tum"


def test_estimator_run_file_against_a_real_format_dataset(euroc_sequence, estimate, tmp_path) -> None:
    root, _ = euroc_sequence
    assert main([str(root), str(estimate), "--out", str(tmp_path)]) == 0  # no gates: passes
    doc = json.loads((tmp_path / "metrics.json").read_text())
    w = doc["variants"]["ekf"]["windows"]["full"]
    assert set(doc["variants"]["ekf"]["windows"]) == {"full"}  # no scenario.yaml: one window, the truth's span
    assert w["t0"] > 1.4e9 and w["ate_rmse_m"] < 0.2  # SE(3)-aligned (the nav frame starts at the first pose)
    assert w["nees_pos_mean"] is not None  # the covariance side file was found
    for f in ("report.md", "ground_truth.tum", "ekf.tum", "ekf.cov.csv", "plots/error_ekf.png"):
        assert (tmp_path / f).is_file(), f


def test_euroc_format_estimate_and_bad_input(euroc_sequence, tmp_path, capsys) -> None:
    """A EuRoC-format estimate (the truth shifted by 1 m): SE(3) alignment takes the shift out."""
    root, truth = euroc_sequence
    q = so3.quat_xyzw_from_R(truth["R_wb"])
    rows = [f"{round(t * 1e9)},{p[0] + 1},{p[1]},{p[2]},{qq[3]},{qq[0]},{qq[1]},{qq[2]}"
            for t, p, qq in zip(truth["t_s"], truth["p_w"], q, strict=True)][::10]  # fmt: skip
    path = tmp_path / "ext.csv"
    path.write_text("#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z\n" + "\n".join(rows) + "\n")
    assert main([str(root), str(path), "--format", "euroc", "--out", str(tmp_path / "o")]) == 0
    w = json.loads((tmp_path / "o" / "metrics.json").read_text())["variants"]["ext"]["windows"]["full"]
    assert w["ate_rmse_m"] < 1e-3 and w["nees_pos_mean"] is None  # no covariance: no NEES
    assert main([str(root), str(tmp_path / "nope.tum"), "--out", str(tmp_path / "o")]) == 2
    assert "no such estimate file" in capsys.readouterr().err
    assert main([str(tmp_path), str(path), "--format", "euroc"]) == 2
    assert "neither a run folder" in capsys.readouterr().err
    assert main([str(root), str(path), "--format", "euroc"]) == 2
    assert "--out: required" in capsys.readouterr().err


def test_scored_beside_a_runs_variants_in_one_report(tmp_path) -> None:
    path = tmp_path / "cheap.yaml"
    path.write_text(CHEAP + "variants: [ekf_no_vo]\n")
    run = tmp_path / "run"
    assert scenario_run([str(path), "--out", str(run), "--no-progress"]) == 0
    before = json.loads((run / "metrics.json").read_text())
    assert main([str(run), str(run / "ekf_no_vo.tum"), "--name", "again", "--alignment", "none"]) == 0
    doc = json.loads((run / "metrics.json").read_text())
    assert set(doc["variants"]) == {"ekf_no_vo", "again"}
    a, b = doc["variants"]["again"]["windows"], doc["variants"]["ekf_no_vo"]["windows"]
    for wname in ("full", "gps_outage"):
        assert np.allclose(list(a[wname]["rmse_m"].values()), list(b[wname]["rmse_m"].values()), rtol=1e-5)
    assert doc["variants"]["ekf_no_vo"]["counters"] == before["variants"]["ekf_no_vo"]["counters"]
    assert doc["stages_s"] == before["stages_s"]
    report = (run / "report.md").read_text()
    assert "again" in report and "ekf_no_vo" in report
