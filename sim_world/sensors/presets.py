"""Named sensor presets (``presets/<kind>.yaml``: preset name -> parameters) with scenario overrides."""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

import yaml

from measurements.config import ConfigError, load, merge
from sim_world.sensors.baro import BaroConfig
from sim_world.sensors.gps import GpsConfig
from sim_world.sensors.ideal_vo import IdealVoConfig
from sim_world.sensors.imu import ImuConfig

PRESET_DIR = Path(__file__).resolve().parent / "presets"
PRESET_FILES = {"ideal_vo_drift": "ideal_vo"}  # kinds that share another kind's presets file (else <kind>.yaml)
# "ideal_vo": mav0/ideal_vo0 (the white-noise ceiling); "ideal_vo_drift": mav0/ideal_vo1 (the real VO's statistics)
CONFIG_TYPES: dict[str, type] = {
    "imu": ImuConfig, "gps": GpsConfig, "baro": BaroConfig, "ideal_vo": IdealVoConfig, "ideal_vo_drift": IdealVoConfig
}  # fmt: skip
DEFAULT_PRESETS = {
    "imu": "microstrain_3dm_gx3_35",
    "gps": "ublox_m8n_standalone",
    "baro": "ms5611",
    "ideal_vo": "long_range_stereo",
    "ideal_vo_drift": "long_range_stereo_measured",
}


@cache
def _presets(kind: str) -> dict[str, dict]:
    data = yaml.safe_load((PRESET_DIR / f"{PRESET_FILES.get(kind, kind)}.yaml").read_text())
    if not isinstance(data, dict) or not all(isinstance(v, dict) for v in data.values()):
        raise ConfigError(f"{PRESET_DIR / kind}.yaml: expected a mapping of preset name -> parameters")
    return data


def preset_names(kind: str) -> tuple[str, ...]:
    """The presets of one sensor kind."""
    _check_kind(kind, kind)
    return tuple(_presets(kind))


def load_sensor_config(kind: str, preset: str | None = None, overrides: dict | None = None, path: str = "") -> Any:
    """Config of sensor ``kind`` (a key of ``CONFIG_TYPES``): ``preset`` merged with ``overrides``.

    ``path`` is where the config sits in the scenario (e.g. "sensors.imu"), used in error messages. A
    ``None`` preset takes the kind's default (``DEFAULT_PRESETS``).
    """
    where = path or kind
    _check_kind(kind, where)
    name = DEFAULT_PRESETS[kind] if preset is None else preset
    presets = _presets(kind)
    if name not in presets:
        raise ConfigError(f"{where}.preset: unknown {kind} preset {name!r}; allowed presets: {', '.join(presets)}")
    if overrides is not None and not isinstance(overrides, dict):
        raise ConfigError(f"{where}: overrides must be a mapping, got {type(overrides).__name__}")
    return load(CONFIG_TYPES[kind], merge(presets[name], overrides or {}), where)


def _check_kind(kind: str, where: str) -> None:
    if kind not in CONFIG_TYPES:
        raise ConfigError(f"{where}: unknown sensor kind {kind!r}; allowed kinds: {', '.join(CONFIG_TYPES)}")
