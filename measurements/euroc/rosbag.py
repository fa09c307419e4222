"""A dataset folder as a ROS 1 or ROS 2 bag (the ``rosbags`` library: pure Python, no ROS install).

Topics (names as a VINS-Fusion or OpenVINS EuRoC config expects them, ``imu0`` / ``cam0`` / ``cam1``):

| topic | type | from |
|---|---|---|
| ``/imu0`` | sensor_msgs/Imu (no orientation: covariance[0] = -1) | imu0/data.csv |
| ``/cam0/image_raw``, ``/cam1/image_raw`` | sensor_msgs/Image, mono8 | cam0, cam1 PNGs |
| ``/cam0/camera_info``, ``/cam1/camera_info`` | sensor_msgs/CameraInfo (rectified, P: baseline) | sensor.yaml |
| ``/gps`` | sensor_msgs/NavSatFix (VINS-Fusion's global fusion topic) | gps0/data.csv |
| ``/baro0/pressure`` | sensor_msgs/FluidPressure | baro0/data.csv |
| ``/ground_truth/odometry`` | nav_msgs/Odometry (world ENU; twist in the body) | state_groundtruth_estimate0 |

Header stamps are the sensor clock's measurement times (the CSVs' integer nanoseconds, exact); a message's bag
time is its arrival time (measurement time plus the ``latency_s`` of the sensor.yaml). The NavSatFix
covariance is diagonal in ENU from the receiver's reported accuracy: (h_acc², h_acc², v_acc²) m²,
``COVARIANCE_TYPE_DIAGONAL_KNOWN``. The IMU covariances are the Kalibr densities as discrete variances
(density² x rate). Frame ids: ``imu0``, ``cam0``, ``cam1``, ``gps0``, ``baro0``, ``world``.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Literal

import numpy as np

from measurements import so3
from measurements.euroc.calibration import load_yaml, read_stereo
from measurements.euroc.dataset import Dataset, read_dataset

BagFormat = Literal["rosbag1", "rosbag2"]
TOPICS = {
    "imu": "/imu0",
    "cam0": "/cam0/image_raw",
    "cam1": "/cam1/image_raw",
    "info0": "/cam0/camera_info",
    "info1": "/cam1/camera_info",
    "gps": "/gps",
    "baro": "/baro0/pressure",
    "truth": "/ground_truth/odometry",
}
MSGTYPES = {
    "imu": "sensor_msgs/msg/Imu",
    "cam0": "sensor_msgs/msg/Image",
    "cam1": "sensor_msgs/msg/Image",
    "info0": "sensor_msgs/msg/CameraInfo",
    "info1": "sensor_msgs/msg/CameraInfo",
    "gps": "sensor_msgs/msg/NavSatFix",
    "baro": "sensor_msgs/msg/FluidPressure",
    "truth": "nav_msgs/msg/Odometry",
}


def bag_path(out_dir: str | Path, name: str, fmt: BagFormat) -> Path:
    """Where :func:`write_bag` puts the bag: ``out_dir/<name>.bag`` (ROS 1) or the folder ``out_dir/<name>``."""
    return Path(out_dir) / (f"{name}.bag" if fmt == "rosbag1" else name)


def typestore(fmt: BagFormat):
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS1_NOETIC if fmt == "rosbag1" else Stores.ROS2_HUMBLE)


def write_bag(dataset_dir: str | Path, path: str | Path, fmt: BagFormat) -> dict[str, int]:
    """Write every stream of the dataset folder as a bag at ``path``; returns the message count per topic."""
    if fmt not in ("rosbag1", "rosbag2"):
        raise ValueError(f"format {fmt!r}: expected rosbag1 or rosbag2")
    ds = read_dataset(dataset_dir)
    ts = typestore(fmt)
    path = Path(path)
    if path.exists():
        raise FileExistsError(f"{path}: exists (a bag is never overwritten)")
    if fmt == "rosbag1":
        from rosbags.rosbag1 import Writer

        writer = Writer(path)
    else:
        from rosbags.rosbag2 import Writer

        writer = Writer(path, version=8)
    counts: dict[str, int] = {}
    with writer:
        conns: dict[str, Any] = {}
        for key, t_bag_ns, msg in _messages(ds, Path(dataset_dir), ts, fmt):
            if key not in conns:
                conns[key] = writer.add_connection(TOPICS[key], MSGTYPES[key], typestore=ts)
            data = ts.serialize_ros1(msg, MSGTYPES[key]) if fmt == "rosbag1" else ts.serialize_cdr(msg, MSGTYPES[key])
            writer.write(conns[key], int(t_bag_ns), data)
            counts[TOPICS[key]] = counts.get(TOPICS[key], 0) + 1
    return counts


def _messages(ds: Dataset, root: Path, ts, fmt: BagFormat) -> Iterator[tuple[str, int, Any]]:
    """(topic key, bag time [ns], message) in bag-time order: the streams, each in order, merged lazily."""
    return heapq.merge(*_streams(ds, root, ts, fmt), key=lambda r: r[1])


def _stamps(path: Path) -> list[int]:
    """The integer-ns first column of a CSV (exact)."""
    if not path.is_file():
        return []
    with path.open() as f:
        return [int(line.split(",", 1)[0]) for line in f if line.strip() and not line.startswith("#")]


def _streams(ds: Dataset, root: Path, ts, fmt: BagFormat) -> list[Iterator[tuple[str, int, Any]]]:
    """One generator per stream, each in bag-time order."""
    T = ts.types
    m = root / "mav0"
    ros1 = fmt == "rosbag1"

    def header(t_ns: int, frame: str, i: int):
        stamp = T["builtin_interfaces/msg/Time"](sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000)
        if ros1:
            return T["std_msgs/msg/Header"](seq=i, stamp=stamp, frame_id=frame)
        return T["std_msgs/msg/Header"](stamp=stamp, frame_id=frame)

    def vec3(v) -> Any:
        return T["geometry_msgs/msg/Vector3"](x=float(v[0]), y=float(v[1]), z=float(v[2]))

    def latency_ns(sensor: str) -> int:
        return round(float(ds.sensor_yaml.get(sensor, {}).get("latency_s", 0.0)) * 1e9)

    def imu() -> Iterator[tuple[str, int, Any]]:
        y = ds.sensor_yaml.get("imu0", {})
        rate = float(y.get("rate_hz", 0.0) or 0.0)
        cov_g = np.diag([float(y.get("gyroscope_noise_density", 0.0)) ** 2 * rate] * 3).ravel()
        cov_a = np.diag([float(y.get("accelerometer_noise_density", 0.0)) ** 2 * rate] * 3).ravel()
        no_orientation = np.zeros(9)
        no_orientation[0] = -1.0
        q0 = T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0)
        for i, (t_ns, s) in enumerate(zip(_stamps(m / "imu0" / "data.csv"), ds.imu, strict=True)):
            msg = T["sensor_msgs/msg/Imu"](
                header=header(t_ns, "imu0", i), orientation=q0, orientation_covariance=no_orientation,
                angular_velocity=vec3(s.gyro_b_rad_s), angular_velocity_covariance=cov_g,
                linear_acceleration=vec3(s.accel_b_m_s2), linear_acceleration_covariance=cov_a,
            )  # fmt: skip
            yield "imu", t_ns, msg

    def gps() -> Iterator[tuple[str, int, Any]]:
        lat = latency_ns("gps0")
        status = T["sensor_msgs/msg/NavSatStatus"](status=0, service=1)  # STATUS_FIX, SERVICE_GPS
        for i, (t_ns, f) in enumerate(zip(_stamps(m / "gps0" / "data.csv"), ds.gps, strict=True)):
            msg = T["sensor_msgs/msg/NavSatFix"](
                header=header(t_ns, "gps0", i), status=status, latitude=float(f.lat_deg),
                longitude=float(f.lon_deg), altitude=float(f.height_m),
                position_covariance=np.diag([f.h_acc_m**2, f.h_acc_m**2, f.v_acc_m**2]).ravel(),
                position_covariance_type=2,  # COVARIANCE_TYPE_DIAGONAL_KNOWN
            )  # fmt: skip
            yield "gps", t_ns + lat, msg

    def baro() -> Iterator[tuple[str, int, Any]]:
        lat = latency_ns("baro0")
        for i, (t_ns, b) in enumerate(zip(_stamps(m / "baro0" / "data.csv"), ds.baro, strict=True)):
            hdr = header(t_ns, "baro0", i)
            yield (
                "baro",
                t_ns + lat,
                T["sensor_msgs/msg/FluidPressure"](header=hdr, fluid_pressure=b.pressure_pa, variance=0.0),
            )

    def truth() -> Iterator[tuple[str, int, Any]]:
        gt = ds.ground_truth
        if gt is None:
            return
        q = so3.quat_xyzw_from_R(gt.R_wb).reshape(-1, 4)
        v_b = np.einsum("nji,nj->ni", gt.R_wb, gt.v_w_m_s)  # the twist is in the child (body) frame
        w_b = np.nan_to_num(gt.omega_b_rad_s)
        zero36 = np.zeros(36)
        for i, t_ns in enumerate(_stamps(m / "state_groundtruth_estimate0" / "data.csv")):
            p, qi = gt.p_wb_m[i], q[i]
            pose = T["geometry_msgs/msg/Pose"](
                position=T["geometry_msgs/msg/Point"](x=float(p[0]), y=float(p[1]), z=float(p[2])),
                orientation=T["geometry_msgs/msg/Quaternion"](**dict(zip("xyzw", map(float, qi), strict=True))),
            )  # fmt: skip
            twist = T["geometry_msgs/msg/Twist"](linear=vec3(v_b[i]), angular=vec3(w_b[i]))
            msg = T["nav_msgs/msg/Odometry"](
                header=header(t_ns, "world", i), child_frame_id="imu0",
                pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=zero36),
                twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=zero36),
            )  # fmt: skip
            yield "truth", t_ns, msg

    return [imu(), gps(), baro(), truth(), _camera_stream(m, root, T, header, ros1)]


def _camera_stream(m: Path, root: Path, T, header, ros1: bool) -> Iterator[tuple[str, int, Any]]:
    """Image and CameraInfo per stereo frame whose PNGs are in the folder (hardware-triggered: one stamp)."""
    import cv2

    csv = m / "cam0" / "data.csv"
    if not csv.is_file():
        return
    rows = [ln.split(",") for ln in csv.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    rows = [(int(s), n.strip()) for s, n in rows if (m / "cam0" / "data" / n.strip()).is_file()]
    if not rows:
        return
    calib, _ = read_stereo(root)
    lat = round(float(load_yaml(m / "cam0" / "sensor.yaml").get("latency_s", 0.0)) * 1e9)
    for i, (t_ns, name) in enumerate(rows):
        for c in (0, 1):
            img = cv2.imread(str(m / f"cam{c}" / "data" / name), cv2.IMREAD_GRAYSCALE)
            if img is None:
                raise FileNotFoundError(f"{m / f'cam{c}' / 'data' / name}: unreadable")
            h, w = img.shape
            msg = T["sensor_msgs/msg/Image"](
                header=header(t_ns, f"cam{c}", i), height=h, width=w, encoding="mono8", is_bigendian=0, step=w,
                data=np.ascontiguousarray(img).ravel(),
            )  # fmt: skip
            yield f"cam{c}", t_ns + lat, msg
            yield f"info{c}", t_ns + lat, _camera_info(T, header(t_ns, f"cam{c}", i), calib, c, ros1)


def _camera_info(T, hdr, calib, index: int, ros1: bool):
    """Rectified pinhole: no distortion, R = I, P = [K | -fx * baseline * index] (ROS convention)."""
    K = calib.K
    P = np.zeros((3, 4))
    P[:, :3] = K
    P[0, 3] = -calib.fx_px * calib.baseline_m * index
    roi = T["sensor_msgs/msg/RegionOfInterest"](x_offset=0, y_offset=0, height=0, width=0, do_rectify=False)
    arrays = {"D": np.zeros(5), "K": K.ravel(), "R": np.eye(3).ravel(), "P": P.ravel()}
    if not ros1:
        arrays = {k.lower(): v for k, v in arrays.items()}
    return T["sensor_msgs/msg/CameraInfo"](
        header=hdr, height=calib.height_px, width=calib.width_px, distortion_model="plumb_bob", binning_x=0,
        binning_y=0, roi=roi, **arrays,
    )  # fmt: skip
