"""Running a campaign's jobs: one ordinary run folder per job, resumable, through a local process pool or Ray.

A job runs into a temporary folder beside its run folder and is renamed into place only when it is
complete, with ``job.json`` (its key) inside: a run folder is finished exactly when it exists with the
job's key, and a rerun of a killed campaign runs only the others. A job that raises is reported with its
error; the others go on. CPU-seconds per job are the process's own and its children's (the render worker).
"""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import shutil
import time
import traceback
from collections.abc import Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed

from measurements.config import ConfigError
from measurements.cpu_baseline import PINNED
from measurements.io import atomic_write_text
from scenarios.campaign.plan import Job
from scenarios.cost import cpu_s
from scenarios.software import version_mismatch
from sim_world.export import ensure_dataset
from sim_world.render.stream import start_orphan_watch

JOB_FILE = "job.json"
BACKENDS = ("local", "ray")


def is_finished(job: Job) -> bool:
    path = job.run_dir / JOB_FILE
    if not (path.is_file() and (job.run_dir / "metrics.json").is_file()):
        return False
    try:
        return json.loads(path.read_text()).get("key") == job.key
    except (OSError, ValueError):
        return False


def finished_outcome(job: Job) -> dict:
    """The outcome of a run folder finished earlier (its cost as recorded then)."""
    rec = json.loads((job.run_dir / JOB_FILE).read_text())
    return {
        **_ident(job),
        "status": "ok",
        "passed": rec["passed"],
        "cpu_s": rec["cpu_s"],
        "wall_s": rec["wall_s"],
        "stages_s": rec.get("stages_s"),
        "resumed": True,
    }


def run_job(job: Job) -> dict:
    """Run one job into its run folder (atomically); never raises: a failure is an outcome with its error."""
    os.chdir(job.cwd)  # a Ray worker starts elsewhere; relative scenario paths (caches) are the driver's
    cpu0, wall0 = cpu_s(), time.perf_counter()
    tmp = job.run_dir.parent / f".{job.run_dir.name}.tmp-{os.getpid()}"
    try:
        from scenarios.runner import RunOptions, run_scenario

        if mismatch := version_mismatch(dict(job.versions)):
            raise RuntimeError(f"this node runs {mismatch}: install the campaign's versions here")
        shutil.rmtree(tmp, ignore_errors=True)
        result = run_scenario(
            job.scenario(), RunOptions(out_dir=tmp, variants=job.variants, progress=False, cache_root=job.cache_root)
        )
        cost = {
            "cpu_s": round(cpu_s() - cpu0, 2),
            "wall_s": round(time.perf_counter() - wall0, 2),
            "stages_s": result.metrics.get("stages_s"),
        }
        rec = {"key": job.key, "seed": job.seed, "setting": dict(job.setting.overrides), "passed": result.passed}
        atomic_write_text(tmp / JOB_FILE, json.dumps({**rec, **cost}, indent=2) + "\n")
        if job.run_dir.exists():  # a stale folder of another key
            shutil.rmtree(job.run_dir)
        tmp.rename(job.run_dir)
        return {**_ident(job), "status": "ok", "passed": result.passed, **cost, "resumed": False}
    except Exception as e:
        shutil.rmtree(tmp, ignore_errors=True)
        last = traceback.format_exc().strip().splitlines()[-3:]
        return {
            **_ident(job),
            "status": "failed",
            "error": f"{type(e).__name__}: {e}",
            "traceback": last,
            "cpu_s": round(cpu_s() - cpu0, 2),
            "wall_s": round(time.perf_counter() - wall0, 2),
        }


def _ident(job: Job) -> dict:
    return {"setting": job.setting.id, "seed": job.seed}


def clean_unfinished(jobs: Iterable[Job]) -> None:
    """Remove temporary folders that a killed campaign left (never trusted, never reused)."""
    for parent in {j.run_dir.parent for j in jobs}:
        for tmp in parent.glob(".seed_*.tmp-*"):
            shutil.rmtree(tmp, ignore_errors=True)


def prepare_datasets(jobs: Iterable[Job]) -> None:
    """Simulate (or find cached) every dataset first, one at a time, so that concurrent jobs only read them."""
    seen = set()
    for job in jobs:
        sim = job.scenario().sim
        key = sim.content_hash()
        if key not in seen:
            seen.add(key)
            ensure_dataset(sim, job.cache_root)


def execute(jobs: list[Job], backend: str, n_jobs: int, address: str | None = None) -> Iterator[dict]:
    """Outcomes of ``jobs`` as they finish. With more than one worker, the first job runs alone first, so
    that the others find its clean renders in the cache (seeds differ in noise only, not in poses)."""
    waves = [jobs[:1], jobs[1:]] if n_jobs > 1 else [jobs]
    waves = [w for w in waves if w]
    if waves:
        yield from (_run_ray(waves, n_jobs, address) if backend == "ray" else _run_local(waves, n_jobs))


def local_pool(n_jobs: int) -> ProcessPoolExecutor:
    """A pool of fresh processes (spawned, one job each: no state carried from one run to the next), each of
    which ends itself when this process is gone, however it ended (SIGTERM or SIGKILL included: a killed
    campaign leaves no job running on)."""
    ctx = mp.get_context("spawn")
    return ProcessPoolExecutor(
        max_workers=n_jobs, mp_context=ctx, max_tasks_per_child=1, initializer=start_orphan_watch,
        initargs=(os.getpid(),),
    )  # fmt: skip


def _run_local(waves: list[list[Job]], n_jobs: int) -> Iterator[dict]:
    """The jobs through ``local_pool``."""
    with local_pool(n_jobs) as pool:
        for wave in waves:
            futures = {pool.submit(run_job, job): job for job in wave}
            for fut in as_completed(futures):
                try:
                    yield fut.result()
                except Exception as e:  # the worker process died (killed, out of memory)
                    yield {**_ident(futures[fut]), "status": "failed", "error": f"{type(e).__name__}: {e}"}


def _run_ray(waves: list[list[Job]], n_jobs: int, address: str | None) -> Iterator[dict]:
    """Each job a Ray task (one CPU each). ``address``: an existing cluster (its nodes need this project
    installed and the campaign folder on a shared file system); None starts a local Ray instance."""
    try:
        import ray
    except ImportError:
        raise ConfigError("--backend ray: Ray is not installed; pip install 'mavfusion[ray]'") from None
    started = not ray.is_initialized()
    if started:
        # a Ray worker loads numpy before it runs a job: it needs the pinned kernels' variables at its start
        env = {k: os.environ[k] for k in ("MUJOCO_GL", *PINNED) if k in os.environ}
        kwargs = {"num_cpus": n_jobs} if address is None else {"address": address}
        ray.init(**kwargs, include_dashboard=False, log_to_driver=False, runtime_env={"env_vars": env})
    try:
        task = ray.remote(num_cpus=1, max_retries=0)(run_job)
        for wave in waves:
            pending = {task.remote(job): job for job in wave}
            while pending:
                done, _ = ray.wait(list(pending), num_returns=1)
                job = pending.pop(done[0])
                try:
                    yield ray.get(done[0])
                except Exception as e:  # the worker died
                    yield {**_ident(job), "status": "failed", "error": f"{type(e).__name__}: {e}"}
    finally:
        if started:
            ray.shutdown()
