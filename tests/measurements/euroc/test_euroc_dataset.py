from __future__ import annotations

import numpy as np
import pytest

from measurements import BaroSample, GpsFix, GroundTruthTrack, ImuSample, RelativePose, so3
from measurements.euroc import dataset


def _records(n: int = 50):
    rng = np.random.default_rng(1)
    imu = [ImuSample(0.01 * (i + 1), rng.normal(size=3), rng.normal(size=3) - [0, 0, 9.81]) for i in range(n)]
    gps = [
        GpsFix(
            0.25 * i,
            0.25 * i + 0.1,
            40.437 + 1e-6 * i,
            -76.578 - 2e-6 * i,
            140.0 + 0.1 * i,
            rng.normal(size=3).round(4),
            1.5,
            3.0,
            12,
            0.1,
        )
        for i in range(n // 10)
    ]
    baro = [BaroSample(1 / 7 * i, 1 / 7 * i + 0.02, 99800.0 + i, 288.0) for i in range(n // 5)]
    m = 20
    R = np.array([so3.exp(rng.normal(size=3)) for _ in range(m)])
    gt = GroundTruthTrack(
        t_s=0.005 * np.arange(m),
        p_wb_m=rng.normal(size=(m, 3)),
        R_wb=R,
        v_w_m_s=rng.normal(size=(m, 3)),
        omega_b_rad_s=rng.normal(size=(m, 3)),
        f_b_m_s2=rng.normal(size=(m, 3)),
        b_g_rad_s=1e-4 * rng.normal(size=(m, 3)),
        b_a_m_s2=1e-3 * rng.normal(size=(m, 3)),
        origin_lat_deg=40.437,
        origin_lon_deg=-76.578,
        origin_height_m=140.0,
    )
    A = rng.normal(size=(6, 6))
    vo = [
        RelativePose(
            0.1 * i, 0.1 * (i + 1), so3.exp(0.01 * rng.normal(size=3)), rng.normal(size=3), A @ A.T * 1e-4, mode="ideal"
        )
        for i in range(5)
    ]
    return imu, gps, baro, gt, vo


def test_round_trip(tmp_path) -> None:
    imu, gps, baro, gt, vo = _records()
    dataset.write_imu(tmp_path, imu, {"rate_hz": 100})
    dataset.write_gps(tmp_path, gps, {"rate_hz": 4, "latency_s": 0.1})
    dataset.write_baro(tmp_path, baro, {"rate_hz": 7, "latency_s": 0.02})
    dataset.write_ground_truth(tmp_path, gt, {"rate_hz": 200})
    dataset.write_relative_poses(tmp_path, "ideal_vo0", vo, {"rate_hz": 10})
    dataset.write_camera_index(tmp_path, "cam0", np.array([0.1, 0.2]), {"rate_hz": 10})
    ds = dataset.read_dataset(tmp_path)
    assert ds.gps_reference == []  # a dataset without gps0_reference (older, or not simulated) reads as none
    dataset.write_gps(tmp_path, gps[::2], {"rate_hz": 4, "latency_s": 0.1}, folder="gps0_reference")
    ds = dataset.read_dataset(tmp_path)
    assert [f.t_s for f in ds.gps_reference] == pytest.approx([f.t_s for f in gps[::2]])
    assert [f.lat_deg for f in ds.gps_reference] == pytest.approx([f.lat_deg for f in gps[::2]], abs=1e-10)

    assert [s.t_s for s in ds.imu] == pytest.approx([s.t_s for s in imu], abs=1e-12)
    assert np.allclose([s.gyro_b_rad_s for s in ds.imu], [s.gyro_b_rad_s for s in imu], rtol=1e-9)
    assert np.allclose([s.accel_b_m_s2 for s in ds.imu], [s.accel_b_m_s2 for s in imu], rtol=1e-9)
    for a, b in zip(ds.gps, gps, strict=True):
        assert a.t_s == pytest.approx(b.t_s) and a.t_arrival_s == pytest.approx(b.t_arrival_s)
        assert a.lat_deg == pytest.approx(b.lat_deg, abs=1e-10) and a.num_sats == b.num_sats
        assert np.allclose(a.v_ned_m_s, b.v_ned_m_s, atol=1e-4)
    assert [b.t_arrival_s for b in ds.baro] == pytest.approx([b.t_arrival_s for b in baro])
    assert np.allclose(ds.ground_truth.R_wb, gt.R_wb, atol=1e-9)
    assert np.allclose(ds.ground_truth.p_wb_m, gt.p_wb_m, rtol=1e-9)
    assert np.allclose(ds.ground_truth.b_a_m_s2, gt.b_a_m_s2, rtol=1e-9)
    assert ds.ground_truth.origin_lat_deg == gt.origin_lat_deg
    for a, b in zip(ds.ideal_vo, vo, strict=True):
        assert np.allclose(a.R_c0c1, b.R_c0c1, atol=1e-9) and np.allclose(a.cov, b.cov, rtol=1e-8)
    assert ds.ideal_vo_drift == [] and ds.relative_poses("ideal_vo0") is ds.ideal_vo  # no ideal_vo1: none
    dataset.write_relative_poses(tmp_path, "ideal_vo1", vo[::-1][:1], {"rate_hz": 10, "latency_s": 0.05})
    ds = dataset.read_dataset(tmp_path)
    (drift,) = ds.relative_poses("ideal_vo1")
    assert drift.t_from_s == pytest.approx(vo[-1].t_from_s) and drift.arrival_s == pytest.approx(vo[-1].t_to_s + 0.05)
    assert np.allclose(drift.p_c0c1_m, vo[-1].p_c0c1_m) and len(ds.ideal_vo) == len(vo)
    with pytest.raises(dataset.DatasetError, match="not an ideal-VO folder"):
        ds.relative_poses("vo0")
    assert ds.camera_times_s == pytest.approx([0.1, 0.2])
    assert ds.sensor_yaml["gps0"]["latency_s"] == 0.1


def test_same_records_same_bytes(tmp_path) -> None:
    imu, *_ = _records()
    dataset.write_imu(tmp_path / "a", imu, {"rate_hz": 100})
    dataset.write_imu(tmp_path / "b", imu, {"rate_hz": 100})
    a = (tmp_path / "a/mav0/imu0/data.csv").read_bytes()
    assert a == (tmp_path / "b/mav0/imu0/data.csv").read_bytes()
    assert a.startswith(b"#timestamp [ns],w_RS_S_x")


def test_malformed_dataset_is_a_clear_error(tmp_path) -> None:
    with pytest.raises(dataset.DatasetError, match="not a dataset folder"):
        dataset.read_dataset(tmp_path)
    imu, *_ = _records()
    dataset.write_imu(tmp_path, imu, {})
    (tmp_path / "mav0" / "gps0").mkdir()
    with pytest.raises(dataset.DatasetError, match=r"gps0/data.csv: missing"):
        dataset.read_dataset(tmp_path)


def test_real_euroc_layout_without_gps_baro_and_with_17_truth_columns(tmp_path) -> None:
    """A real EuRoC MAV sequence has no gps0/baro0 and 17 ground-truth columns."""
    imu, _, _, gt, _ = _records()
    dataset.write_imu(tmp_path, imu, {})
    assert dataset.read_dataset(tmp_path).gps == [] and dataset.read_dataset(tmp_path).ground_truth is None
    dataset.write_ground_truth(tmp_path, gt, {})
    path = tmp_path / "mav0" / "state_groundtruth_estimate0" / "data.csv"
    rows = path.read_text().splitlines()
    path.write_text("\n".join(",".join(r.split(",")[:17]) for r in rows) + "\n")
    ds = dataset.read_dataset(tmp_path)
    assert ds.gps == [] and ds.baro == [] and len(ds.imu) == len(imu)
    np.testing.assert_allclose(ds.ground_truth.p_wb_m, gt.p_wb_m, atol=1e-8)
    assert np.isnan(ds.ground_truth.omega_b_rad_s).all()
