"""Records in arrival order: the estimator's input (DESIGN.md §2: a late measurement carries its arrival time).

Ties keep one fixed order (IMU, GPS, barometer, relative pose, stereo frame), so that the same records give the
same stream, and the same estimate, whoever assembles them (``estimator.run`` or the scenario runner).
"""

from __future__ import annotations

import heapq
from collections.abc import Iterable, Iterator, Sequence

from measurements import ImuSample, Measurement

_PRIORITY = {"ImuSample": 0, "GpsFix": 1, "BaroSample": 2, "RelativePose": 3, "StereoFrame": 4}


def arrival_s(record: Measurement) -> float:
    """When a record reaches the estimator (IMU at its sample time)."""
    if isinstance(record, ImuSample):
        return record.t_s
    t = getattr(record, "arrival_s", None)
    return float(t) if t is not None else float(record.t_arrival_s)  # type: ignore[union-attr]


def _key(record: Measurement) -> tuple[float, int]:
    return arrival_s(record), _PRIORITY[type(record).__name__]


def merge_streams(*streams: Iterable[Measurement]) -> Iterator[Measurement]:
    """Merge streams that are each in arrival order into one stream in arrival order (lazy)."""
    return heapq.merge(*streams, key=_key)


def sort_by_arrival(records: Sequence[Measurement]) -> list[Measurement]:
    return sorted(records, key=_key)
