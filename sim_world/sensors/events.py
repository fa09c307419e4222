"""Scripted sensor events of a scenario's ``timeline:`` (frozen dataclasses) and their loader.

Every event acts on the half-open window [t0_s, t1_s); ``t1_s: null`` means until the end of the flight.
Recovery is the end of the window. The sensor models pick the event types that concern them.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from measurements.config import ConfigError, load

END_MARGIN_S = 1.0  # an event starts at least this long before the flight ends
_NONNEG = {"range": (0.0, None)}
_PROB = {"range": (0.0, 1.0)}


@dataclass(frozen=True)
class _Window:
    """Base: the time window of an event."""

    type: ClassVar[str]
    t0_s: float = field(metadata=_NONNEG)
    t1_s: float | None = field(default=None, metadata=_NONNEG)

    def active(self, t_s: np.ndarray) -> np.ndarray:
        """Boolean mask of the times inside [t0_s, t1_s)."""
        t = np.asarray(t_s)
        end = math.inf if self.t1_s is None else self.t1_s
        return (t >= self.t0_s) & (t < end)


@dataclass(frozen=True)
class GpsOutage(_Window):
    """No fixes at all."""

    type: ClassVar[str] = "gps_outage"


@dataclass(frozen=True)
class GpsDegraded(_Window):
    """Fewer satellites: the error is scaled by ``error_scale`` and so is the reported accuracy."""

    type: ClassVar[str] = "gps_degraded"
    num_sats: int = field(default=5, metadata={"range": (4, 40)})
    error_scale: float = field(default=3.0, metadata={"range": (1.0, 100.0)})


@dataclass(frozen=True)
class GpsMultipath(_Window):
    """A position offset [m, world ENU] while the receiver keeps reporting its nominal accuracy."""

    type: ClassVar[str] = "gps_multipath"
    offset_enu_m: tuple[float, float, float] = (4.0, -3.0, 2.0)


@dataclass(frozen=True)
class BaroOffset(_Window):
    """A constant pressure offset [Pa] (about -12 Pa per metre of apparent climb near sea level)."""

    type: ClassVar[str] = "baro_offset"
    offset_pa: float = -60.0


@dataclass(frozen=True)
class BaroSpike(_Window):
    """Isolated outliers: each sample in the window is hit with ``probability`` by +-``amplitude_pa``."""

    type: ClassVar[str] = "baro_spike"
    amplitude_pa: float = field(default=200.0, metadata=_NONNEG)
    probability: float = field(default=0.2, metadata=_PROB)


@dataclass(frozen=True)
class CameraBlackout(_Window):
    """No stereo frames at all (the renderer skips them)."""

    type: ClassVar[str] = "camera_blackout"


@dataclass(frozen=True)
class CameraDrop(_Window):
    """Each stereo frame in the window is dropped with ``probability``."""

    type: ClassVar[str] = "camera_drop"
    probability: float = field(default=0.3, metadata=_PROB)


Event = GpsOutage | GpsDegraded | GpsMultipath | BaroOffset | BaroSpike | CameraBlackout | CameraDrop
EVENT_TYPES: dict[str, type] = {
    c.type: c for c in (GpsOutage, GpsDegraded, GpsMultipath, BaroOffset, BaroSpike, CameraBlackout, CameraDrop)
}


def load_event(data: Any, path: str = "") -> Event:
    """Build one event from a ``timeline:`` entry, dispatching on its ``type`` key."""
    where = path or "<event>"
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping, got {type(data).__name__}")
    kind = data.get("type")
    if kind not in EVENT_TYPES:
        shown = "missing" if kind is None else repr(kind)
        raise ConfigError(f"{where}.type: {shown} is not an event type; allowed types: {', '.join(EVENT_TYPES)}")
    params = {k: v for k, v in data.items() if k != "type"}
    event = load(EVENT_TYPES[kind], params, path)
    if event.t1_s is not None and event.t1_s <= event.t0_s:
        raise ConfigError(f"{where}.t1_s: {event.t1_s} must be after t0_s = {event.t0_s}")
    return event


def check_timeline(events: tuple[Event, ...], flight_s: float, path: str = "timeline") -> None:
    """Reject, at load, an event that starts less than ``END_MARGIN_S`` before the end of the ``flight_s``
    flight (the planner's duration, within a few samples of the flown one), and GPS outages that overlap one
    another (each outage is its own scoring window)."""
    for i, e in enumerate(events):
        if e.t0_s > flight_s - END_MARGIN_S:
            raise ConfigError(
                f"{path}[{i}].t0_s: {e.t0_s} s is after the end of the flight: the mission lasts {flight_s:.1f} s"
                f" (an event must start at least {END_MARGIN_S:g} s before its end)"
            )
    outages = sorted(
        (e.t0_s, math.inf if e.t1_s is None else e.t1_s, i) for i, e in enumerate(events) if isinstance(e, GpsOutage)
    )
    for (_, end_a, a), (t0_b, _, b) in itertools.pairwise(outages):
        if t0_b < end_a:
            raise ConfigError(f"{path}[{b}]: this gps_outage overlaps {path}[{a}]; merge them or move one")


def of_type(events: tuple[Event, ...] | list[Event], cls: type) -> list:
    """The events of one class, in timeline order."""
    return [e for e in events if isinstance(e, cls)]
