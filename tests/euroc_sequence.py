"""A small EuRoC MAV sequence in the published format, made for the tests (no simulator, no GPS, no barometer).

As in the published sequences: absolute nanosecond stamps, ``imu0`` at 200 Hz with Kalibr noise in its
sensor.yaml, a raw stereo pair (radtan distortion, each camera its own ``T_BS``, no ``baseline_m``), the
17-column ground truth (``state_groundtruth_estimate0``, quaternion w x y z) and no ``gps0``/``baro0``.
The flight is ``estimator.synthetic``'s (at rest for 1.5 s, then moving); the images are
``estimator.vo.synthetic``'s textured ground plane seen from the true camera poses, then distorted.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import yaml

from estimator.synthetic import SyntheticConfig, generate
from estimator.vo.synthetic import PlanarScene, default_calibration, ground_texture
from measurements import ImuSample, so3

T0_NS = 1403636579758555392  # MH_01_easy's first IMU stamp
CAM_RATE_HZ = 10.0
HEIGHT_M = 20.0  # of the start above the textured ground
# EuRoC MH_01 cam0's radtan coefficients (k1, k2, p1, p2)
DISTORTION = [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]


def _T_BS(T: np.ndarray) -> dict:
    return {"cols": 4, "rows": 4, "data": [float(v) for v in T.ravel()]}


def _distort(img: np.ndarray, K: np.ndarray, D: np.ndarray) -> np.ndarray:
    """The image a lens with radtan ``D`` takes of the pinhole image ``img``."""
    h, w = img.shape
    u, v = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    pts = np.stack([u.ravel(), v.ravel()], axis=1).reshape(-1, 1, 2)
    ideal = cv2.undistortPoints(pts, K, D, P=K).reshape(h, w, 2)
    return cv2.remap(img, ideal[..., 0], ideal[..., 1], cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)


def make_euroc_sequence(root: Path, duration_s: float = 5.0, seed: int = 5) -> dict:
    """Write the sequence under ``root/mav0``; returns the truth (``t_s``, ``p_w``, ``R_wb``) and the config."""
    cfg = SyntheticConfig(
        duration_s=duration_s, seed=seed, rest_s=1.5, ramp_s=1.5, with_gps=False, with_baro=False, with_vo=False
    )
    flight = generate(cfg)
    m = root / "mav0"
    t_ns = T0_NS + np.rint(flight.t_s * 1e9).astype(np.int64)
    imu = [r for r in flight.records if isinstance(r, ImuSample)]
    _write(m / "imu0" / "data.csv", "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
           "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]",
           [(t, *s.gyro_b_rad_s, *s.accel_b_m_s2) for t, s in zip(t_ns, imu, strict=True)])  # fmt: skip
    imu_yaml = {
        "sensor_type": "imu", "comment": "test sequence", "T_BS": _T_BS(np.eye(4)), "rate_hz": cfg.imu_rate_hz,
        "gyroscope_noise_density": cfg.gyroscope_noise_density, "gyroscope_random_walk": cfg.gyroscope_random_walk,
        "accelerometer_noise_density": cfg.accelerometer_noise_density,
        "accelerometer_random_walk": cfg.accelerometer_random_walk,
    }  # fmt: skip
    (m / "imu0" / "sensor.yaml").write_text(yaml.safe_dump(imu_yaml, sort_keys=False))

    # truth: world ENU, HEIGHT_M above the ground plane z = 0
    R_wb = np.einsum("ij,njk->nik", so3.R_NED_ENU.T, flight.R_nb)
    p_w = flight.p_n_m @ so3.R_NED_ENU + [0.0, 0.0, HEIGHT_M]  # R_ENU_NED = R_NED_ENU^T (a permutation)
    v_w = flight.v_n_m_s @ so3.R_NED_ENU
    q = so3.quat_xyzw_from_R(R_wb)
    rows = np.column_stack([p_w, q[:, 3], q[:, :3], v_w, flight.b_g_rad_s, flight.b_a_m_s2])
    _write(m / "state_groundtruth_estimate0" / "data.csv",
           "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
           "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], "
           "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]",
           [(t, *r) for t, r in zip(t_ns, rows, strict=True)])  # fmt: skip

    calib = default_calibration()
    K = calib.K
    D = np.array(DISTORTION)
    T_c0c1 = np.eye(4)
    T_c0c1[0, 3] = calib.baseline_m
    T_bc = (calib.T_bc, calib.T_bc @ T_c0c1)
    scene = PlanarScene(ground_texture(2048, seed), 0.04, calib)
    step = round(cfg.imu_rate_hz / CAM_RATE_HZ)
    frames = range(step - 1, len(flight.t_s), step)
    for i, cam in enumerate(("cam0", "cam1")):
        d = m / cam
        (d / "data").mkdir(parents=True)
        meta = {
            "sensor_type": "camera", "comment": f"{cam} of the test sequence", "T_BS": _T_BS(T_bc[i]),
            "rate_hz": CAM_RATE_HZ, "resolution": [calib.width_px, calib.height_px], "camera_model": "pinhole",
            "intrinsics": [calib.fx_px, calib.fy_px, calib.cx_px, calib.cy_px], "distortion_model": "radtan",
            "distortion_coefficients": DISTORTION,
        }  # fmt: skip
        (d / "sensor.yaml").write_text(yaml.safe_dump(meta, sort_keys=False))
        for k in frames:
            T_wc = np.eye(4)
            T_wc[:3, :3], T_wc[:3, 3] = R_wb[k], p_w[k]
            img = scene.render(T_wc @ T_bc[i], np.random.default_rng([seed, k, i]))
            cv2.imwrite(str(d / "data" / f"{t_ns[k]}.png"), _distort(img, K, D))
        (d / "data.csv").write_text(
            "#timestamp [ns],filename\n" + "".join(f"{t_ns[k]},{t_ns[k]}.png\n" for k in frames)
        )
    return {"t_s": t_ns / 1e9, "p_w": p_w, "R_wb": R_wb, "config": cfg, "calib": calib}


def _write(path: Path, header: str, rows: list) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [header] + [",".join([str(int(r[0]))] + [repr(float(v)) for v in r[1:]]) for r in rows]
    path.write_text("\n".join(lines) + "\n")
