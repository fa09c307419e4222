"""The simulated world's part of a scenario: world, mission, sensors, timeline, seed (``SIM_KEYS``).

``load_sim_spec`` validates these sections (unknown keys are rejected with their path and the allowed
keys). Scenario files, their other sections and the scenario names are ``scenarios/``'s (``scenarios.registry``).
The resolved spec has a canonical plain-dict form (``resolved``) that is hashed for the dataset cache and
written as the dataset's ``scenario.yaml``.
"""

from __future__ import annotations

import functools
import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import mujoco

from measurements.config import ConfigError, load, to_dict
from measurements.paths import check_folder_under, check_name
from sim_world.mission import MissionConfig, load_mission
from sim_world.render.config import CameraConfig, RenderWorldConfig
from sim_world.sensors.events import check_timeline, load_event
from sim_world.sensors.suite import SensorSuiteConfig, load_suite_config
from sim_world.terrain import TerrainConfig
from sim_world.trajectory import planned_duration_s

SIM_KEYS = ("name", "description", "seed", "world", "mission", "sensors", "timeline", "physics_rate_hz", "images")


@dataclass(frozen=True)
class WorldSpec:
    terrain: TerrainConfig = field(default_factory=TerrainConfig)
    render: RenderWorldConfig = field(default_factory=RenderWorldConfig)


@dataclass(frozen=True)
class SimSpec:
    name: str
    description: str
    seed: int
    world: WorldSpec
    mission: MissionConfig
    sensors: SensorSuiteConfig  # imu, gps, baro, ideal_vo, geodetic origin of the world frame
    camera: CameraConfig
    timeline: tuple[Any, ...]
    physics_rate_hz: float = 500.0
    images: Literal["stream", "cache"] = "stream"

    @property
    def resolved(self) -> dict[str, Any]:
        """Canonical plain form of everything that makes the dataset."""
        return {
            "name": self.name,
            "description": self.description,
            "seed": self.seed,
            "physics_rate_hz": self.physics_rate_hz,
            "images": self.images,
            "world": to_dict(self.world),
            "mission": to_dict(self.mission),
            "sensors": to_dict(self.sensors),
            "camera": to_dict(self.camera),
            "timeline": [{"type": type_name(e), **to_dict(e)} for e in self.timeline],
        }

    def content_hash(self) -> str:
        """Hash of the resolved spec and of the simulator's source code (cache key)."""
        return _digest(self.resolved)

    def flight_hash(self) -> str:
        """Hash of what the flight depends on: mission, terrain, physics rate (not the seed, not the sensors)."""
        r = self.resolved
        return _digest({"mission": r["mission"], "terrain": r["world"]["terrain"], "rate": self.physics_rate_hz})


def _digest(data: dict[str, Any]) -> str:
    """sha256 of ``data``, of the simulator's source code and of MuJoCo's version (4.2.0 flies a slightly other
    flight than 4.1.0 from the same code), 16 hex digits."""
    h = hashlib.sha256(json.dumps([data, mujoco.__version__], sort_keys=True).encode())
    h.update(_simulator_source())
    return h.hexdigest()[:16]


@functools.cache
def _simulator_source() -> bytes:
    """The simulator's source code, read once per process (every cache key hashes it)."""
    parts = []
    for root in (Path(__file__).parent, Path(__file__).parents[1] / "measurements"):
        for src in sorted(root.rglob("*")):
            # The renderer makes no dataset file except the camera calibration (images are streamed).
            if src.suffix in (".py", ".yaml", ".xml") and ("render" not in src.parts or src.name == "calibration.py"):
                parts.append(src.read_bytes())
    return b"".join(parts)


def type_name(event: Any) -> str:
    """The timeline ``type`` key of an event dataclass."""
    return str(event.type)


def load_sim_spec(data: dict[str, Any], *, seed: int | None = None) -> SimSpec:
    """Validate and resolve the world sections of a scenario (``SIM_KEYS``; any other key is an error)."""
    if not isinstance(data, dict):
        raise ConfigError("<root>: the world sections must be a mapping")
    for key in data:
        if key not in SIM_KEYS:
            raise ConfigError(f"{key}: unknown key; allowed keys: {', '.join(sorted(SIM_KEYS))}")
    for key in ("name", "mission"):
        if key not in data:
            raise ConfigError(f"{key}: required key is missing")
    name = check_name(data["name"], "name")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ConfigError("description: expected a string")
    spec_seed = data.get("seed", 0) if seed is None else seed
    if isinstance(spec_seed, bool) or not isinstance(spec_seed, int) or spec_seed < 0:
        raise ConfigError(f"seed: expected a non-negative integer, got {spec_seed!r}")
    world = load(WorldSpec, data.get("world"), "world")
    check_folder_under(world.render.cache_dir, ".cache", "world.render.cache_dir")
    mission = load_mission(data["mission"], "mission")
    sensors_data = data.get("sensors") or {}
    if not isinstance(sensors_data, dict):
        raise ConfigError("sensors: expected a mapping")
    camera = load(CameraConfig, sensors_data.get("camera"), "sensors.camera")
    sensors = _load_suite({k: v for k, v in sensors_data.items() if k != "camera"})
    timeline_data = data.get("timeline") or []
    if not isinstance(timeline_data, list):
        raise ConfigError("timeline: expected a list of events")
    timeline = tuple(load_event(e, f"timeline[{i}]") for i, e in enumerate(timeline_data))
    check_timeline(timeline, planned_duration_s(mission), "timeline")
    rate = data.get("physics_rate_hz", 500.0)
    if isinstance(rate, bool) or not isinstance(rate, int | float) or not 200.0 <= rate <= 4000.0:
        raise ConfigError(f"physics_rate_hz: {rate!r} is out of range [200, 4000]")
    images = data.get("images", "stream")
    if images not in ("stream", "cache"):
        raise ConfigError(f"images: {images!r} is not allowed; allowed values: stream, cache")
    return SimSpec(name, description, int(spec_seed), world, mission, sensors, camera, timeline, float(rate), images)


def _load_suite(data: dict[str, Any]) -> SensorSuiteConfig:
    try:
        return load_suite_config(data, "sensors")
    except ConfigError as e:
        # The suite does not know the camera key, which this loader takes out first.
        if "unknown key; allowed keys:" in str(e) and str(e).split(":")[0].count(".") == 1:
            raise ConfigError(f"{e}, camera") from None
        raise
