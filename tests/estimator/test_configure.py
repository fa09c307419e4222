"""estimator.configure: the dataset's calibration enters the EKF's config; a disagreeing one is an error."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from estimator.config import EkfConfig, load_ekf_config
from estimator.configure import configure
from estimator.ekf import Ekf
from measurements.config import ConfigError
from measurements.euroc.calibration import KalibrImuNoise, read_calibration
from measurements.euroc.dataset import read_dataset


def test_imu_noise_is_kalibr_times_inflation_and_a_stated_density_wins(euroc_sequence) -> None:
    root, truth = euroc_sequence
    ds, calib = read_dataset(root), read_calibration(root)
    assert calib.imu_noise == KalibrImuNoise(1.7e-4, 2.0e-5, 2.0e-3, 3.0e-4)  # the sequence's imu0/sensor.yaml
    factors = {"accelerometer_noise_density": 20.0, "gyroscope_noise_density": 2.0}
    cfg = configure({"imu": {"in_flight_inflation": factors, "gyroscope_random_walk": 1e-3}}, ds, calib)
    assert cfg.imu.accelerometer_noise_density == 20.0 * 2.0e-3 and cfg.imu.gyroscope_noise_density == 2.0 * 1.7e-4
    assert cfg.imu.accelerometer_random_walk == 3.0e-4 and cfg.imu.gyroscope_random_walk == 1e-3
    # the rectified left camera, no GPS (nav frame at the first pose), no barometer, heading not referenced
    np.testing.assert_allclose(np.asarray(cfg.vo.T_bc)[:3, 3], truth["calib"].T_bc[:3, 3], atol=1e-12)
    assert not cfg.gps.enabled and cfg.init.nav_origin == "first_pose" and not cfg.baro.enabled
    assert cfg.init.heading_deg == 0.0


def test_a_stated_extrinsic_must_agree(euroc_sequence) -> None:
    root, _ = euroc_sequence
    ds, calib = read_dataset(root), read_calibration(root)
    same = configure({"vo": {"T_bc": calib.stereo.T_bc.tolist()}}, ds, calib)
    assert np.array_equal(np.asarray(same.vo.T_bc), calib.stereo.T_bc)
    off = calib.stereo.T_bc.copy()
    off[0, 3] += 0.01
    with pytest.raises(ConfigError, match=r"estimator\.vo\.T_bc: .* disagrees with the dataset's cam0"):
        configure({"vo": {"T_bc": off.tolist()}}, ds, calib)
    with pytest.raises(ConfigError, match=r"first_pose needs gps\.enabled false"):
        configure({"init": {"nav_origin": "first_pose"}, "gps": {"enabled": True}}, ds, calib)


KALIBR = {  # the sequence's imu0/sensor.yaml values
    "gyroscope_noise_density": 1.7e-4,
    "gyroscope_random_walk": 2.0e-5,
    "accelerometer_noise_density": 2.0e-3,
    "accelerometer_random_walk": 3.0e-4,
}


def test_the_calibration_is_the_datasets_none_until_configured() -> None:
    cfg = EkfConfig()  # no placeholder calibration: it comes from the dataset
    assert cfg.imu.gyroscope_noise_density is None and cfg.vo.T_bc is None and cfg.gps.t_bg_m is None
    with pytest.raises(ConfigError, match=r"^ekf\.imu\.gyroscope_noise_density: not set; it comes from the dataset"):
        Ekf(cfg)
    with pytest.raises(ConfigError, match=r"^ekf\.vo\.T_bc: not set; it comes from the dataset \(cam0/sensor\.yaml"):
        Ekf(load_ekf_config({"imu": KALIBR}))
    with pytest.raises(ConfigError, match=r"^ekf\.gps\.t_bg_m: not set; it comes from the dataset \(gps0/sensor"):
        Ekf(load_ekf_config({"imu": KALIBR, "vo": {"enabled": False}}))
    no_gps_no_vo = {"vo": {"enabled": False}, "gps": {"enabled": False}, "init": {"nav_origin": "first_pose"}}
    Ekf(load_ekf_config({"imu": KALIBR, **no_gps_no_vo}))  # needs neither the extrinsic nor the lever arm
    Ekf(load_ekf_config({"imu": KALIBR, "vo": {"T_bc": np.eye(4).tolist()}, "gps": {"t_bg_m": [0.1, 0.0, -0.2]}}))


def test_a_calibration_neither_the_dataset_nor_the_config_gives_is_an_error(euroc_sequence) -> None:
    root, _ = euroc_sequence
    ds, calib = read_dataset(root), read_calibration(root)
    no_camera = dataclasses.replace(calib, stereo=None)
    cfg = configure({}, ds, no_camera)
    assert not cfg.vo.enabled and cfg.vo.T_bc is None  # no cam0: no VO update, and no extrinsic needed
    with pytest.raises(ConfigError, match=r"estimator\.vo\.enabled: true, but the dataset has no cam0"):
        configure({"vo": {"enabled": True}}, ds, no_camera)
    gps_without_lever_arm = dataclasses.replace(calib, has_gps=True, t_bg_m=None)
    with pytest.raises(ConfigError, match=r"^estimator\.gps\.t_bg_m: not set; it comes from the dataset"):
        configure({}, ds, gps_without_lever_arm)
    stated = configure({"gps": {"t_bg_m": [0.0, 0.0, -0.1]}}, ds, gps_without_lever_arm)
    assert stated.gps.t_bg_m == (0.0, 0.0, -0.1) and stated.init.nav_origin == "first_gps_fix"
    no_kalibr = dataclasses.replace(calib, imu_noise=None)
    with pytest.raises(ConfigError, match=r"^estimator\.imu\.gyroscope_noise_density: not set; .*imu0/sensor\.yaml"):
        configure({}, ds, no_kalibr)
    assert configure({"imu": KALIBR}, ds, no_kalibr).imu == configure({}, ds, calib).imu  # stated as the file says
