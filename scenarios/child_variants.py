"""The variants that need no frames, run in a child process beside the VO threads.

In the run's own process they would share the interpreter lock with the VO threads, which hand it over at
every OpenCV call: on a later seed of gps_outage_500s the three EKF variants without frames took 26.7
thread-CPU-s beside the VO and 17.5 alone, and the VO 93.8 against 81.8 (``python -m scenarios.run
gps_outage_500s --seed 2`` with ``--variants ekf`` and with the other three, against the whole run). A spawned
child reads the same dataset folder and runs the same code on it, so every estimate is the same bytes.
"""

from __future__ import annotations

import multiprocessing as mp
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from types import TracebackType

from estimator.config import EkfConfig
from estimator.vo.config import VoConfig
from measurements.euroc.dataset import read_dataset
from scenarios.cost import cpu_s
from scenarios.variants import VariantResult, run_variant


def _run(names: tuple[str, ...], root: Path, ekf: EkfConfig, vo: VoConfig) -> tuple[dict[str, VariantResult], float]:
    """In the child: the variants one after the other, and this process's CPU seconds (its start included)."""
    ds = read_dataset(root)
    results = {name: run_variant(name, ds, ekf, vo, None) for name in names}
    return results, cpu_s(children=False)


class ChildVariants:
    """Starts ``names`` (variants without frames) on the dataset folder ``root`` in a spawned process;
    :meth:`result` waits for them. Use it as a context manager, so that the child is reaped on every path."""

    def __init__(self, names: tuple[str, ...], root: Path, ekf: EkfConfig, vo: VoConfig) -> None:
        self._pool = ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("spawn"))
        self._future = self._pool.submit(_run, names, root, ekf, vo)

    def result(self) -> tuple[dict[str, VariantResult], float]:
        """The variants' results by name and the child's CPU seconds; re-raises the child's error."""
        return self._future.result()

    def __enter__(self) -> ChildVariants:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)
