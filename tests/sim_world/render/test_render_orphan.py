"""A run killed with SIGKILL leaves no render worker and no multiprocessing resource tracker behind."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.render

ROOT = Path(__file__).resolve().parents[3]
# A stand-in for the runner: it takes one frame from the worker, says the pids, and waits (as a VO would).
CHILD = """
import sys, time, numpy as np
from multiprocessing import active_children, resource_tracker
from sim_world.render import CameraConfig, RenderWorldConfig
from sim_world.render.stream import stream_frames
from sim_world.terrain import TerrainConfig
n = 200
gen = stream_frames(RenderWorldConfig(texture_px=1024, trees=50, buildings=10, cars=4), CameraConfig(),
                    TerrainConfig(), 11, np.arange(n) * 0.1, np.tile([0.0, 0.0, 10.0], (n, 1)),
                    np.tile(np.diag([1.0, -1.0, -1.0]), (n, 1, 1)), queue_size=1)
next(gen)
print(*[p.pid for p in active_children()], resource_tracker._resource_tracker._pid, flush=True)
time.sleep(600)
"""


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state not in ("Z", "X")  # a zombie has exited (its new parent reaps it)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sigkill_of_the_runner_ends_the_worker_and_the_resource_tracker_within_2_s() -> None:
    child = subprocess.Popen([sys.executable, "-c", CHILD], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    try:
        pids = [int(p) for p in child.stdout.readline().split()]
        assert len(pids) == 2 and all(_alive(p) for p in pids), pids
        os.kill(child.pid, signal.SIGKILL)
        child.wait()
        deadline = time.monotonic() + 2.0
        while any(_alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not any(_alive(p) for p in pids), f"still alive 2 s after SIGKILL: {[p for p in pids if _alive(p)]}"
    finally:
        child.kill()
