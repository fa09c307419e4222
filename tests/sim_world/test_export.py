"""Datasets from scenarios: same seed same bytes, another seed other noise but the same flight; the cache."""

from __future__ import annotations

import numpy as np

from measurements.euroc.dataset import read_dataset
from sim_world.export import ensure_dataset, main
from sim_world.spec import find_scenario, load_sim_spec, read_scenario_file

FILES = ("imu0", "gps0", "baro0", "state_groundtruth_estimate0", "ideal_vo0", "cam0")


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


def test_cache_hit_and_miss(tmp_path) -> None:
    spec = load_sim_spec(read_scenario_file(find_scenario("ci_low_altitude")))
    root, sim = ensure_dataset(spec, tmp_path)
    assert sim is not None and (root / "mav0").is_dir()
    again, sim2 = ensure_dataset(spec, tmp_path)
    assert again == root and sim2 is None
    other, sim3 = ensure_dataset(load_sim_spec(read_scenario_file(find_scenario("ci_low_altitude")), seed=9), tmp_path)
    assert other != root and sim3 is not None
