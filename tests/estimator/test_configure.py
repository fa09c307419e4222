"""estimator.configure: the dataset's calibration enters the EKF's config; a disagreeing one is an error."""

from __future__ import annotations

import numpy as np
import pytest

from estimator.configure import configure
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
