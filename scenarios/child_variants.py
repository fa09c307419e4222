"""The variants that need no frames, run in a child process beside the VO threads.

In the run's own process they would share the interpreter lock with the VO threads, which hand it over at
every OpenCV call: on a later seed of gps_outage_500s the three EKF variants without frames took 26.7
thread-CPU-s beside the VO and 17.5 alone, and the VO 93.8 against 81.8 (``python -m scenarios.run
gps_outage_500s --seed 2`` with ``--variants ekf`` and with the other three, against the whole run). A spawned
child reads the same dataset folder and runs the same code on it, so every estimate is the same bytes.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import pickle
import signal
import traceback
from multiprocessing.connection import Connection
from pathlib import Path
from types import TracebackType

from estimator.config import EkfConfig
from estimator.vo.config import VoConfig
from measurements.euroc.dataset import read_dataset
from scenarios.cost import cpu_s
from scenarios.variants import VariantResult, run_variant
from sim_world.render.stream import start_orphan_watch


class VariantProcessError(RuntimeError):
    """The child process failed in a way that cannot be re-raised as its own error (it died, or its error
    does not pickle); the message says how."""


def _child(conn: Connection, names: tuple[str, ...], root: Path, ekf: EkfConfig, vo: VoConfig, parent: int) -> None:
    """In the child: the variants one after the other; sends ("ok", results, CPU seconds) or ("error", ...)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle (it ends this process)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    start_orphan_watch(parent)
    try:
        ds = read_dataset(root)
        results = {name: run_variant(name, ds, ekf, vo, None) for name in names}
        msg: tuple = ("ok", results, cpu_s(children=False))
    except Exception as e:
        msg = ("error", e, traceback.format_exc())
    try:
        conn.send(msg)
    except (pickle.PicklingError, TypeError, AttributeError):  # an error that does not pickle: its text
        conn.send(("error", None, msg[2] if msg[0] == "error" else traceback.format_exc()))
    conn.close()


class ChildVariants:
    """Starts ``names`` (variants without frames) on the dataset folder ``root`` in a spawned process;
    :meth:`result` waits for them. Use it as a context manager: leaving it ends the child on every path
    (on an error or Ctrl-C at once, without waiting for its variants)."""

    def __init__(self, names: tuple[str, ...], root: Path, ekf: EkfConfig, vo: VoConfig) -> None:
        ctx = mp.get_context("spawn")
        self._conn, child_conn = ctx.Pipe(duplex=False)
        args = (child_conn, names, root, ekf, vo, os.getpid())
        self._proc = ctx.Process(target=_child, args=args, name="variants", daemon=True)
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})  # inherited blocked: no second traceback
        try:
            self._proc.start()
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        child_conn.close()

    def result(self) -> tuple[dict[str, VariantResult], float]:
        """The variants' results by name and the child's CPU seconds; re-raises the child's error."""
        try:
            msg = self._conn.recv()
        except EOFError:
            self._proc.join()
            raise VariantProcessError(f"the variants' process died (exit code {self._proc.exitcode})") from None
        if msg[0] == "error":
            if msg[1] is not None:
                msg[1].add_note(f"raised in the variants' child process:\n{msg[2]}")
                raise msg[1]
            raise VariantProcessError(f"the variants' process failed:\n{msg[2]}")
        return msg[1], msg[2]

    def __enter__(self) -> ChildVariants:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if exc_type is not None:
            self._proc.terminate()
        self._proc.join()
        self._conn.close()
