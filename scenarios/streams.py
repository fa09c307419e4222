"""Time-ordered measurement streams for each estimator variant, and a fan-out of one frame stream to
several consumers (the VO variants share one rendering pass)."""

from __future__ import annotations

import heapq
import queue
import threading
from collections.abc import Iterable, Iterator, Sequence
from typing import Any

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


_DONE = object()


class FanOut:
    """Feeds every item of ``source`` to ``n`` consumers through bounded queues (a producer thread)."""

    def __init__(self, source: Iterable[Any], n: int, maxsize: int = 64) -> None:
        self._queues: list[queue.Queue] = [queue.Queue(maxsize) for _ in range(n)]
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, args=(source,), daemon=True)
        self._thread.start()

    def _run(self, source: Iterable[Any]) -> None:
        try:
            for item in source:
                for q in self._queues:
                    q.put(item)
        except BaseException as e:  # re-raised in the consumers
            self._error = e
        finally:
            for q in self._queues:
                q.put(_DONE)

    def consumer(self, i: int) -> Iterator[Any]:
        q = self._queues[i]
        while True:
            item = q.get()
            if item is _DONE:
                if self._error is not None:
                    raise self._error  # the source's own error (e.g. no GL), for every consumer
                return
            yield item
