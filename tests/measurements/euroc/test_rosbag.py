"""ROS bags of ci_outage (``--format rosbag2``, and ROS 1 from the same folder), read back with rosbags: every
topic, its rate and stamps, and every message against the EuRoC export (exact where it is the same data)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest
from rosbags.highlevel import AnyReader

from measurements import so3
from measurements.euroc.calibration import read_stereo
from measurements.euroc.dataset import read_dataset
from measurements.euroc.rosbag import TOPICS, typestore, write_bag
from scenarios.export import main

FRAMES = 3  # images for a few frames only (the other streams whole)


@pytest.fixture(scope="module")
def exports(tmp_path_factory) -> tuple[Path, dict[str, Path]]:
    d = tmp_path_factory.mktemp("bags")
    common = ["ci_outage", "--images", "--frames", str(FRAMES), "--no-progress"]
    assert main([*common, "--out", str(d / "euroc")]) == 0
    assert main([*common, "--format", "rosbag2", "--out", str(d / "ros2")]) == 0
    bags = {"rosbag2": d / "ros2" / "ci_outage", "rosbag1": d / "ci_outage.bag"}
    write_bag(d / "euroc", bags["rosbag1"], "rosbag1")  # the library path, from the EuRoC folder
    return d / "euroc", bags


def _read(path: Path, fmt: str) -> dict[str, list[tuple[int, object]]]:
    out: dict[str, list[tuple[int, object]]] = {}
    with AnyReader([path], default_typestore=typestore(fmt)) as reader:
        for conn, t_bag, raw in reader.messages():
            out.setdefault(conn.topic, []).append((t_bag, reader.deserialize(raw, conn.msgtype)))
    return out


def _ns(h) -> int:
    return h.stamp.sec * 1_000_000_000 + h.stamp.nanosec


def _csv_ns(path: Path) -> list[int]:
    return [int(ln.split(",", 1)[0]) for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]


@pytest.mark.parametrize("fmt", ["rosbag2", "rosbag1"])
def test_bag_matches_the_euroc_export(exports, fmt) -> None:
    root, bags = exports
    ds, m = read_dataset(root), root / "mav0"
    topics = _read(bags[fmt], fmt)
    assert set(topics) == set(TOPICS.values())
    stamps = {t: [_ns(msg.header) for _, msg in v] for t, v in topics.items()}

    # stamps: the sensor clock's, exact; bag time: arrival (plus the sensor's latency); rates
    lat = {s: round(ds.sensor_yaml[s].get("latency_s", 0.0) * 1e9) for s in ("gps0", "baro0")}
    for topic, csv, latency, rate_hz in (
        ("/imu0", "imu0", 0, 100.0),
        ("/gps", "gps0", lat["gps0"], 4.0),
        ("/baro0/pressure", "baro0", lat["baro0"], ds.sensor_yaml["baro0"]["rate_hz"]),
        ("/ground_truth/odometry", "state_groundtruth_estimate0", 0, 200.0),
    ):
        assert stamps[topic] == _csv_ns(m / csv / "data.csv"), topic
        assert [t for t, _ in topics[topic]] == [s + latency for s in stamps[topic]], topic
        assert np.median(np.diff(stamps[topic])) == pytest.approx(1e9 / rate_hz, rel=1e-3), topic
    cam_ns = _csv_ns(m / "cam0" / "data.csv")
    assert len(cam_ns) == FRAMES and all(stamps[t] == cam_ns for t in TOPICS.values() if "/cam" in t)
    assert np.median(np.diff(cam_ns)) == pytest.approx(1e8)  # 10 Hz

    # every message, exact where it is the same data
    for (_, msg), s in zip(topics["/imu0"], ds.imu, strict=True):
        w, a = msg.angular_velocity, msg.linear_acceleration
        assert [w.x, w.y, w.z] == list(s.gyro_b_rad_s) and [a.x, a.y, a.z] == list(s.accel_b_m_s2)
        assert msg.header.frame_id == "imu0" and msg.orientation_covariance[0] == -1.0
    for (_, msg), f in zip(topics["/gps"], ds.gps, strict=True):
        assert (msg.latitude, msg.longitude, msg.altitude) == (f.lat_deg, f.lon_deg, f.height_m)
        assert list(msg.position_covariance[[0, 4, 8]]) == [f.h_acc_m**2, f.h_acc_m**2, f.v_acc_m**2]
        assert msg.position_covariance_type == 2
    assert [msg.fluid_pressure for _, msg in topics["/baro0/pressure"]] == [b.pressure_pa for b in ds.baro]
    gt = ds.ground_truth
    q = so3.quat_xyzw_from_R(gt.R_wb)
    for i, (_, msg) in enumerate(topics["/ground_truth/odometry"]):
        p, o = msg.pose.pose.position, msg.pose.pose.orientation
        assert [p.x, p.y, p.z] == list(gt.p_wb_m[i]) and [o.x, o.y, o.z, o.w] == list(q[i])
    v = topics["/ground_truth/odometry"][100][1].twist.twist.linear
    np.testing.assert_allclose(gt.R_wb[100] @ [v.x, v.y, v.z], gt.v_w_m_s[100], atol=1e-12)  # body twist
    calib, _ = read_stereo(root)
    for c in (0, 1):
        for (_, msg), t_ns in zip(topics[f"/cam{c}/image_raw"], cam_ns, strict=True):
            png = cv2.imread(str(m / f"cam{c}" / "data" / f"{t_ns}.png"), cv2.IMREAD_GRAYSCALE)
            assert msg.encoding == "mono8" and (msg.height, msg.width) == png.shape
            assert msg.data.tobytes() == png.tobytes()  # byte for byte
        info = topics[f"/cam{c}/camera_info"][0][1]
        K, P = (info.K, info.P) if fmt == "rosbag1" else (info.k, info.p)
        assert list(K) == list(calib.K.ravel()) and P[3] == pytest.approx(-calib.fx_px * calib.baseline_m * c)
