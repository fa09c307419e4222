"""Sensor error models (IMU, GPS, barometer, ideal VO), scripted sensor events and the ground truth.

Each model is one class with its rate, latency and error model, configured by a frozen dataclass from the
named presets in ``presets/<kind>.yaml`` (``load_sensor_config``), and seeded by its own random stream.
"""

from sim_world.sensors.baro import BaroConfig, BaroModel
from sim_world.sensors.events import EVENT_TYPES, Event, load_event
from sim_world.sensors.geodetic import GeodeticOrigin
from sim_world.sensors.gps import GpsConfig, GpsModel
from sim_world.sensors.groundtruth import make_ground_truth
from sim_world.sensors.ideal_vo import IdealVoConfig, IdealVoModel
from sim_world.sensors.imu import ImuConfig, ImuModel, ImuStream
from sim_world.sensors.presets import load_sensor_config, preset_names
from sim_world.sensors.suite import SensorStreams, SensorSuiteConfig, load_suite_config, simulate_sensors

__all__ = [
    "EVENT_TYPES",
    "BaroConfig",
    "BaroModel",
    "Event",
    "GeodeticOrigin",
    "GpsConfig",
    "GpsModel",
    "IdealVoConfig",
    "IdealVoModel",
    "ImuConfig",
    "ImuModel",
    "ImuStream",
    "SensorStreams",
    "SensorSuiteConfig",
    "load_event",
    "load_sensor_config",
    "load_suite_config",
    "make_ground_truth",
    "preset_names",
    "simulate_sensors",
]
