"""Ctrl-C during a run: one line, exit 130, no traceback, no half run folder, no process left behind."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from scenarios.run import EXIT_INTERRUPTED

pytestmark = [pytest.mark.render, pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")]
ROOT = Path(__file__).resolve().parents[2]
SCENARIO = (
    "name: interrupted\nmission: {preset: ci_low_altitude}\n"
    "timeline: [{type: gps_outage, t0_s: 40.0, t1_s: 60.0}]\nvariants: [ekf, ekf_no_vo]\n"
)


def _children(pid: int) -> list[tuple[int, str]]:
    out = []
    for d in Path("/proc").iterdir():
        try:
            if d.name.isdigit() and (d / "stat").read_text().rsplit(")", 1)[1].split()[1] == str(pid):
                out.append((int(d.name), (d / "cmdline").read_bytes().decode(errors="replace")))
        except OSError:
            continue
    return out


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except OSError:
        return False


def test_ctrl_c_while_rendering(tmp_path) -> None:
    path, out = tmp_path / "s.yaml", tmp_path / "run"
    path.write_text(SCENARIO)
    cmd = [sys.executable, "-m", "scenarios.run", str(path), "--out", str(out), "--no-progress"]
    pipe = subprocess.PIPE
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=pipe, stderr=pipe, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while not any("spawn_main" in c for _, c in _children(p.pid)) and time.monotonic() < deadline:
            assert p.poll() is None, p.communicate()
            time.sleep(0.1)
        time.sleep(1.0)  # the worker is starting up or rendering, the variants without frames running
        kids = [pid for pid, _ in _children(p.pid)]
        assert sum("spawn_main" in c for _, c in _children(p.pid)) == 2  # the render worker, the variants' process
        t = time.monotonic()
        os.killpg(p.pid, signal.SIGINT)  # as a terminal does: the whole process group
        _, err = p.communicate(timeout=30)
        exit_s = time.monotonic() - t
    finally:
        p.kill()
    assert p.returncode == EXIT_INTERRUPTED, err
    assert err.strip() == "python -m scenarios.run: interrupted", err
    assert exit_s < 5.0  # measured ~0.5-1 s on the 2-core machine (the target: 1 s); this only catches hangs
    assert not out.exists()
    time.sleep(0.5)
    assert not [k for k in kids if _alive(k)]
