"""A scenario's world part becomes a flight: terrain, physics, every non-camera sensor, ideal VO, truth."""

from __future__ import annotations

import hashlib
import pickle
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from measurements import RelativePose, StereoCalibration
from measurements.io import atomic_write_bytes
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

_DIGEST_BYTES = 16  # the flight cache's BLAKE2b digest, first in each entry


@dataclass(frozen=True)
class Simulation:
    """Everything one simulated flight produced, in memory."""

    spec: SimSpec
    terrain: Terrain
    flight: FlightResult
    sensors: SensorStreams
    ideal_vo: list[RelativePose]
    ideal_vo_drift: list[RelativePose]  # the ideal VO with the real VO's statistics (mav0/ideal_vo1)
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


def simulate(spec: SimSpec, *, progress: bool = False, flight_cache: Path | None = None) -> Simulation:
    """Fly the mission and run the sensor models (each on its own random stream).

    The flight does not depend on the seed (only the sensors' and images' noise do): with ``flight_cache``
    a folder, it is flown once per mission, terrain and simulator source and read back for other seeds.
    """
    timing: dict[str, float] = {}
    t0 = time.perf_counter()
    terrain = Terrain(spec.world.terrain)
    flight = _flight(spec, terrain, flight_cache, progress)
    timing["flight_s"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    sensors = simulate_sensors(flight.trace, spec.sensors, spec.timeline, spec.seed)
    calib = make_calibration(spec.camera)
    ideal_vo, ideal_vo_drift = (  # each on its own stream, named as its sensors: kind
        IdealVoModel(getattr(spec.sensors, kind)).simulate(
            flight.trace, calib.T_bc, stream(spec.seed, kind), spec.timeline
        )
        for kind in ("ideal_vo", "ideal_vo_drift")
    )
    timing["sensors_s"] = time.perf_counter() - t1
    duration_s = float(flight.trace.t_s[-1])
    times = camera_times_s(spec.camera, duration_s, spec.timeline, spec.seed)
    return Simulation(spec, terrain, flight, sensors, ideal_vo, ideal_vo_drift, calib, times, timing)


def _flight(spec: SimSpec, terrain: Terrain, cache: Path | None, progress: bool) -> FlightResult:
    """The flight from ``cache`` when an entry proves what it holds (``<mission>-<hash>.flight``: its BLAKE2b digest,
    then the pickle), else flown now."""
    path = None if cache is None else Path(cache) / f"{spec.mission.name}-{spec.flight_hash()}.flight"
    if path is not None and path.is_file():
        if (flight := _read_flight(path)) is not None:
            return flight
        print(f"flight cache: {path}: damaged; flying it again", file=sys.stderr)
    flight = simulate_flight(spec.mission, terrain, physics_rate_hz=spec.physics_rate_hz, progress=progress)
    if path is not None:
        body = pickle.dumps(flight, protocol=pickle.HIGHEST_PROTOCOL)
        atomic_write_bytes(path, _digest(body) + body)
    return flight


def _digest(body: bytes) -> bytes:
    return hashlib.blake2b(body, digest_size=_DIGEST_BYTES).digest()


def _read_flight(path: Path) -> FlightResult | None:
    """The cached flight, or None if the file is cut short, altered or not ours (nothing is unpickled then)."""
    data = path.read_bytes()
    digest, body = data[:_DIGEST_BYTES], data[_DIGEST_BYTES:]
    if len(data) <= _DIGEST_BYTES or digest != _digest(body):
        return None
    flight = pickle.loads(body)  # written by _flight above, and its digest matches
    return flight if isinstance(flight, FlightResult) else None
