"""Stereo calibration from the camera config, and its EuRoC-style ``sensor.yaml`` form."""

from __future__ import annotations

import numpy as np

from measurements import StereoCalibration
from sim_world.render.config import CameraConfig


def R_bc_from_pitch(pitch_deg: float) -> np.ndarray:
    """Left camera (OpenCV x right, y down, z forward) in body FRD, optical axis pitched down by pitch_deg."""
    th = np.deg2rad(pitch_deg)
    x_c = np.array([0.0, 1.0, 0.0])  # camera right = body right
    z_c = np.array([np.cos(th), 0.0, np.sin(th)])  # forward, tilted towards body down
    y_c = np.cross(z_c, x_c)
    return np.column_stack([x_c, y_c, z_c])


def make_calibration(cam: CameraConfig) -> StereoCalibration:
    """Rectified pinhole pair: principal point at the image centre ((W-1)/2, (H-1)/2, OpenCV pixel centres)."""
    R_bc = R_bc_from_pitch(cam.pitch_deg)
    T_bc = np.eye(4)
    T_bc[:3, :3] = R_bc
    T_bc[:3, 3] = np.asarray(cam.position_b_m) - 0.5 * cam.baseline_m * R_bc[:, 0]  # left eye
    return StereoCalibration(
        width_px=cam.width_px,
        height_px=cam.height_px,
        fx_px=cam.fx_px,
        fy_px=cam.fx_px,
        cx_px=(cam.width_px - 1) / 2.0,
        cy_px=(cam.height_px - 1) / 2.0,
        baseline_m=cam.baseline_m,
        T_bc=T_bc,
    )


def T_b_cam(calib: StereoCalibration, index: int) -> np.ndarray:
    """Pose of camera ``index`` (0 left, 1 right) in the body frame."""
    if index not in (0, 1):
        raise ValueError(f"camera index must be 0 (left) or 1 (right), got {index!r}")
    T_c0c1 = np.eye(4)
    T_c0c1[0, 3] = calib.baseline_m * index
    return calib.T_bc @ T_c0c1


def calibration_yaml(calib: StereoCalibration, index: int = 0, rate_hz: float = 10.0) -> dict:
    """EuRoC ``sensor.yaml`` content for camera ``index`` (T_BS = camera in body, row-major 4x4)."""
    T_BS = T_b_cam(calib, index)
    return {
        "sensor_type": "camera",
        "comment": f"cam{index}: rectified pinhole, {'left' if index == 0 else 'right'} of a stereo pair",
        "T_BS": {"cols": 4, "rows": 4, "data": [float(v) for v in T_BS.ravel()]},
        "rate_hz": float(rate_hz),
        "resolution": [int(calib.width_px), int(calib.height_px)],
        "camera_model": "pinhole",
        "intrinsics": [float(calib.fx_px), float(calib.fy_px), float(calib.cx_px), float(calib.cy_px)],
        "distortion_model": "none",
        "distortion_coefficients": [0.0, 0.0, 0.0, 0.0],
        "baseline_m": float(calib.baseline_m),
    }
