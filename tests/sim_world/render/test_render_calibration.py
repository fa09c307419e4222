import numpy as np
import pytest

from measurements.config import ConfigError, load
from sim_world.render.calibration import T_b_cam, calibration_yaml, make_calibration
from sim_world.render.config import CameraConfig, RenderWorldConfig


def test_intrinsics_follow_the_paper_short_range():
    calib = make_calibration(CameraConfig())
    assert (calib.width_px, calib.height_px) == (640, 480)
    assert calib.fx_px == calib.fy_px == pytest.approx(13.41 * 10 / 0.41, abs=0.2)
    assert (calib.cx_px, calib.cy_px) == (319.5, 239.5)
    assert calib.baseline_m == 0.41


def test_extrinsics_forward_pitched_down_and_left_eye():
    cam = CameraConfig()
    T_bc = make_calibration(cam).T_bc
    R_bc = T_bc[:3, :3]
    np.testing.assert_allclose(R_bc.T @ R_bc, np.eye(3), atol=1e-12)
    assert np.linalg.det(R_bc) == pytest.approx(1.0)
    z_c = R_bc[:, 2]  # optical axis in body FRD: forward, 15 deg towards body down (+z)
    assert np.rad2deg(np.arctan2(z_c[2], z_c[0])) == pytest.approx(15.0)
    np.testing.assert_allclose(R_bc[:, 0], [0, 1, 0])  # image x = body right
    np.testing.assert_allclose(T_bc[:3, 3], np.asarray(cam.position_b_m) - [0, 0.205, 0], atol=1e-12)
    T_right = T_b_cam(make_calibration(cam), 1)
    np.testing.assert_allclose(T_right[:3, 3] - T_bc[:3, 3], [0, 0.41, 0], atol=1e-12)


def test_sensor_yaml_euroc_fields():
    calib = make_calibration(CameraConfig())
    y0, y1 = calibration_yaml(calib, 0, 10.0), calibration_yaml(calib, 1, 10.0)
    assert y0["camera_model"] == "pinhole" and y0["distortion_model"] == "none"
    assert y0["resolution"] == [640, 480] and y0["rate_hz"] == 10.0
    assert y0["intrinsics"] == [327.0, 327.0, 319.5, 239.5]
    T0 = np.array(y0["T_BS"]["data"]).reshape(4, 4)
    T1 = np.array(y1["T_BS"]["data"]).reshape(4, 4)
    np.testing.assert_allclose(T0, calib.T_bc)
    np.testing.assert_allclose(
        np.linalg.inv(T0) @ T1, [[1, 0, 0, 0.41], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], atol=1e-12
    )
    with pytest.raises(ValueError, match="camera index"):
        calibration_yaml(calib, 2)


def test_configs_reject_bad_keys_and_values():
    assert load(RenderWorldConfig, {"texture": "repetitive"}).texture == "repetitive"
    with pytest.raises(ConfigError, match=r"world\.texture.*natural"):
        load(RenderWorldConfig, {"texture": "tiled"}, "world")
    with pytest.raises(ConfigError, match=r"camera\.fx: unknown key"):
        load(CameraConfig, {"fx": 300.0}, "camera")
    with pytest.raises(ConfigError, match=r"camera\.baseline_m: -1.0 is out of range"):
        load(CameraConfig, {"baseline_m": -1.0}, "camera")
