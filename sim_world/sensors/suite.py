"""All non-camera sensors of one flight: config from a scenario's ``sensors:`` block, one call to simulate.

Scenario form (every key optional)::

    sensors:
      origin: {lat_deg: 40.437, lon_deg: -76.578, height_m: 140.0}
      imu:  {preset: consumer_mems, gyroscope_noise_density: 1.0e-4, vibration: {accel_rms_m_s2: 2.0}}
      gps:  {preset: ublox_m8n_standalone}
      baro: {preset: ms5611}
      ideal_vo: {preset: long_range_stereo}
      ideal_vo_drift: {preset: long_range_stereo_measured}
      ground_truth_rate_hz: 200.0

Each sensor draws from its own stream ``sim_world.rng.stream(seed, <kind>)``. The barometer takes the
origin's height as its height above mean sea level (the geoid-ellipsoid difference is ignored).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from measurements import BaroSample, GpsFix, GroundTruthTrack
from measurements.config import ConfigError, load
from sim_world.rng import stream
from sim_world.sensors.baro import BaroConfig, BaroModel
from sim_world.sensors.events import Event
from sim_world.sensors.geodetic import GeodeticOrigin
from sim_world.sensors.gps import GpsConfig, GpsModel
from sim_world.sensors.groundtruth import make_ground_truth
from sim_world.sensors.ideal_vo import IdealVoConfig
from sim_world.sensors.imu import ImuConfig, ImuModel, ImuStream
from sim_world.sensors.presets import CONFIG_TYPES, load_sensor_config
from sim_world.truth import PhysicsTrace


@dataclass(frozen=True)
class SensorSuiteConfig:
    """Resolved configs of every sensor model and the geodetic origin of the world frame."""

    imu: ImuConfig
    gps: GpsConfig
    baro: BaroConfig
    ideal_vo: IdealVoConfig  # mav0/ideal_vo0: the white-noise ceiling
    ideal_vo_drift: IdealVoConfig  # mav0/ideal_vo1: the real VO's per-frame noise and drift
    origin: GeodeticOrigin
    ground_truth_rate_hz: float = 200.0


@dataclass(frozen=True)
class _SuiteOptions:
    ground_truth_rate_hz: float = field(default=200.0, metadata={"range": (1.0, 10000.0)})


@dataclass(frozen=True)
class SensorStreams:
    """What the sensors produced over one flight, and the matching ground truth."""

    imu: ImuStream
    gps: list[GpsFix]
    baro: list[BaroSample]
    ground_truth: GroundTruthTrack
    gps_reference: list[GpsFix] = field(default_factory=list)  # every fix, those withheld in outages too


def load_suite_config(data: Any, path: str = "sensors") -> SensorSuiteConfig:
    """Resolve a scenario's ``sensors:`` block: per kind a ``preset`` plus overriding parameters."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping, got {type(data).__name__}")
    allowed = {*CONFIG_TYPES, "origin", "ground_truth_rate_hz"}
    unknown = [k for k in data if k not in allowed]
    if unknown:
        raise ConfigError(f"{path}.{unknown[0]}: unknown key; allowed keys: {', '.join(sorted(allowed))}")
    configs = {}
    for kind in CONFIG_TYPES:
        block = data.get(kind) or {}
        if not isinstance(block, dict):
            raise ConfigError(f"{path}.{kind}: expected a mapping, got {type(block).__name__}")
        overrides = {k: v for k, v in block.items() if k != "preset"}
        configs[kind] = load_sensor_config(kind, block.get("preset"), overrides, f"{path}.{kind}")
    rate = load(_SuiteOptions, {k: data[k] for k in ("ground_truth_rate_hz",) if k in data}, path)
    return SensorSuiteConfig(
        origin=load(GeodeticOrigin, data.get("origin"), f"{path}.origin"),
        ground_truth_rate_hz=rate.ground_truth_rate_hz,
        **configs,
    )


def simulate_sensors(
    trace: PhysicsTrace, config: SensorSuiteConfig, events: Sequence[Event], seed: int
) -> SensorStreams:
    """IMU, GPS, barometer and ground truth for one flight (the camera and its VO are rendered elsewhere)."""
    imu = ImuModel(config.imu).simulate(trace, stream(seed, "imu"))
    gps_all, withheld = GpsModel(config.gps).simulate_receiver(trace, events, stream(seed, "gps"), config.origin)
    gps = [f for f, w in zip(gps_all, withheld, strict=True) if not w]
    baro = BaroModel(config.baro).simulate(trace, events, stream(seed, "baro"), config.origin.height_m)
    truth = make_ground_truth(trace, imu, config.ground_truth_rate_hz, config.origin)
    return SensorStreams(imu=imu, gps=gps, baro=baro, ground_truth=truth, gps_reference=gps_all)
