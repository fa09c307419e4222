"""An external estimator, run as a command over the dataset folder and scored beside ekf_no_vo in one report;
a failing or missing command is an error for that variant only."""

from __future__ import annotations

import json

import pytest
from cheap_scenario import CHEAP

from evaluation.pipeline import rescore_run
from measurements.config import ConfigError
from scenarios.run import EXIT_GATE_FAILED, EXIT_OK, main
from scenarios.spec import scenario_from_dict

GPS_EXT = '{name: gps_ext, command: "{python} tests/external_estimator.py {dataset} {out}/est.tum", output: est.tum}'


def test_external_variant_scored_beside_ours(tmp_path, capsys) -> None:
    path = tmp_path / "cheap.yaml"
    gate = "gates: [{variant: gps_ext, window: full, metric: rmse_horizontal_m, threshold: 50.0}]\n"
    path.write_text(CHEAP + f"variants: [ekf_no_vo, {GPS_EXT}]\n" + gate)
    out = tmp_path / "run"
    assert main([str(path), "--out", str(out), "--no-progress"]) == EXIT_OK
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc["variants"]) == {"ekf_no_vo", "gps_ext"} and "variant_errors" not in doc
    ext = doc["variants"]["gps_ext"]["windows"]
    assert ext["full"]["rmse_horizontal_m"] < 10.0  # GPS alone, SE(3)-aligned: metres
    assert ext["gps_outage"]["n_samples"] == 0 or ext["gps_outage"]["rmse_horizontal_m"] is not None
    assert doc["gates"][0]["variant"] == "gps_ext" and doc["gates"][0]["passed"]
    report = (out / "report.md").read_text()
    assert "gps_ext" in report and "ekf_no_vo" in report
    assert (out / "gps_ext.tum").is_file() and (out / "external" / "gps_ext" / "log.txt").is_file()
    assert "gps_ext" in capsys.readouterr().out
    # its row (measurements.variants.external_kind) is recorded: a re-scoring aligns it the same way
    assert {n: v["alignment"] for n, v in doc["variants"].items()} == {"ekf_no_vo": "none", "gps_ext": "se3"}
    again = rescore_run(out)["variants"]["gps_ext"]["windows"]["full"]
    assert again["rmse_m"] == pytest.approx(ext["full"]["rmse_m"], rel=1e-5)  # TUM files: rounded poses


def test_failing_and_missing_commands_are_errors_for_that_variant(tmp_path, capsys) -> None:
    path = tmp_path / "cheap.yaml"
    broken = '{name: broken, command: "{python} -c \\"import sys; sys.exit(3)\\"", output: est.tum}'
    missing = '{name: missing, command: "no_such_estimator_xyz {dataset}", output: est.tum}'
    path.write_text(CHEAP + f"variants: [ekf_no_vo, {broken}, {missing}]\n")
    out = tmp_path / "run"
    assert main([str(path), "--out", str(out), "--no-progress"]) == EXIT_GATE_FAILED
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc["variants"]) == {"ekf_no_vo"} and doc["passed"] is False
    assert doc["variant_errors"]["broken"].startswith("broken: exit code 3")
    assert "command not found: 'no_such_estimator_xyz'" in doc["variant_errors"]["missing"]
    text = capsys.readouterr().out
    assert "ERROR broken: exit code 3" in text and "Traceback" not in text
    assert "Variants without a result" in (out / "report.md").read_text()


@pytest.mark.parametrize(
    ("variant", "message"),
    [
        ('{name: ekf, command: "x", output: a.tum}', "not a built-in variant"),
        ('{name: e, command: "x {data}", output: a.tum}', "unknown placeholder {data}"),
        ('{name: e, command: "x", output: ../a.tum}', "expected a path inside {out}"),
        ('{name: e, command: "x", output: a.tum, speed: 2}', "unknown key"),
    ],
)
def test_bad_external_variant_is_a_config_error(variant, message) -> None:
    import yaml

    data = yaml.safe_load(CHEAP + f"variants: [ekf_no_vo, {variant}]\n")
    with pytest.raises(ConfigError, match=message.replace("{", r"\{").replace("}", r"\}").replace(".", r"\.")):
        scenario_from_dict(data)
