"""A scenario's world part becomes a flight: terrain, physics, every non-camera sensor, ideal VO, truth."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from measurements import RelativePose, StereoCalibration
from sim_world.flight import FlightResult, simulate_flight
from sim_world.render.calibration import make_calibration
from sim_world.render.config import CameraConfig
from sim_world.render.poses import frame_times
from sim_world.rng import stream
from sim_world.sensors.events import CameraBlackout, CameraDrop, of_type
from sim_world.sensors.ideal_vo import IdealVoModel
from sim_world.sensors.suite import SensorStreams, simulate_sensors
from sim_world.spec import SimSpec
from sim_world.terrain import Terrain


@dataclass(frozen=True)
class Simulation:
    """Everything one simulated flight produced, in memory."""

    spec: SimSpec
    terrain: Terrain
    flight: FlightResult
    sensors: SensorStreams
    ideal_vo: list[RelativePose]
    calibration: StereoCalibration
    camera_times_s: np.ndarray
    timing_s: dict[str, float] = field(default_factory=dict)


def camera_times_s(camera: CameraConfig, duration_s: float, events: tuple = (), seed: int = 0) -> np.ndarray:
    """Frame times k / rate on the IMU clock (hardware trigger), k >= 1, inside the flight, less the frames
    lost to ``camera_blackout`` windows and ``camera_drop`` draws (own random stream)."""
    t = frame_times(camera, duration_s, t_start_s=1.0 / camera.rate_hz)
    keep = np.ones(t.size, dtype=bool)
    draw = stream(seed, "camera_drop").uniform(size=t.size)
    for ev in of_type(events, CameraBlackout):
        keep &= ~ev.active(t)
    for ev in of_type(events, CameraDrop):
        keep &= ~(ev.active(t) & (draw < ev.probability))
    return t[keep]


def simulate(spec: SimSpec, *, progress: bool = False) -> Simulation:
    """Fly the mission and run the sensor models (each on its own random stream)."""
    timing: dict[str, float] = {}
    t0 = time.perf_counter()
    terrain = Terrain(spec.world.terrain)
    flight = simulate_flight(spec.mission, terrain, physics_rate_hz=spec.physics_rate_hz, progress=progress)
    timing["flight_s"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    sensors = simulate_sensors(flight.trace, spec.sensors, spec.timeline, spec.seed)
    calib = make_calibration(spec.camera)
    ideal_vo = IdealVoModel(spec.sensors.ideal_vo).simulate(
        flight.trace, calib.T_bc, stream(spec.seed, "ideal_vo"), spec.timeline
    )
    timing["sensors_s"] = time.perf_counter() - t1
    duration_s = float(flight.trace.t_s[-1])
    times = camera_times_s(spec.camera, duration_s, spec.timeline, spec.seed)
    return Simulation(spec, terrain, flight, sensors, ideal_vo, calib, times, timing)
