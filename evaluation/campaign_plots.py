"""Campaign figures (PNG, Agg canvas, atomic): Monte Carlo NEES against its chi^2 band, and per-seed
RMSE per axis as box-and-strip plots, settings side by side.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from evaluation.metrics import AXES
from evaluation.plots import _AXIS_LABEL, _save, _shade_outages


def plot_campaign_nees(
    path: str | Path, nees: Mapping[str, Mapping], windows: Mapping[str, tuple[float, float]], title: str
) -> Path:
    """Ensemble-average NEES over seeds per variant (``nees[variant]`` from ``monte_carlo_nees``), log scale,
    with the 95 % band of chi^2(3 N) / N."""
    fig = Figure(figsize=(9, 4), layout="constrained")
    ax = fig.add_subplot()
    _shade_outages(ax, windows)
    band = None
    for variant, s in nees.items():
        ax.semilogy(s["t_s"], np.maximum(s["anees"], 1e-3), lw=0.9, label=variant)
        band = s["band_95"], s["n_seeds"]
    if band is not None:
        (lo, hi), n = band
        ax.axhline(lo, color="k", ls="--", lw=0.8, label=f"95 % band, χ²({3 * n})/{n}")
        ax.axhline(hi, color="k", ls="--", lw=0.8)
        ax.axhline(3.0, color="0.4", ls=":", lw=0.8, label="3 (expected)")
    ax.set(xlabel="time [s]", ylabel="ensemble-average position NEES", title=title)
    ax.legend(fontsize=8, loc="upper left")
    return _save(fig, Path(path))


def plot_seed_spread(
    path: str | Path,
    values: Mapping[str, Mapping[str, Mapping[str, Sequence[float]]]],
    title: str,
    ylabel: str = "RMSE [m]",
) -> Path:
    """One panel per nav axis; per setting and variant a box (quartiles, whiskers to the extremes) with each
    seed's value as a dot. ``values[axis][setting][variant]`` are the per-seed values."""
    fig = Figure(figsize=(4.2 * len(AXES), 4.2), layout="constrained")
    for k, axis in enumerate(AXES):
        ax = fig.add_subplot(1, len(AXES), k + 1)
        groups = [(s, v, vals) for s, by_var in values.get(axis, {}).items() for v, vals in by_var.items() if vals]
        for i, (_, _, vals) in enumerate(groups):
            ax.boxplot([vals], positions=[i], widths=0.5, whis=(0, 100), showfliers=False)
            jitter = np.linspace(-0.12, 0.12, len(vals)) if len(vals) > 1 else [0.0]
            ax.plot(np.full(len(vals), i) + jitter, vals, "o", ms=4, alpha=0.7)
        ax.set_xticks(range(len(groups)), [f"{v}\n{s}" if s != "base" else v for s, v, _ in groups], fontsize=7)
        ax.set(title=f"{_AXIS_LABEL[axis]}", ylabel=ylabel if k == 0 else None)
        ax.set_yscale("log")
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(title)
    return _save(fig, Path(path))
