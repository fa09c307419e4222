"""Report figures (PNG via matplotlib's Agg canvas, no pyplot state), written atomically.

- ``error_<variant>.png``: position error with its ±3σ band per nav axis (paper Figs. 16-20).
- ``paths_ne.png``: north-east paths of truth and each variant (paper Fig. 21).
- ``altitude.png``: altitude over time, truth and each variant (paper Fig. 14).
- ``nis_<variant>.png``: normalized innovation squared per sensor with its gate (PX4 aid-source style).

GPS-outage windows are shaded. Long series are decimated to at most ``MAX_POINTS`` points per line.
"""

from __future__ import annotations

import io
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from evaluation.align import Alignment, align, associate
from evaluation.frames import NavTrack
from evaluation.metrics import AXES, FULL_WINDOW
from measurements import EstimateTrack, UpdateRecord
from measurements.io import atomic_write_bytes

MAX_POINTS = 4000
_AXIS_LABEL = {"x": "north x", "y": "east y", "z": "down z"}


def _step(n: int) -> int:
    return max(1, -(-n // MAX_POINTS))


def _shade_outages(ax: Axes, windows: Mapping[str, tuple[float, float]]) -> None:
    for name, (t0, t1) in windows.items():
        if name != FULL_WINDOW:
            ax.axvspan(t0, t1, color="0.85", zorder=0, label="GPS outage" if name == _first_outage(windows) else None)


def _first_outage(windows: Mapping[str, tuple[float, float]]) -> str | None:
    return next((n for n in windows if n != FULL_WINDOW), None)


def _save(fig: Figure, path: Path) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, metadata={"Software": None})
    atomic_write_bytes(path, buf.getvalue())
    return path


def plot_errors(
    path: str | Path,
    variant: str,
    t_s: np.ndarray,
    err_m: np.ndarray,
    sigma_m: np.ndarray | None,
    windows: Mapping[str, tuple[float, float]],
) -> Path:
    """Error (blue) and ±3σ (red) per nav axis over time; ``sigma_m`` None when there is no covariance."""
    fig = Figure(figsize=(10, 7), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    s = slice(None, None, _step(t_s.size))
    for k, (ax, axis) in enumerate(zip(axes, AXES, strict=True)):
        _shade_outages(ax, windows)
        ax.plot(t_s[s], err_m[s, k], color="tab:blue", lw=0.8, label="error")
        if sigma_m is not None:
            ax.plot(t_s[s], 3 * sigma_m[s, k], color="tab:red", lw=0.8, label="±3σ")
            ax.plot(t_s[s], -3 * sigma_m[s, k], color="tab:red", lw=0.8)
        ax.set_ylabel(f"{_AXIS_LABEL[axis]} [m]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", fontsize="small")
    axes[0].set_title(f"{variant}: position error in nav (NED)")
    axes[-1].set_xlabel("time [s]")
    return _save(fig, Path(path))


def plot_paths(
    path: str | Path,
    gt: NavTrack,
    estimates: Mapping[str, NavTrack],
    windows: Mapping[str, tuple[float, float]],
) -> Path:
    """North-east paths of truth and each (aligned) estimate."""
    fig = Figure(figsize=(8, 8), layout="constrained")
    ax = fig.subplots()
    s = slice(None, None, _step(gt.t_s.size))
    ax.plot(gt.p_nb_m[s, 1], gt.p_nb_m[s, 0], color="k", lw=1.2, label="ground truth")
    for name, track in estimates.items():
        d = _step(track.t_s.size)
        ax.plot(track.p_nb_m[::d, 1], track.p_nb_m[::d, 0], lw=0.9, label=name)
    for name, (t0, _) in windows.items():
        if name != FULL_WINDOW:
            i = min(int(np.searchsorted(gt.t_s, t0)), gt.t_s.size - 1)
            ax.plot(gt.p_nb_m[i, 1], gt.p_nb_m[i, 0], "rv", ms=8, label=f"{name} starts ({t0:g} s)")
    ax.plot(gt.p_nb_m[0, 1], gt.p_nb_m[0, 0], "ko", ms=6, label="start")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title("paths, north-east plane")
    return _save(fig, Path(path))


def plot_altitude(
    path: str | Path,
    gt: NavTrack,
    estimates: Mapping[str, NavTrack],
    windows: Mapping[str, tuple[float, float]],
) -> Path:
    """Altitude above the nav origin (-down) over time, truth and each variant."""
    fig = Figure(figsize=(10, 4), layout="constrained")
    ax = fig.subplots()
    _shade_outages(ax, windows)
    s = slice(None, None, _step(gt.t_s.size))
    ax.plot(gt.t_s[s], -gt.p_nb_m[s, 2], color="k", lw=1.2, label="ground truth")
    for name, track in estimates.items():
        d = _step(track.t_s.size)
        ax.plot(track.t_s[::d], -track.p_nb_m[::d, 2], lw=0.9, label=name)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("altitude above nav origin [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    return _save(fig, Path(path))


def plot_nis(
    path: str | Path, variant: str, updates: Iterable[UpdateRecord], windows: Mapping[str, tuple[float, float]]
) -> Path:
    """NIS over time per sensor (accepted dots, rejected crosses) with the chi-square gate line."""
    by_sensor: dict[str, list[UpdateRecord]] = {}
    for u in updates:
        by_sensor.setdefault(u.sensor, []).append(u)
    sensors = sorted(by_sensor) or ["(no updates)"]
    fig = Figure(figsize=(10, 2.6 * len(sensors)), layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(sensors), 1, sharex=True, squeeze=False)[:, 0])
    for ax, sensor in zip(axes, sensors, strict=True):
        _shade_outages(ax, windows)
        recs = by_sensor.get(sensor, [])
        if recs:
            t = np.array([u.t_s for u in recs])
            nis = np.array([u.nis for u in recs], dtype=float)
            ok = np.array([u.accepted for u in recs])
            gate = np.array([u.gate for u in recs], dtype=float)
            ax.semilogy(t[ok], nis[ok], ".", ms=2, color="tab:blue", label="accepted")
            ax.semilogy(t[~ok], nis[~ok], "x", ms=4, color="tab:red", label="rejected")
            ax.plot(t, gate, color="k", lw=0.8, label="gate")
            ax.legend(loc="upper right", fontsize="small")
        ax.set_ylabel(f"{sensor} NIS")
        ax.grid(alpha=0.3)
    axes[0].set_title(f"{variant}: normalized innovation squared")
    axes[-1].set_xlabel("time [s]")
    return _save(fig, Path(path))


def write_plots(
    out_dir: str | Path,
    gt: NavTrack,
    estimates: Mapping[str, EstimateTrack],
    windows: Mapping[str, tuple[float, float]],
    updates: Mapping[str, Iterable[UpdateRecord]] | None = None,
    alignments: Mapping[str, Alignment] | None = None,
) -> list[Path]:
    """All figures of a run into ``out_dir`` (e.g. ``<run>/plots``); returns their paths.

    ``alignments`` gives each variant's alignment (as in scoring; default none, e.g. ``origin`` for vo_only).
    """
    out_dir = Path(out_dir)
    alignments = alignments or {}
    written, tracks = [], {}
    for name, est in estimates.items():
        a = align(associate(est, gt), alignments.get(name, "none"))
        tracks[name] = NavTrack(a.t_s, a.p_est_m, a.R_est)
        var = np.diagonal(a.P_p_nb_m2, axis1=1, axis2=2)
        sigma = np.sqrt(var) if np.all(var > 0) else None
        written.append(plot_errors(out_dir / f"error_{name}.png", name, a.t_s, a.p_est_m - a.p_gt_m, sigma, windows))
    written.append(plot_paths(out_dir / "paths_ne.png", gt, tracks, windows))
    written.append(plot_altitude(out_dir / "altitude.png", gt, tracks, windows))
    for name, recs in (updates or {}).items():
        written.append(plot_nis(out_dir / f"nis_{name}.png", name, recs, windows))
    return written
