"""EkfConfig loads from YAML dicts through measurements.config.load and rejects bad keys and values."""

from __future__ import annotations

import pytest
import yaml

from estimator.config import EkfConfig, load_ekf_config
from measurements.config import ConfigError, to_dict


def test_defaults_and_roundtrip() -> None:
    cfg = load_ekf_config(None)
    assert cfg == EkfConfig()
    assert cfg.gps.gate_quantile == 0.95 and cfg.buffer_s >= 2.0 and cfg.vo.vo_mode == "relative"
    again = load_ekf_config(yaml.safe_load(yaml.safe_dump(to_dict(cfg))))
    assert again == cfg


def test_yaml_overrides() -> None:
    text = """
    imu: {gyroscope_noise_density: 2.0e-4, accelerometer_random_walk: 1.0e-3}
    gps: {t_bg_m: [0.1, 0.0, -0.3], gate_quantile: 0.99}
    vo: {vo_mode: pseudo_absolute, pseudo_absolute_until_s: 220}
    init: {heading_error_deg: 5}
    """
    cfg = load_ekf_config(yaml.safe_load(text))
    assert cfg.gps.t_bg_m == (0.1, 0.0, -0.3) and cfg.vo.pseudo_absolute_until_s == 220.0
    assert cfg.imu.gyroscope_noise_density == 2.0e-4 and cfg.init.heading_error_deg == 5.0


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"gps": {"lever_arm": [0, 0, 0]}}, "ekf.gps.lever_arm: unknown key"),
        ({"vo": {"vo_mode": "absolute"}}, "ekf.vo.vo_mode: 'absolute' is not allowed"),
        ({"baro": {"gate_quantile": 1.5}}, "ekf.baro.gate_quantile: 1.5 is out of range"),
        ({"imu": {"gyroscope_noise_density": -1.0}}, "ekf.imu.gyroscope_noise_density: -1.0 is out of range"),
        ({"buffer_s": 1.0}, "ekf.buffer_s: 1.0 is out of range"),
        ({"gps": {"t_bg_m": [0, 0]}}, "ekf.gps.t_bg_m: expected 3 values"),
        ({"init": {"sigma_p_m": "big"}}, "ekf.init.sigma_p_m: expected a number"),
        ({"vo": {"T_bc": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 2, 0], [0, 0, 0, 1]]}}, "ekf.vo.T_bc: not a rigid"),
    ],
)
def test_bad_config_names_the_key(data: dict, message: str) -> None:
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace("[", r"\[")):
        load_ekf_config(data)
