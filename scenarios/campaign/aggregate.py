"""A campaign's figures from its run folders: statistics over seeds, Monte Carlo NEES, gates on a statistic
with the bootstrap interval of that statistic (how far another draw of as many seeds could move it).

Everything here is computed from the files of finished run folders (metrics.json, ``<variant>.tum``,
``<variant>.cov.csv``, ``ground_truth.tum``), so the figures do not depend on which backend ran a job,
in which order, or whether the campaign was resumed.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from scipy.stats import chi2

from evaluation.gates import Gate, GateError, evaluate_gate, format_gate, passes
from evaluation.metrics import AXES
from evaluation.metrics_json import read_metrics_json
from evaluation.trajectory_io import GROUND_TRUTH_NAME, read_estimate, read_tum
from measurements.config import ConfigError

# Per window, the metrics a campaign summarises (dotted paths into the window dict).
METRICS = (
    *(f"rmse_m.{a}" for a in AXES),
    "rmse_horizontal_m",
    "ate_rmse_m",
    "max_error_m",
    "rpe_drift_pct",
    "nees_pos_mean",
    *(f"truth.paper.rmse_m.{a}" for a in AXES),
    "truth.paper.rmse_horizontal_m",
    "truth.paper.ate_rmse_m",
)
NEES_GRID_HZ = 1.0  # the ensemble NEES is taken on a 1 Hz grid (consecutive 100 Hz samples say little more)
BOOTSTRAP_RESAMPLES = 4000  # resamples of the seeds behind a gate's interval, from a fixed generator
BOOTSTRAP_MIN_SEEDS = 5  # under this many seeds a resampled statistic says nothing useful: no interval


def read_campaign(folder: Path) -> dict:
    """A campaign folder's ``campaign.json``; ConfigError naming the file where it is missing or not JSON."""
    path = folder / "campaign.json"
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise ConfigError(f"{path}: not a readable campaign.json ({e})") from e


def statistic(values: Sequence[float], stat: str) -> float:
    """``median``, ``mean``, ``min``, ``max`` or ``pNN`` (the NN-th percentile, linear interpolation)."""
    return float(_statistic_of_rows(np.asarray(values, float)[None, :], stat)[0])


def _statistic_of_rows(v: np.ndarray, stat: str) -> np.ndarray:
    """``statistic`` of each row of ``v``."""
    if stat.startswith("p"):
        return np.percentile(v, float(stat[1:]), axis=1)
    return {"median": np.median, "mean": np.mean, "min": np.min, "max": np.max}[stat](v, axis=1)


def bootstrap_interval(values: Sequence[float], stat: str, level: float = 0.95) -> list[float] | None:
    """The percentile-bootstrap interval of ``statistic(values, stat)``: the seeds resampled with replacement
    BOOTSTRAP_RESAMPLES times (a fixed generator: the same values give the same interval), the central ``level``
    of the resampled statistics. None under BOOTSTRAP_MIN_SEEDS values.

    It is how far the statistic could land on another draw of as many seeds, so a gate whose threshold lies
    inside it passes or fails by the luck of the seeds (the share of k-seed subsets that fail is
    ``scenarios.campaign.seed_luck``'s). Its ends are resampled statistics: over ten seeds a median takes few
    values, so an end can sit one of them further out under another generator."""
    v = np.asarray(values, float)
    if len(v) < BOOTSTRAP_MIN_SEEDS:
        return None
    rows = np.random.default_rng(0).integers(0, len(v), size=(BOOTSTRAP_RESAMPLES, len(v)))
    resampled = _statistic_of_rows(v[rows], stat)
    tail = 50.0 * (1.0 - level)
    return [float(x) for x in np.percentile(resampled, [tail, 100.0 - tail])]


def summary(per_seed: Mapping[int, float | None]) -> dict:
    """median, mean, IQR (25th and 75th percentiles), min, max over the seeds with a value, and each seed's."""
    vals = [v for v in per_seed.values() if v is not None and math.isfinite(v)]
    out: dict = {"n": len(vals), "per_seed": {str(s): v for s, v in sorted(per_seed.items())}}
    if vals:
        out.update(
            median=statistic(vals, "median"),
            mean=statistic(vals, "mean"),
            iqr=[statistic(vals, "p25"), statistic(vals, "p75")],
            min=min(vals),
            max=max(vals),
        )
    else:
        out.update(median=None, mean=None, iqr=None, min=None, max=None)
    return out


def _get(node: Mapping, dotted: str) -> float | None:
    for key in dotted.split("."):
        if not isinstance(node, Mapping) or key not in node:
            return None
        node = node[key]
    return float(node) if isinstance(node, int | float) and not isinstance(node, bool) else None


def results(docs: Mapping[int, Mapping]) -> dict:
    """``variant -> window -> metric -> summary`` over the metrics.json documents of one setting's seeds."""
    out: dict = {}
    first = next(iter(docs.values()))
    for variant, v in first["variants"].items():
        for window in v["windows"]:
            for metric in METRICS:
                per_seed = {
                    seed: _get(d["variants"].get(variant, {}).get("windows", {}).get(window, {}), metric)
                    for seed, d in docs.items()
                }
                if any(x is not None for x in per_seed.values()):
                    out.setdefault(variant, {}).setdefault(window, {})[metric] = summary(per_seed)
    return out


def campaign_gates(setting: str, gates: Sequence[Gate], docs: Mapping[int, Mapping]) -> list[dict]:
    """Each gate on its statistic (``gate.stat``) of the per-seed values; a seed without a value fails it.

    Beside the verdict: ``interval_95``, the statistic's bootstrap interval over the seeds
    (``bootstrap_interval``), and ``decisive``, whether the whole interval gives the verdict (None without an
    interval). An undecided gate still passes or fails on its value; the flag says how much that verdict
    owes to the seeds drawn."""
    out = []
    for gate in gates:
        per_seed: dict[int, float | None] = {}
        for seed, doc in docs.items():
            try:
                per_seed[seed] = evaluate_gate(doc["variants"], gate)["value"]
            except GateError:
                per_seed[seed] = None
        vals = list(per_seed.values())
        value = None if not vals or any(v is None for v in vals) else statistic(vals, gate.stat)
        ok = value is not None and passes(value, gate.threshold, gate.comparison)
        interval = None if value is None else bootstrap_interval(vals, gate.stat)
        decisive = None
        if interval is not None:
            decisive = all(passes(end, gate.threshold, gate.comparison) == ok for end in interval)
        result = {
            "setting": setting,
            "variant": gate.variant,
            "window": gate.window,
            "metric": gate.metric,
            "truth": gate.truth,
            "stat": gate.stat,
            "value": value,
            "threshold": gate.threshold,
            "comparison": gate.comparison,
            "passed": bool(ok),
            "interval_95": interval,
            "decisive": decisive,
            "per_seed": {str(s): v for s, v in sorted(per_seed.items())},
        }
        if gate.ratio_to is not None:
            result["ratio_to"] = gate.ratio_to
        result["message"] = f"[{setting}] " + format_gate(result) + _interval_note(interval, decisive)
        out.append(result)
    return out


def _interval_note(interval: list[float] | None, decisive: bool | None) -> str:
    if interval is None:
        return ""
    verdict = "decisive" if decisive else "undecided: the threshold lies inside it"
    return f" (95 % bootstrap interval {interval[0]:.4g} to {interval[1]:.4g}, {verdict})"


def monte_carlo_nees(
    run_dirs: Mapping[int, Path], variant: str, windows: Mapping[str, tuple[float, float]]
) -> dict | None:
    """The ensemble-average position NEES over seeds at each time of a 1 Hz grid (ov_eval / MINS style):
    for N seeds, N * ANEES(t) ~ chi^2(3 N) for a consistent filter, so its two-sided 95 % band is
    chi^2_{0.025, 0.975}(3 N) / N. Returns the series, the band, and per window the mean and the fraction of
    grid times inside the band; None when the variant has no covariance."""
    nees_rows = []
    grid = None
    for _, run_dir in sorted(run_dirs.items()):
        est, gt = read_estimate(run_dir, variant), read_tum(Path(run_dir) / f"{GROUND_TRUTH_NAME}.tum")
        if not np.any(est.P_p_nb_m2):
            return None
        if grid is None:
            t0, t1 = max(est.t_s[0], gt.t_s[0]), min(est.t_s[-1], gt.t_s[-1])
            grid = np.arange(math.ceil(t0), math.floor(t1) + 1e-9, 1.0 / NEES_GRID_HZ)
        err = np.column_stack(
            [np.interp(grid, est.t_s, est.p_nb_m[:, i]) - np.interp(grid, gt.t_s, gt.p_nb_m[:, i]) for i in range(3)]
        )
        P = np.stack([np.interp(grid, est.t_s, est.P_p_nb_m2[:, i, j]) for i in range(3) for j in range(3)], -1)
        P = P.reshape(-1, 3, 3)
        nees_rows.append(np.einsum("ni,ni->n", err, np.linalg.solve(P, err[..., None])[..., 0]))
    if grid is None:
        return None
    n = len(nees_rows)
    anees = np.mean(nees_rows, axis=0)
    lo, hi = (float(x) for x in chi2.ppf([0.025, 0.975], 3 * n) / n)
    per_window = {}
    for name, (a, b) in windows.items():
        sel = (grid >= a) & (grid <= b)
        if np.any(sel):
            inside = (anees[sel] >= lo) & (anees[sel] <= hi)
            per_window[name] = {"anees_mean": float(np.mean(anees[sel])), "fraction_in_band": float(np.mean(inside))}
    return {
        "n_seeds": n,
        "dof": 3 * n,
        "band_95": [lo, hi],
        "windows": per_window,
        "t_s": grid.tolist(),
        "anees": anees.tolist(),
    }


def read_docs(run_dirs: Mapping[int, Path]) -> dict[int, dict]:
    return {seed: read_metrics_json(Path(d) / "metrics.json") for seed, d in sorted(run_dirs.items())}
