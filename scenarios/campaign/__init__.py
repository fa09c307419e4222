"""Monte Carlo campaigns: one scenario over seeds and a grid of settings, summarised across seeds.

``python -m scenarios.campaign NAME_OR_FILE --seeds 10 [--sweep KEY=V1,V2 ...] [--backend local|ray]``
(:mod:`scenarios.campaign.__main__`). Every run is an ordinary run folder under ``OUT/runs/<setting>/seed_<n>/``;
``OUT/campaign.json`` and ``OUT/report.md`` summarise them (:func:`run_campaign`). ``campaign.json`` holds the
figures (``results``, ``nees``, ``gates``, ``passed``: the same whichever backend ran the jobs, in whatever
order, resumed or not) and, apart, ``cost`` (CPU and wall seconds per run: the machine's, not the code's)
and ``versions`` (the libraries the runs were made with, part of every run's key).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path

from evaluation.campaign_plots import plot_campaign_nees, plot_seed_spread
from evaluation.metrics import AXES
from measurements.io import atomic_write_text
from measurements.variants import kind_of
from scenarios.campaign.aggregate import campaign_gates, monte_carlo_nees, read_docs, results
from scenarios.campaign.execute import clean_unfinished, execute, finished_outcome, is_finished, prepare_datasets
from scenarios.campaign.plan import Plan
from scenarios.campaign.report import write_campaign_report

FIGURE_KEYS = ("scenario", "seeds", "settings", "variants", "windows", "runs", "results", "nees", "gates", "passed")


def run_campaign(
    plan: Plan,
    out_dir: Path,
    backend: str = "local",
    n_jobs: int = 1,
    address: str | None = None,
    log: Callable[[str], None] = print,
) -> dict:
    """Run the plan's unfinished jobs, then summarise every finished run folder; returns campaign.json."""
    out_dir = Path(out_dir)
    wall0 = time.perf_counter()
    jobs = list(plan.jobs)
    clean_unfinished(jobs)
    outcomes = {(j.setting.id, j.seed): finished_outcome(j) for j in jobs if is_finished(j)}
    todo = [j for j in jobs if (j.setting.id, j.seed) not in outcomes]
    log(f"campaign {plan.name}: {len(jobs)} runs, {len(outcomes)} already finished, {len(todo)} to run")
    prepare_datasets(todo)
    for o in execute(todo, backend, n_jobs, address):
        outcomes[(o["setting"], o["seed"])] = o
        status = "ok" if o["status"] == "ok" else f"FAILED: {o['error']}"
        log(f"  {o['setting']} seed {o['seed']}: {status} ({o.get('cpu_s', 0):.0f} CPU-s)")
    doc = summarise(plan, out_dir, outcomes)
    doc["cost"] = _cost(plan, outcomes, time.perf_counter() - wall0, backend, n_jobs)
    doc["versions"] = dict(plan.jobs[0].versions) if plan.jobs else {}
    atomic_write_text(out_dir / "campaign.json", json.dumps(doc, indent=2, allow_nan=False) + "\n")
    write_campaign_report(out_dir / "report.md", doc, _plots(plan, out_dir, doc))
    return doc


def summarise(plan: Plan, out_dir: Path, outcomes: dict) -> dict:
    """The figures of campaign.json from the finished run folders (no timing in them)."""
    windows: dict[str, tuple[float, float]] = {}
    runs, res, nees, gates = [], {}, {}, []
    for setting in plan.settings:
        sid = setting.id
        done = {}
        for job in (j for j in plan.jobs if j.setting == setting):
            o = outcomes[(sid, job.seed)]
            entry = {
                "setting": sid,
                "seed": job.seed,
                "status": o["status"],
                "run_dir": job.run_dir.relative_to(out_dir.absolute()).as_posix(),
            }
            if o["status"] == "ok":
                done[job.seed] = job.run_dir
            else:
                entry["error"] = o["error"]
                entry["traceback"] = o.get("traceback", [])  # its last lines: where it failed
            runs.append(entry)
        if not done:
            continue
        docs = read_docs(done)
        first_variant = next(iter(next(iter(docs.values()))["variants"].values()))
        windows = {w: (v["t0"], v["t1"]) for w, v in first_variant["windows"].items()}
        res[sid] = results(docs)
        nees[sid] = {}
        for variant in plan.variants:
            if kind_of(variant).covariance and (s := monte_carlo_nees(done, variant, windows)) is not None:
                nees[sid][variant] = s
        gates += campaign_gates(sid, plan.scenarios[sid].gates, docs)
    all_ok = all(r["status"] == "ok" for r in runs)
    return {
        "scenario": plan.name,
        "seeds": list(plan.seeds),
        "settings": [{"id": s.id, "overrides": dict(s.overrides)} for s in plan.settings],
        "variants": list(plan.variants),
        "windows": {k: list(v) for k, v in windows.items()},
        "runs": runs,
        "results": res,
        "nees": nees,
        "gates": gates,
        "passed": all_ok and all(g["passed"] for g in gates),
    }


def figures(doc: dict) -> dict:
    """campaign.json without its cost block: what two campaigns of the same plan must agree on."""
    return {k: doc[k] for k in FIGURE_KEYS}


def _cost(plan: Plan, outcomes: dict, wall_s: float, backend: str, n_jobs: int) -> dict:
    runs = [
        {
            "setting": j.setting.id,
            "seed": j.seed,
            "cpu_s": outcomes[(j.setting.id, j.seed)].get("cpu_s"),
            "wall_s": outcomes[(j.setting.id, j.seed)].get("wall_s"),
            "stages_s": outcomes[(j.setting.id, j.seed)].get("stages_s"),
            "resumed": outcomes[(j.setting.id, j.seed)].get("resumed", False),
        }
        for j in plan.jobs
    ]
    ran = [r for r in runs if not r["resumed"] and r["cpu_s"] is not None]
    return {
        "backend": backend,
        "jobs": n_jobs,
        "wall_s": round(wall_s, 1),
        "runs_per_hour": round(3600.0 * len(ran) / wall_s, 2) if ran and wall_s > 0 else None,
        "cpu_s_per_run_mean": round(sum(r["cpu_s"] for r in ran) / len(ran), 1) if ran else None,
        "runs": runs,
    }


def _plots(plan: Plan, out_dir: Path, doc: dict) -> list[Path]:
    plots: list[Path] = []
    windows = {k: tuple(v) for k, v in doc["windows"].items()}
    for sid, by_variant in doc["nees"].items():
        if by_variant:
            path = out_dir / "plots" / f"nees_{sid}.png"
            plots.append(plot_campaign_nees(path, by_variant, windows, f"{plan.name} ({sid}): Monte Carlo NEES"))
    for window in windows:
        for truth, prefix in (("true", "rmse_m"), ("paper", "truth.paper.rmse_m")):
            values = {a: _per_seed(doc["results"], window, f"{prefix}.{a}") for a in AXES}
            if any(vals for by_s in values.values() for by_v in by_s.values() for vals in by_v.values()):
                title = f"{plan.name}: RMSE per seed over {window} ({truth} truth)"
                plots.append(plot_seed_spread(out_dir / "plots" / f"rmse_{window}_{truth}.png", values, title))
    return plots


def _per_seed(res: dict, window: str, metric: str) -> dict[str, dict[str, list[float]]]:
    """``setting -> variant -> per-seed values`` of one metric over one window."""
    out: dict[str, dict[str, list[float]]] = {}
    for sid, by_variant in res.items():
        for variant, by_window in by_variant.items():
            s = by_window.get(window, {}).get(metric)
            if s is not None:
                out.setdefault(sid, {})[variant] = [x for x in s["per_seed"].values() if x is not None]
    return out
