"""A dataset folder's calibration from its ``sensor.yaml`` files: what an estimator needs to know of the rig.

- ``imu0/sensor.yaml``: Kalibr noise (``gyroscope_noise_density`` rad/s/sqrt(Hz), ``gyroscope_random_walk``
  rad/s^2/sqrt(Hz), ``accelerometer_noise_density`` m/s^2/sqrt(Hz), ``accelerometer_random_walk``
  m/s^3/sqrt(Hz)); its ``T_BS`` must be the identity (the body frame is the IMU frame, as in EuRoC).
- ``cam0``/``cam1/sensor.yaml``: ``T_BS`` (camera in body, row-major 4x4), ``resolution``, ``intrinsics``
  (fx, fy, cx, cy), ``distortion_model`` / ``distortion_coefficients``; ours also state ``baseline_m`` (the
  pair is already rectified). A real EuRoC pair (radtan distortion, two extrinsics) is rectified here
  (:class:`Rectification`): the calibration then describes the rectified left camera.
- ``gps0/sensor.yaml``: ``t_bg_m``, the antenna in body FRD (the paper's t_ig), where the folder has GPS.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from measurements import StereoCalibration

KALIBR_KEYS = (
    "gyroscope_noise_density",
    "gyroscope_random_walk",
    "accelerometer_noise_density",
    "accelerometer_random_walk",
)


class CalibrationError(ValueError):
    """A sensor.yaml that lacks a key or holds a malformed value (the message names the file and key)."""


@dataclass(frozen=True)
class KalibrImuNoise:
    """IMU noise as Kalibr states it (continuous time, measured at rest)."""

    gyroscope_noise_density: float  # rad/s/sqrt(Hz)
    gyroscope_random_walk: float  # rad/s^2/sqrt(Hz)
    accelerometer_noise_density: float  # m/s^2/sqrt(Hz)
    accelerometer_random_walk: float  # m/s^3/sqrt(Hz)


@dataclass(frozen=True)
class Rectification:
    """Undistort-and-rectify maps of a raw stereo pair (``cv2.stereoRectify``, zero-disparity, alpha 0)."""

    map_left: tuple[np.ndarray, np.ndarray]
    map_right: tuple[np.ndarray, np.ndarray]


@dataclass(frozen=True)
class DatasetCalibration:
    """Everything the estimator takes from the folder; ``None`` where the folder has no such sensor."""

    stereo: StereoCalibration | None  # the (rectified) left camera and the baseline
    rectification: Rectification | None  # None: the images are already rectified
    imu_noise: KalibrImuNoise | None
    t_bg_m: np.ndarray | None  # (3,) GPS antenna in body FRD
    has_gps: bool
    has_baro: bool


def load_yaml(path: Path) -> dict[str, Any]:
    """A sensor.yaml as a mapping (``{}`` when the file is missing); a malformed file is a CalibrationError."""
    if not path.is_file():
        return {}
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise CalibrationError(f"{path}: not valid YAML ({str(e).splitlines()[0]})") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise CalibrationError(f"{path}: expected a mapping, got {type(data).__name__}")
    return data


def T_BS(meta: dict, path: Path) -> np.ndarray:
    """The ``T_BS`` 4x4 of a sensor.yaml (sensor pose in the body frame)."""
    try:
        return np.asarray(meta["T_BS"]["data"], dtype=float).reshape(4, 4)
    except (KeyError, TypeError, ValueError) as e:
        raise CalibrationError(f"{path}: T_BS: expected a 4x4 'data' list ({e})") from None


def read_calibration(dataset_dir: str | Path) -> DatasetCalibration:
    """The calibration of the dataset folder ``dataset_dir`` (its ``mav0/*/sensor.yaml`` files)."""
    m = Path(dataset_dir) / "mav0"
    has_cam = (m / "cam0" / "sensor.yaml").is_file()
    stereo, rect = read_stereo(dataset_dir) if has_cam else (None, None)
    gps_path = m / "gps0" / "sensor.yaml"
    gps = load_yaml(gps_path)
    t_bg = None
    if "t_bg_m" in gps:
        t_bg = np.asarray(gps["t_bg_m"], dtype=float)
        if t_bg.shape != (3,) or not np.isfinite(t_bg).all():
            raise CalibrationError(f"{gps_path}: t_bg_m: expected 3 finite numbers, got {gps['t_bg_m']!r}")
    return DatasetCalibration(
        stereo, rect, read_imu_noise(dataset_dir), t_bg, (m / "gps0" / "data.csv").is_file(),
        (m / "baro0" / "data.csv").is_file(),
    )  # fmt: skip


def read_imu_noise(dataset_dir: str | Path) -> KalibrImuNoise | None:
    """Kalibr noise of ``imu0/sensor.yaml`` (None when the file states none of it); checks ``T_BS`` = I."""
    path = Path(dataset_dir) / "mav0" / "imu0" / "sensor.yaml"
    meta = load_yaml(path)
    if "T_BS" in meta and not np.allclose(T_BS(meta, path), np.eye(4), atol=1e-9):
        raise CalibrationError(f"{path}: T_BS: expected the identity (the body frame is the IMU frame)")
    present = [k for k in KALIBR_KEYS if k in meta]
    if not present:
        return None
    if len(present) < len(KALIBR_KEYS):
        missing = next(k for k in KALIBR_KEYS if k not in meta)
        raise CalibrationError(f"{path}: missing key '{missing}' (Kalibr IMU noise needs all four)")
    values = {}
    for k in KALIBR_KEYS:
        v = meta[k]
        if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v) or v <= 0:
            raise CalibrationError(f"{path}: {k}: expected a positive number, got {v!r}")
        values[k] = float(v)
    return KalibrImuNoise(**values)


def read_stereo(dataset_dir: str | Path) -> tuple[StereoCalibration, Rectification | None]:
    """The left camera's calibration (rectified) and, for a raw pair, the maps that rectify its images."""
    cam0 = Path(dataset_dir) / "mav0" / "cam0" / "sensor.yaml"
    if not cam0.is_file():
        raise FileNotFoundError(f"{cam0}: missing (expected an EuRoC dataset folder)")
    meta = load_yaml(cam0)
    for key in ("resolution", "intrinsics"):
        if key not in meta:
            raise CalibrationError(f"{cam0}: missing key '{key}'")
    T_bc = T_BS(meta, cam0)
    (w, h), (fx, fy, cx, cy) = meta["resolution"], meta["intrinsics"]
    distorted = any(float(v) != 0.0 for v in meta.get("distortion_coefficients", []) or [])
    if "baseline_m" in meta and not distorted:
        calib = StereoCalibration(
            int(w), int(h), float(fx), float(fy), float(cx), float(cy), float(meta["baseline_m"]), T_bc
        )
        return calib, None
    cam1 = cam0.parents[1] / "cam1" / "sensor.yaml"
    meta1 = load_yaml(cam1)
    T_bc1 = T_BS(meta1, cam1)
    T_c0c1 = np.linalg.inv(T_bc) @ T_bc1
    if (
        not distorted
        and np.allclose(T_c0c1[:3, :3], np.eye(3), atol=1e-9)
        and meta1.get("intrinsics") == meta["intrinsics"]
    ):
        calib = StereoCalibration(int(w), int(h), float(fx), float(fy), float(cx), float(cy), float(T_c0c1[0, 3]), T_bc)
        return calib, None
    return _rectify(meta, meta1, cam0, cam1, T_bc, T_c0c1)


def _camera_matrix(meta: dict, path: Path) -> tuple[np.ndarray, np.ndarray]:
    model = meta.get("distortion_model", "none")
    if model not in ("radtan", "none", "plumb_bob"):
        raise CalibrationError(f"{path}: distortion_model {model!r} is not supported; supported: radtan, none")
    for key in ("resolution", "intrinsics"):
        if key not in meta:
            raise CalibrationError(f"{path}: missing key '{key}'")
    fx, fy, cx, cy = (float(v) for v in meta["intrinsics"])
    D = np.asarray(meta.get("distortion_coefficients", [0, 0, 0, 0]) or [0, 0, 0, 0], dtype=float)
    return np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]]), D


def _rectify(
    meta0: dict, meta1: dict, cam0: Path, cam1: Path, T_bc0: np.ndarray, T_c0c1: np.ndarray
) -> tuple[StereoCalibration, Rectification]:
    """``cv2.stereoRectify`` of a raw pair: the rectified left camera is R1 x_c0, so T_b,rect = T_bc0 [R1^T 0]."""
    import cv2

    K0, D0 = _camera_matrix(meta0, cam0)
    K1, D1 = _camera_matrix(meta1, cam1)
    size = tuple(int(v) for v in meta0["resolution"])
    if tuple(int(v) for v in meta1["resolution"]) != size:
        raise CalibrationError(f"{cam1}: resolution differs from cam0's")
    T_c1c0 = np.linalg.inv(T_c0c1)
    R1, R2, P1, P2, _, _, _ = cv2.stereoRectify(
        K0, D0, K1, D1, size, T_c1c0[:3, :3], T_c1c0[:3, 3:4].copy(), flags=cv2.CALIB_ZERO_DISPARITY, alpha=0
    )
    baseline = -float(P2[0, 3]) / float(P2[0, 0])
    if baseline <= 0:
        raise CalibrationError(
            f"{cam1}: the right camera is not to the right of cam0 (rectified baseline {baseline:.3f} m)"
        )
    T_c0_rect = np.eye(4)
    T_c0_rect[:3, :3] = R1.T
    maps = tuple(
        cv2.initUndistortRectifyMap(K, D, R, P, size, cv2.CV_32FC1)
        for K, D, R, P in ((K0, D0, R1, P1), (K1, D1, R2, P2))
    )
    calib = StereoCalibration(
        size[0],
        size[1],
        float(P1[0, 0]),
        float(P1[1, 1]),
        float(P1[0, 2]),
        float(P1[1, 2]),
        baseline,
        T_bc0 @ T_c0_rect,
    )
    return calib, Rectification(maps[0], maps[1])
