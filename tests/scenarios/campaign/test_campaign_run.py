"""Campaigns end to end on a cheap scenario (no images): exit codes, campaign.json, a failing run reported
while the others go on, resume after a kill, and same seed same bytes under a second busy process."""

from __future__ import annotations

import dataclasses
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from scenarios.campaign import figures, run_campaign
from scenarios.campaign.__main__ import main
from scenarios.campaign.execute import run_job
from scenarios.campaign.plan import make_plan
from scenarios.run import EXIT_GATE_FAILED, EXIT_OK, EXIT_USAGE
from scenarios.software import software_versions

CHEAP = """name: cheap
mission: {preset: ci_low_altitude}
timeline: [{type: gps_outage, t0_s: 40.0, t1_s: 60.0}]
variants: [ekf_no_vo, ekf_ideal_vo]
gates:
  - {variant: ekf_ideal_vo, window: gps_outage, metric: rmse_m.x, threshold: 50.0}
  - {variant: ekf_ideal_vo, window: gps_outage, metric: rmse_m.x, threshold: 50.0, truth: paper, stat: max}
"""
RUN_FILES = ("ground_truth.tum", "paper_truth.tum", "ekf_no_vo.tum", "ekf_no_vo.cov.csv", "ekf_ideal_vo.tum")


def _scenario(tmp_path: Path) -> Path:
    path = tmp_path / "cheap.yaml"
    path.write_text(CHEAP)
    return path


def without_timing(doc: dict) -> dict:
    """metrics.json less what the machine decides (wall and CPU times)."""
    out = {k: v for k, v in doc.items() if k not in ("wall_s", "stages_s")}
    out["variants"] = {n: {k: x for k, x in v.items() if k != "timing"} for n, v in doc["variants"].items()}
    return out


def test_bad_usage_is_exit_2(tmp_path, capsys) -> None:
    assert main(["no_such_scenario"]) == EXIT_USAGE
    assert main([str(_scenario(tmp_path)), "--seeds", "x"]) == EXIT_USAGE
    assert main([str(_scenario(tmp_path)), "--sweep", "vo.bogus=1"]) == EXIT_USAGE
    assert main([str(_scenario(tmp_path)), "--address", "ray://h:1"]) == EXIT_USAGE
    err = capsys.readouterr().err
    assert "vo.bogus: unknown key" in err and "only with --backend ray" in err and "Traceback" not in err


def test_failing_runs_are_reported_others_go_on_and_a_killed_campaign_resumes(tmp_path, capsys) -> None:
    out = tmp_path / "c"
    args = [str(_scenario(tmp_path)), "--seeds", "1-2", "--sweep", "timeline.0.t0_s=40.0,0.0", "--out", str(out)]
    assert main(args) == EXIT_GATE_FAILED  # GPS lost from take-off: those runs fail (no estimate to score)
    first = json.loads((out / "campaign.json").read_text())
    status = {(r["setting"], r["seed"]): r["status"] for r in first["runs"]}
    good, bad = "timeline.0.t0_s=40.0", "timeline.0.t0_s=0.0"
    assert status == {(good, 1): "ok", (good, 2): "ok", (bad, 1): "failed", (bad, 2): "failed"}
    assert all("no estimate sample" in r["error"] for r in first["runs"] if r["status"] == "failed")
    assert set(first["results"]) == {good} and all(g["passed"] for g in first["gates"])
    assert first["results"][good]["ekf_ideal_vo"]["gps_outage"]["rmse_m.x"]["n"] == 2
    assert "truth.paper.rmse_m.z" in first["results"][good]["ekf_no_vo"]["full"]
    report = (out / "report.md").read_text()
    assert "## Failed runs" in report and "paper-truth x" in report and "Monte Carlo NEES" in report
    assert (out / "plots" / f"nees_{good}.png").is_file() and (out / "plots" / "rmse_gps_outage_paper.png").is_file()
    for f in RUN_FILES:
        assert (out / "runs" / good / "seed_1" / f).is_file(), f

    # As a kill leaves it: one run folder missing, a half-written temporary folder beside it.
    run2 = out / "runs" / good / "seed_2"
    tum_before = (run2 / "ekf_ideal_vo.tum").read_bytes()
    shutil.rmtree(run2)
    half = out / "runs" / good / ".seed_2.tmp-12345"
    half.mkdir()
    (half / "metrics.json").write_text("{")
    capsys.readouterr()
    assert main(args) == EXIT_GATE_FAILED
    log = capsys.readouterr().out
    assert "4 runs, 1 already finished, 3 to run" in log  # the missing run and the two that failed
    again = json.loads((out / "campaign.json").read_text())
    assert figures(again) == figures(first) and not half.exists()
    assert (run2 / "ekf_ideal_vo.tum").read_bytes() == tum_before
    resumed = {(r["setting"], r["seed"]): r["resumed"] for r in again["cost"]["runs"]}
    assert resumed[(good, 1)] and not resumed[(good, 2)]


def test_same_seed_same_bytes_under_a_second_busy_process(tmp_path) -> None:
    plan = make_plan(str(_scenario(tmp_path)), (5,), [], None, tmp_path / "quiet", tmp_path / "cache")
    quiet = run_job(plan.jobs[0])
    busy_plan = make_plan(str(_scenario(tmp_path)), (5,), [], None, tmp_path / "busy", tmp_path / "cache")
    burner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        busy = run_job(busy_plan.jobs[0])
    finally:
        burner.kill()
        burner.wait()
    assert quiet["status"] == busy["status"] == "ok"
    a, b = plan.jobs[0].run_dir, busy_plan.jobs[0].run_dir
    for f in RUN_FILES:
        assert (a / f).read_bytes() == (b / f).read_bytes(), f
    docs = [json.loads((d / "metrics.json").read_text()) for d in (a, b)]
    assert without_timing(docs[0]) == without_timing(docs[1])
    assert docs[0]["versions"] == software_versions()


def test_a_job_under_other_library_versions_fails_with_the_difference_named(tmp_path) -> None:
    """A Ray node with another MuJoCo would fly another flight: its job fails, saying so, and nothing is written."""
    job = make_plan(str(_scenario(tmp_path)), (5,), [], None, tmp_path / "out", tmp_path / "cache").jobs[0]
    other = dataclasses.replace(job, versions=tuple(sorted({**software_versions(), "mujoco": "0.0.1"}.items())))
    out = run_job(other)
    assert out["status"] == "failed" and "mujoco" in out["error"] and "0.0.1" in out["error"], out
    assert not job.run_dir.exists()


def test_campaign_gate_failure_is_exit_1(tmp_path) -> None:
    path = tmp_path / "strict.yaml"
    path.write_text(CHEAP.replace("threshold: 50.0}\n", "threshold: 1.0e-6}\n", 1))
    plan = make_plan(str(path), (1,), [], ("ekf_ideal_vo",), tmp_path / "c", tmp_path / "cache")
    doc = run_campaign(plan, tmp_path / "c", log=lambda _: None)
    assert not doc["passed"] and [g["passed"] for g in doc["gates"]] == [False, True]
    assert main([str(path), "--seeds", "1", "--variants", "ekf_ideal_vo", "--out", str(tmp_path / "c")]) == (
        EXIT_GATE_FAILED
    )
    assert doc["cost"]["runs"][0]["cpu_s"] > 0 and doc["cost"]["runs_per_hour"] > 0


@pytest.mark.parametrize("seeds", ["0-0"])
def test_seed_zero_is_allowed(tmp_path, seeds: str) -> None:
    plan = make_plan(str(_scenario(tmp_path)), (0,), [], None, tmp_path / "c", tmp_path / "cache")
    assert plan.jobs[0].run_dir.name == "seed_0" and EXIT_OK == 0


POOL_THEN_WAIT = """
import multiprocessing as mp, time
from scenarios.campaign.execute import local_pool
if __name__ == "__main__":
    pool = local_pool(2)
    jobs = [pool.submit(time.sleep, 120.0) for _ in range(2)]
    while len(mp.active_children()) < 2:
        time.sleep(0.05)
    print(" ".join(str(p.pid) for p in mp.active_children()), flush=True)
    time.sleep(120.0)
"""


def _running(pid: int) -> bool:
    """Whether ``pid`` is a live process (a zombie, dead but not yet reaped, is not)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (FileNotFoundError, ProcessLookupError):
        return False


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_a_campaign_killed_with_sigterm_leaves_no_job_running() -> None:
    """SIGTERM (or SIGKILL) to a campaign's main process, which no handler sees, ends its pool's jobs too: each
    worker watches its parent (before the fix they ran their jobs to the end)."""
    import signal
    import time

    main_proc = subprocess.Popen([sys.executable, "-c", POOL_THEN_WAIT], stdout=subprocess.PIPE, text=True)
    try:
        workers = [int(p) for p in main_proc.stdout.readline().split()]
        assert len(workers) == 2 and all(_running(p) for p in workers)
        main_proc.send_signal(signal.SIGTERM)
        main_proc.wait(timeout=30)
        deadline = time.monotonic() + 30.0  # the watch polls every 0.2 s; the jobs would sleep 120 s
        while any(_running(p) for p in workers) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_running(p) for p in workers)
    finally:
        main_proc.kill()
        main_proc.wait()
