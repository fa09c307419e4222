"""The runner's command line: listing, bad usage (exit 2), a cheap end-to-end run, gate failure (exit 1)."""

from __future__ import annotations

import json

import pytest
from cheap_scenario import CHEAP

from scenarios.run import EXIT_GATE_FAILED, EXIT_INTERNAL, EXIT_OK, EXIT_USAGE, main


def test_list(capsys) -> None:
    assert main(["--list"]) == EXIT_OK
    out = capsys.readouterr().out
    assert "gps_outage_500s" in out and "Table 2" in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["nope"], "unknown scenario 'nope'; known scenarios:"),
        ([], "name a scenario"),
        (["ci_outage", "--variants", "ekf,kalman"], "--variants"),
    ],
)
def test_bad_usage_exits_2(argv, message, capsys) -> None:
    assert main(argv) == EXIT_USAGE
    assert message in capsys.readouterr().err


def test_bad_flag_exits_2(capsys) -> None:
    with pytest.raises(SystemExit) as e:
        main(["ci_outage", "--frobnicate"])
    assert e.value.code == EXIT_USAGE


def test_malformed_file_exits_2(tmp_path, capsys) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(CHEAP + "sensors: {gps: {rate_hz: -4}}\n")
    assert main([str(path)]) == EXIT_USAGE
    assert "sensors.gps.rate_hz" in capsys.readouterr().err


def test_end_to_end_without_images_and_gate_failure(tmp_path, capsys) -> None:
    path = tmp_path / "cheap.yaml"
    gates = (
        "gates:\n"
        "  - {variant: ekf_ideal_vo, window: gps_outage, metric: rmse_m.x, threshold: 50.0}\n"
        "  - {variant: ekf_no_vo, window: full, metric: rmse_m.z, threshold: 1.0e-6}\n"
    )
    path.write_text(CHEAP + "variants: [ekf_no_vo, ekf_ideal_vo, ekf_ideal_vo_drift]\n" + gates)
    out = tmp_path / "run"
    rc = main([str(path), "--out", str(out), "--no-progress", "--rerun"])
    text = capsys.readouterr().out
    assert rc == EXIT_GATE_FAILED
    assert "FAIL ekf_no_vo/full rmse_m.z" in text
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc) >= {"scenario", "seed", "wall_s", "passed", "variants", "gates"}
    assert doc["passed"] is False and [g["passed"] for g in doc["gates"]] == [True, False]
    w = doc["variants"]["ekf_ideal_vo"]["windows"]
    assert set(w) == {"full", "gps_outage"} and (w["gps_outage"]["t0"], w["gps_outage"]["t1"]) == (40.0, 60.0)
    for key in ("rmse_m", "ate_rmse_m", "nees_pos_mean", "within_3sigma"):
        assert key in w["full"]
    assert doc["variants"]["ekf_no_vo"]["timing"]["ekf_us_per_imu_median"] > 0
    tracks = ("ekf_no_vo.tum", "ekf_ideal_vo.tum", "ekf_ideal_vo_drift.tum")
    for f in ("report.md", "ground_truth.tum", *tracks, "run.rrd"):
        assert (out / f).is_file(), f
    # the drifting ideal VO is its own stream (mav0/ideal_vo1), fused by its own row: another estimate
    assert (out / "ekf_ideal_vo_drift.tum").read_bytes() != (out / "ekf_ideal_vo.tum").read_bytes()
    assert "ekf_ideal_vo_drift" in doc["variants"] and "ekf_ideal_vo_drift" in (out / "report.md").read_text()
    assert any((out / "plots").glob("*.png"))


def test_no_gl_is_a_clear_error_not_a_traceback(tmp_path, monkeypatch, capsys) -> None:
    path = tmp_path / "cheap.yaml"
    path.write_text(CHEAP + "variants: [ekf]\n")
    monkeypatch.setenv("MUJOCO_GL", "glfw")  # the render worker is a fresh process: it cannot get a GL context
    assert main([str(path), "--out", str(tmp_path / "run"), "--no-progress"]) == EXIT_USAGE
    err = capsys.readouterr().err
    assert "libegl1" in err and "Traceback" not in err


def test_bad_inputs_are_one_line_and_exit_2_before_any_simulation(tmp_path, capsys) -> None:
    binary, mission, existing = tmp_path / "bin.yaml", tmp_path / "m.yaml", tmp_path / "file"
    binary.write_bytes(bytes(range(256)))
    mission.write_text('name: m\nmission: "ci_outage"\n')
    existing.write_text("")
    cases = [
        ([str(binary)], "not a text (UTF-8) file"),
        ([str(mission)], "mission: expected a mapping"),
        (["a" * 5000], "unknown scenario 'aaaa"),
        (["../scenarios/ci_outage"], "no such scenario file"),
        (["ci_outage", "--out", str(existing)], "is an existing file"),
    ]
    for argv, message in cases:
        assert main(argv) == EXIT_USAGE, argv
        err = capsys.readouterr().err
        assert message in err and len(err.strip().splitlines()) == 1, err


def test_an_internal_error_is_exit_3_with_one_line_naming_the_log(tmp_path, monkeypatch, capsys) -> None:
    import scenarios.runner

    def broken(scenario, options):
        raise ZeroDivisionError("a bug deep inside\nsecond line")

    monkeypatch.setattr(scenarios.runner, "run_scenario", broken)
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    assert main(["ci_outage", "--no-progress"]) == EXIT_INTERNAL
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "internal error: ZeroDivisionError: a bug deep inside (traceback in" in err
    log = next(tmp_path.glob("mavfusion-*.log"))
    assert "Traceback" in log.read_text() and str(log) in err


def test_the_summary_reports_long_imu_gaps(tmp_path) -> None:
    from scenarios.runner import _summary

    window = {"rmse_m": {"x": 1.0, "y": 1.0, "z": 1.0}, "nees_pos_mean": 3.0}
    doc = {
        "scenario": "s", "seed": 1, "wall_s": 1.0, "passed": True, "gates": [],
        "variants": {"ekf_no_vo": {"windows": {"full": window}, "counters": {"imu_gap_long": 2, "imu_nan": 300}}},
    }  # fmt: skip
    assert "WARNING ekf_no_vo: 2 IMU gap(s) over imu.max_gap_s bridged blind (imu_gap_long)" in _summary(
        tmp_path, doc, {}
    )
