"""Missions: a frozen config of flight segments, loaded from YAML presets (``sim_world/missions/``) or inline.

Each segment has a ``type``; ``load_mission`` dispatches on it and names the allowed types on a bad one.
Presets: ``paper_flight`` (the paper's 12-minute flight), ``low_altitude``, ``high_altitude`` (about 720 s
each) and the short CI missions ``ci_outage``, ``ci_low_altitude``, ``ci_high_altitude`` (80-120 s).
Horizontal angles are ENU: ``turn_deg`` > 0 turns left (counter-clockwise seen from above). Heights are
above ground level (AGL); the planner (``sim_world.trajectory``) follows the terrain under the path.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import yaml

from measurements.config import ConfigError, load, merge

MISSIONS_DIR = Path(__file__).parent / "missions"


@dataclass(frozen=True)
class RestSegment:
    """On the ground with the motors stopped (before take-off, after landing)."""

    type: Literal["rest"] = "rest"
    duration_s: float = field(default=5.0, metadata={"range": (0.0, 3600.0)})


@dataclass(frozen=True)
class TakeoffSegment:
    """Spin up, climb vertically to ``height_agl_m``, then hold ``hold_s``.

    The spin-up lasts 3 x the mission's vertical_smoothing_s, so that the smoothed reference leaves the
    ground only after the motors start."""

    type: Literal["takeoff"] = "takeoff"
    height_agl_m: float = field(default=10.0, metadata={"range": (1.0, 500.0)})
    climb_rate_m_s: float = field(default=2.0, metadata={"range": (0.2, 10.0)})
    hold_s: float = field(default=2.0, metadata={"range": (0.0, 600.0)})


@dataclass(frozen=True)
class HoverSegment:
    """Stop and hold position (optionally changing height)."""

    type: Literal["hover"] = "hover"
    duration_s: float = field(default=5.0, metadata={"range": (0.0, 3600.0)})
    height_agl_m: float | None = field(default=None, metadata={"range": (1.0, 500.0)})


@dataclass(frozen=True)
class StraightSegment:
    """Turn by ``turn_deg`` (radius from the mission's turn_tilt_deg), then fly straight for ``duration_s``."""

    type: Literal["straight"] = "straight"
    duration_s: float = field(default=10.0, metadata={"range": (0.0, 3600.0)})
    speed_m_s: float | None = field(default=None, metadata={"range": (0.0, 25.0)})
    turn_deg: float = field(default=0.0, metadata={"range": (-360.0, 360.0)})
    height_agl_m: float | None = field(default=None, metadata={"range": (1.0, 500.0)})


@dataclass(frozen=True)
class GotoSegment:
    """Fly to the world point (x east, y north) and stop there."""

    type: Literal["goto"] = "goto"
    x_m: float = 0.0
    y_m: float = 0.0
    speed_m_s: float | None = field(default=None, metadata={"range": (0.5, 25.0)})
    height_agl_m: float | None = field(default=None, metadata={"range": (1.0, 500.0)})


@dataclass(frozen=True)
class CircleSegment:
    """``turns`` full circles; the radius is ``radius_m``, or follows from the bank angle ``tilt_deg``."""

    type: Literal["circle"] = "circle"
    turns: float = field(default=1.0, metadata={"range": (0.05, 100.0)})
    radius_m: float | None = field(default=None, metadata={"range": (2.0, 1000.0)})
    tilt_deg: float | None = field(default=None, metadata={"range": (1.0, 45.0)})
    direction: Literal["left", "right"] = "left"
    speed_m_s: float | None = field(default=None, metadata={"range": (0.5, 25.0)})
    height_agl_m: float | None = field(default=None, metadata={"range": (1.0, 500.0)})


@dataclass(frozen=True)
class FigureEightSegment:
    """``repeats`` figure-eights: a full circle left then a full circle right (bank reversal at the crossing)."""

    type: Literal["figure_eight"] = "figure_eight"
    repeats: int = field(default=1, metadata={"range": (1, 100)})
    radius_m: float | None = field(default=None, metadata={"range": (2.0, 1000.0)})
    tilt_deg: float | None = field(default=None, metadata={"range": (1.0, 45.0)})
    speed_m_s: float | None = field(default=None, metadata={"range": (0.5, 25.0)})
    height_agl_m: float | None = field(default=None, metadata={"range": (1.0, 500.0)})


@dataclass(frozen=True)
class LawnmowerSegment:
    """Survey: ``lanes`` parallel lanes joined by half circles of diameter ``spacing_m``, alternating sides."""

    type: Literal["lawnmower"] = "lawnmower"
    lanes: int = field(default=4, metadata={"range": (1, 200)})
    lane_length_m: float = field(default=200.0, metadata={"range": (1.0, 3000.0)})
    spacing_m: float = field(default=40.0, metadata={"range": (4.0, 1000.0)})
    first_turn: Literal["left", "right"] = "left"
    speed_m_s: float | None = field(default=None, metadata={"range": (0.5, 25.0)})
    height_agl_m: float | None = field(default=None, metadata={"range": (1.0, 500.0)})


@dataclass(frozen=True)
class ClimbSegment:
    """Change height to ``height_agl_m`` at ``climb_rate_m_s`` while flying straight at ``speed_m_s``."""

    type: Literal["climb", "descent"] = "climb"
    height_agl_m: float = field(default=100.0, metadata={"range": (1.0, 500.0)})
    climb_rate_m_s: float = field(default=3.0, metadata={"range": (0.2, 10.0)})
    speed_m_s: float | None = field(default=None, metadata={"range": (0.0, 25.0)})


@dataclass(frozen=True)
class LandingSegment:
    """Stop, descend vertically at ``descent_rate_m_s`` to touchdown and settle (motors on).

    The settle time is ``settle_s`` plus 3 x the mission's vertical_smoothing_s (the smoothed touchdown)."""

    type: Literal["landing"] = "landing"
    descent_rate_m_s: float = field(default=1.0, metadata={"range": (0.1, 5.0)})
    settle_s: float = field(default=2.0, metadata={"range": (0.0, 60.0)})


Segment = (
    RestSegment
    | TakeoffSegment
    | HoverSegment
    | StraightSegment
    | GotoSegment
    | CircleSegment
    | FigureEightSegment
    | LawnmowerSegment
    | ClimbSegment
    | LandingSegment
)

SEGMENT_TYPES: dict[str, type] = {
    "rest": RestSegment,
    "takeoff": TakeoffSegment,
    "hover": HoverSegment,
    "straight": StraightSegment,
    "goto": GotoSegment,
    "circle": CircleSegment,
    "figure_eight": FigureEightSegment,
    "lawnmower": LawnmowerSegment,
    "climb": ClimbSegment,
    "descent": ClimbSegment,
    "landing": LandingSegment,
}


@dataclass(frozen=True)
class MissionConfig:
    """A flight: segments in order, and the limits the planner shapes them with."""

    name: str = "mission"
    min_clearance_m: float = field(default=3.0, metadata={"range": (0.5, 100.0)})  # in flight, above terrain
    accel_m_s2: float = field(default=3.0, metadata={"range": (0.2, 10.0)})  # speed changes along the path
    climb_rate_m_s: float = field(default=2.0, metadata={"range": (0.2, 10.0)})  # height changes in a segment
    turn_tilt_deg: float = field(default=25.0, metadata={"range": (5.0, 45.0)})  # bank of turns between legs
    smoothing_s: float = field(default=0.25, metadata={"range": (0.05, 5.0)})  # Gaussian sigma, horizontal
    vertical_smoothing_s: float = field(default=1.0, metadata={"range": (0.1, 10.0)})  # Gaussian sigma, height
    segments: tuple[Segment, ...] = ()

    @property
    def segment_types(self) -> tuple[str, ...]:
        return tuple(s.type for s in self.segments)


def load_mission(data: dict[str, Any] | None, path: str = "mission") -> MissionConfig:
    """Mission from ``{"preset": NAME, **overrides}`` (``sim_world/missions/NAME.yaml``) or inline keys.

    Overrides merge into the preset key by key; a ``segments`` override replaces the whole list.

    Raises ``ConfigError`` naming the bad key path (unknown key, unknown preset, bad segment type or value).
    """
    if data is not None and not isinstance(data, dict):
        raise ConfigError(
            f"{path}: expected a mapping such as {{preset: NAME}}, got {type(data).__name__} {data!r:.40}"
        )
    data = dict(data or {})
    if "preset" in data:
        name = data.pop("preset")
        data = merge(_read_preset(name, f"{path}.preset"), data)
    segments_data = data.pop("segments", [])
    if not isinstance(segments_data, list):
        raise ConfigError(f"{path}.segments: expected a list, got {type(segments_data).__name__}")
    segments = tuple(_load_segment(s, f"{path}.segments[{i}]") for i, s in enumerate(segments_data))
    mission = load(MissionConfig, data, path)
    if not segments:
        raise ConfigError(f"{path}.segments: a mission needs at least one segment")
    for i, s in enumerate(segments):
        if isinstance(s, CircleSegment | FigureEightSegment) and (s.radius_m is None) == (s.tilt_deg is None):
            raise ConfigError(f"{path}.segments[{i}]: give exactly one of radius_m and tilt_deg")
    return dataclasses.replace(mission, segments=segments)


def preset_names() -> tuple[str, ...]:
    return tuple(sorted(p.stem for p in MISSIONS_DIR.glob("*.yaml")))


def _read_preset(name: Any, path: str) -> dict[str, Any]:
    if not isinstance(name, str) or name not in preset_names():
        raise ConfigError(f"{path}: unknown mission preset {name!r}; available: {', '.join(preset_names())}")
    with open(MISSIONS_DIR / f"{name}.yaml", encoding="utf-8") as f:
        return yaml.safe_load(f)


def _load_segment(data: Any, path: str) -> Segment:
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping, got {type(data).__name__}")
    kind = data.get("type")
    if not isinstance(kind, str) or kind not in SEGMENT_TYPES:
        raise ConfigError(f"{path}.type: {kind!r} is not a segment type; allowed: {', '.join(SEGMENT_TYPES)}")
    return load(SEGMENT_TYPES[kind], data, path)
