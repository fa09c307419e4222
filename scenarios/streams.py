"""A fan-out of one frame stream to several consumers (the VO variants share one rendering pass); the
arrival-order merge of the records is the estimator's (``estimator.arrival``, re-exported here)."""

from __future__ import annotations

import queue
import threading
from collections.abc import Iterable, Iterator
from typing import Any

from estimator.arrival import arrival_s, merge_streams, sort_by_arrival

__all__ = ["FanOut", "arrival_s", "merge_streams", "sort_by_arrival"]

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
