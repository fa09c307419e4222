"""``python -m scenarios.bench_simulation``: the simulator's benchmark, by scenario name or file (no timing
is asserted)."""

from __future__ import annotations

from scenarios.bench_simulation import main

SHORT = (
    "name: short\nmission:\n  preset: ci_low_altitude\n  segments: [{type: rest, duration_s: 3.0},"
    " {type: takeoff, height_agl_m: 5.0, hold_s: 1.0}, {type: landing}, {type: rest, duration_s: 1.0}]\n"
    "variants: [ekf_no_vo]\n"
)


def test_a_scenario_file_is_simulated_and_reported(tmp_path, capsys) -> None:
    path = tmp_path / "short.yaml"
    path.write_text(SHORT)
    assert main([str(path), "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"{path}: ") and "median" in out and "tracking: position RMSE" in out


def test_an_unknown_scenario_is_one_line_and_exit_2(capsys) -> None:
    assert main(["nope"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: unknown scenario 'nope'; known scenarios: ") and len(err.strip().splitlines()) == 1


def test_render_only_streams_every_camera_frame(tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)  # the dataset it renders from goes to ./.cache
    (tmp_path / "short.yaml").write_text(SHORT)
    assert main(["short.yaml", "--repeats", "1", "--render"]) == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    assert line.startswith("  render only (stream): ") and "pairs/s" in line
    n_frames = int(line.split("): ")[1].split()[0])
    (index,) = (tmp_path / ".cache" / "datasets").glob("short-*/mav0/cam0/data.csv")
    assert n_frames == len(index.read_text().splitlines()) - 1  # the frames the dataset lists, below its header
