"""Datasets from scenarios (``python -m scenarios.export``, ``sim_world.export``): same seed same bytes, another
seed other noise but the same flight; the cache."""

from __future__ import annotations

import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from measurements.cli import EXIT_INTERRUPTED, EXIT_USAGE
from measurements.euroc.dataset import read_dataset
from scenarios.export import main
from scenarios.registry import load_world
from sim_world.export import ensure_dataset
from sim_world.simulate import _read_flight

FILES = ("imu0", "gps0", "gps0_reference", "baro0", "state_groundtruth_estimate0", "ideal_vo0", "ideal_vo1", "cam0")


def _export(tmp_path, name: str, seed: int):
    out = tmp_path / name
    assert main(["ci_low_altitude", "--out", str(out), "--seed", str(seed), "--no-progress"]) == 0
    return out


def test_same_seed_same_bytes_other_seed_other_noise(tmp_path) -> None:
    a, b, c = _export(tmp_path, "a", 3), _export(tmp_path, "b", 3), _export(tmp_path, "c", 4)
    for f in FILES:
        assert (a / "mav0" / f / "data.csv").read_bytes() == (b / "mav0" / f / "data.csv").read_bytes(), f
    assert (a / "scenario.yaml").read_bytes() == (b / "scenario.yaml").read_bytes()
    da, dc = read_dataset(a), read_dataset(c)
    assert np.array_equal(da.ground_truth.p_wb_m, dc.ground_truth.p_wb_m)  # the flight does not change
    imu_a = np.array([s.accel_b_m_s2 for s in da.imu])
    imu_c = np.array([s.accel_b_m_s2 for s in dc.imu])
    assert not np.allclose(imu_a, imu_c)  # the noise does
    assert not np.array_equal([f.lat_deg for f in da.gps], [f.lat_deg for f in dc.gps])


def test_dataset_layout_and_sensor_yaml(tmp_path) -> None:
    ds = read_dataset(_export(tmp_path, "a", 3))
    assert 95.0 <= 1.0 / np.median(np.diff([s.t_s for s in ds.imu])) <= 105.0
    assert np.median(np.diff([f.t_s for f in ds.gps])) == 0.25
    assert ds.sensor_yaml["cam0"]["intrinsics"][0] == 327.0 and ds.sensor_yaml["cam1"]["baseline_m"] == 0.41
    assert ds.sensor_yaml["imu0"]["gyroscope_noise_density"] > 0
    assert "origin" in ds.sensor_yaml["state_groundtruth_estimate0"]
    assert 1.0 / np.median(np.diff(ds.ground_truth.t_s)) >= 200.0


def test_outage_fixes_are_withheld_from_gps0_and_kept_in_gps0_reference(tmp_path) -> None:
    out = tmp_path / "outage"
    assert main(["ci_outage", "--out", str(out), "--no-progress"]) == 0  # GPS lost over [50, 90) s
    ds = read_dataset(out)
    t = np.array([f.t_s for f in ds.gps])
    t_ref = np.array([f.t_s for f in ds.gps_reference])
    assert not np.any((t >= 50.0) & (t < 90.0))
    assert np.count_nonzero((t_ref >= 50.0) & (t_ref < 90.0)) == 160  # 40 s at 4 Hz
    outside = np.isin(t_ref, t)
    assert np.array_equal(t_ref[outside], t)  # the same fixes outside the outage
    assert [f.lat_deg for f in ds.gps] == [f.lat_deg for f, o in zip(ds.gps_reference, outside, strict=True) if o]
    assert ds.sensor_yaml["gps0_reference"]["sensor_type"] == "gps_reference"


def test_cache_hit_and_miss(tmp_path) -> None:
    spec = load_world("ci_low_altitude")
    root, sim = ensure_dataset(spec, tmp_path)
    assert sim is not None and (root / "mav0").is_dir()
    again, sim2 = ensure_dataset(spec, tmp_path)
    assert again == root and sim2 is None
    other, sim3 = ensure_dataset(load_world("ci_low_altitude", seed=9), tmp_path)
    assert other != root and sim3 is not None


def test_bad_inputs_are_one_line_exit_2_and_a_bug_exit_3(tmp_path, monkeypatch, capsys) -> None:
    import scenarios.export

    binary, existing = tmp_path / "bin.yaml", tmp_path / "file"
    binary.write_bytes(bytes(range(256)))
    existing.write_text("")
    for argv, message in (
        ([str(binary), "--out", str(tmp_path / "o")], "not a text (UTF-8) file"),
        (["ci_low_altitude", "--out", str(existing)], "is an existing file"),
        (["a" * 5000, "--out", str(tmp_path / "o")], "unknown scenario"),
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert message in err and len(err.strip().splitlines()) == 1, err

    def broken(spec, progress=False, **_):
        raise RuntimeError("boom")

    monkeypatch.setattr(scenarios.export, "simulate", broken)
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    assert main(["ci_low_altitude", "--out", str(tmp_path / "o"), "--no-progress"]) == 3
    assert "internal error: RuntimeError: boom (traceback in" in capsys.readouterr().err


def test_other_seeds_reuse_the_flight_and_get_the_same_bytes(tmp_path) -> None:
    spec4 = load_world("ci_outage", seed=4)
    ensure_dataset(load_world("ci_outage", seed=3), tmp_path / "datasets")
    (flight,) = (tmp_path / "flights").glob("*.flight")
    root, sim = ensure_dataset(spec4, tmp_path / "datasets")  # flies nothing: the seed-3 flight is reused
    assert list((tmp_path / "flights").glob("*.flight")) == [flight] and sim is not None
    fresh = tmp_path / "fresh"
    assert main(["ci_outage", "--out", str(fresh), "--seed", "4", "--no-progress"]) == 0  # flown anew
    for f in FILES:
        assert (root / "mav0" / f / "data.csv").read_bytes() == (fresh / "mav0" / f / "data.csv").read_bytes(), f


def test_a_damaged_flight_cache_entry_is_flown_again(tmp_path, capsys) -> None:
    spec = load_world("ci_outage", seed=3)
    first, _ = ensure_dataset(spec, tmp_path / "datasets")
    (flight,) = (tmp_path / "flights").glob("*.flight")
    data = bytearray(flight.read_bytes())
    data[len(data) // 2] ^= 0xFF  # one altered byte in the pickle: never unpickled
    flight.write_bytes(bytes(data))
    shutil.rmtree(first)
    again, sim = ensure_dataset(spec, tmp_path / "datasets")
    assert sim is not None and "flight cache" in capsys.readouterr().err
    assert _read_flight(flight) is not None  # replaced by a sound entry
    for f in FILES:
        assert (again / "mav0" / f / "data.csv").is_file()


@pytest.mark.parametrize("after_s", [0.6, 1.5])
def test_ctrl_c_while_the_export_loads_is_one_line_and_130(tmp_path, after_s: float) -> None:
    """The simulator's modules take a second or two to import: a Ctrl-C then is the one line, not a traceback."""
    root = Path(__file__).resolve().parents[2]
    p = subprocess.Popen(
        [sys.executable, "-m", "scenarios.export", "ci_outage", "--out", str(tmp_path / "ds"), "--no-progress"],
        cwd=root,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(after_s)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == EXIT_INTERRUPTED and err.strip() == "python -m scenarios.export: interrupted", err
    assert not (tmp_path / "ds").exists()


def test_an_existing_bag_is_refused_before_anything_is_simulated(tmp_path, capsys, monkeypatch) -> None:
    import scenarios.export as export

    (tmp_path / "ci_outage").mkdir()  # where the ROS 2 bag of ci_outage would go
    monkeypatch.setattr(export, "simulate", lambda *a, **k: pytest.fail("simulated before the check"))
    assert export.main(["ci_outage", "--format", "rosbag2", "--out", str(tmp_path)]) == EXIT_USAGE
    assert capsys.readouterr().err.strip() == f"error: {tmp_path / 'ci_outage'}: exists (a bag is never overwritten)"
