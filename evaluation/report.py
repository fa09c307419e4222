"""``report.md`` of a run: the paper's Table 2 layout beside the paper's own numbers, gates, updates, timing.

Paper numbers: Song, Nuske, Scherer (Sensors 2017), Table 1 (VO path RMSE) and Table 2 (path RMSE in GPS
outages), metres, axes x, y, z as printed. A row of ours gets the paper's row when the variant and the
window's time span match the paper's experiment (outage 300-360 s or 500-720 s).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

from evaluation.gates import format_gate
from evaluation.metrics import AXES, FULL_WINDOW, window_for_truth
from measurements.io import atomic_write_text
from measurements.variants import kind_of

# (variant, t0 s, t1 s) -> (paper row label, RMSE x, y, z in m): Table 2.
PAPER_TABLE_2 = {
    ("ekf", 300.0, 360.0): ("EKF (300 s to 360 s, GPS lost)", (1.3782, 2.2670, 0.5859)),
    ("ekf_no_vo", 300.0, 360.0): ("EKF without VO (300 s to 360 s, GPS lost)", (19.8595, 66.4899, 0.6047)),
    ("ekf", 500.0, 720.0): ("EKF (500 s to 720 s, GPS lost)", (3.5654, 3.8767, 0.5535)),
    ("ekf_no_vo", 500.0, 720.0): ("EKF without VO (500 s to 720 s, GPS lost)", (595.9539, 141.5476, 0.5973)),
}
# Table 1: VO path RMSE (m), x, y, z.
PAPER_TABLE_1 = (
    ("Long-range VO (before ORB-SLAM 2.0 fails)", (1.4936, 3.0465, 2.2860)),
    ("ORB-SLAM 2.0 VO (before it fails)", (5.0012, 21.1514, 3.3277)),
    ("Long-range VO (whole 12-min flight)", (5.8547, 7.6728, 4.5409)),
)


def _f(x: float | None, digits: int = 4) -> str:
    return "n/a" if x is None else f"{x:.{digits}f}"


def _row(cells: Iterable[object]) -> str:
    return "| " + " | ".join(str(c) for c in cells) + " |"


def _table(header: list[str], rows: list[list[object]]) -> list[str]:
    return [_row(header), _row(["---"] * len(header)), *(_row(r) for r in rows), ""]


def _paper_row(variant: str, window: Mapping) -> tuple[str, tuple[float, float, float]] | None:
    return PAPER_TABLE_2.get((variant, round(float(window["t0"]), 1), round(float(window["t1"]), 1)))


def _table_2(variants: Mapping[str, Mapping]) -> list[str]:
    rows = []
    for name, v in variants.items():
        if kind_of(name).vo_alone:
            continue
        for wname, w in v["windows"].items():
            paper = _paper_row(name, w)
            ours = [_f(w["rmse_m"][k]) for k in AXES]
            against_paper = window_for_truth(w, "paper")
            ours_paper = [_f(against_paper["rmse_m"][k]) if against_paper else "—" for k in AXES]
            theirs = [f"{x:.4f}" for x in paper[1]] if paper else ["—"] * 3
            label = f"{name} ({w['t0']:g} s to {w['t1']:g} s, {wname})"
            rows.append([label, *ours, *ours_paper, *theirs, paper[0] if paper else "—"])
    header = ["run", "RMSE x", "RMSE y", "RMSE z", "paper-truth x", "paper-truth y", "paper-truth z"]
    header += ["paper x", "paper y", "paper z", "paper row"]
    return [
        "## Path RMSE per window (paper Table 2 layout, m, nav x north, y east, z down)",
        "",
        "RMSE x/y/z: against the true trajectory. Paper-truth x/y/z: against the paper's own truth (Fig. 13:",
        "the receiver's fixes minus the first fix for x/y, the barometer's height above its value at rest for",
        "z, lever arm removed), the one its Table 2 was scored against.",
        "",
        *_table(header, rows),
    ]


def _table_1(variants: Mapping[str, Mapping]) -> list[str]:
    rows = []
    for name in (n for n in variants if kind_of(n).vo_alone):
        for wname, w in variants[name]["windows"].items():
            rows.append([f"{name} ({wname}, {w['t0']:g}-{w['t1']:g} s)", *(_f(w["rmse_m"][k]) for k in AXES)])
    rows += [[f"paper: {label}", *(f"{x:.4f}" for x in xyz)] for label, xyz in PAPER_TABLE_1]
    return ["## VO path RMSE (paper Table 1 layout, m)", "", *_table(["method", "RMSE x", "RMSE y", "RMSE z"], rows)]


def _accuracy(variants: Mapping[str, Mapping]) -> list[str]:
    rows = []
    for name, v in variants.items():
        for wname, w in v["windows"].items():
            band = w.get("nees_band_95")
            nees = _f(w["nees_pos_mean"], 2) + (f" [{band[0]:.2f}, {band[1]:.2f}]" if band else "")
            within = "/".join(_f(w["within_3sigma"][k], 3) for k in AXES)
            rows.append(
                [
                    name,
                    wname,
                    _f(w["ate_rmse_m"]),
                    _f(w.get("max_error_m"), 2),
                    _f(w.get("rpe_drift_pct"), 2),
                    nees,
                    within,
                ]
            )
    header = [
        "variant",
        "window",
        "ATE RMSE [m]",
        "max error [m]",
        "RPE drift [%]",
        "NEES mean [95% band]",
        "within 3σ x/y/z",
    ]
    return [
        "## Accuracy and consistency",
        "",
        "NEES band: 95 % band of the mean of n_eff independent χ²(3) samples; n_eff from the NEES series'",
        "integrated autocorrelation time (consecutive 100 Hz samples are far from independent).",
        "",
        *_table(header, rows),
    ]


def _gate_row(g: Mapping) -> list[object]:
    metric = g["metric"] + (f" / {g['ratio_to']}" if g.get("ratio_to") else "")
    if g.get("truth", "true") != "true":
        metric += f" ({g['truth']} truth)"
    value = "n/a" if g["value"] is None else f"{g['value']:.4g}"
    op = "≤" if g.get("comparison", "max") == "max" else "≥"
    return [
        "PASS" if g["passed"] else "**FAIL**",
        g["variant"],
        g["window"],
        metric,
        value,
        f"{op} {g['threshold']:.4g}",
    ]


def _gates(gates: list[Mapping]) -> list[str]:
    if not gates:
        return ["## Gates", "", "No gates.", ""]
    rows = [_gate_row(g) for g in gates]
    failed = [f"- {format_gate(g)}" for g in gates if not g["passed"]]
    return ["## Gates", "", *_table(["", "variant", "window", "metric", "value", "threshold"], rows), *failed, ""]


def _updates(variants: Mapping[str, Mapping]) -> list[str]:
    rows = []
    for name, v in variants.items():
        for sensor, s in v["windows"].get(FULL_WINDOW, {}).get("updates", {}).items():
            rejected = ", ".join(f"{r}: {n}" for r, n in s["rejected"].items()) or "none"
            rows.append([name, sensor, s["n"], s["accepted"], rejected, _f(s["nis_mean"], 2), s["nis_dof"]])
    if not rows:
        return []
    header = ["variant", "sensor", "updates", "accepted", "rejected by reason", "NIS mean", "dof"]
    return ["## Measurement updates (full run)", "", *_table(header, rows)]


def _timing(variants: Mapping[str, Mapping]) -> list[str]:
    rows = [[n, _f(v["timing"]["ekf_us_per_imu_median"], 1), _f(v["timing"]["vo_hz"], 1)] for n, v in variants.items()]
    return ["## Timing", "", *_table(["variant", "EKF µs per IMU sample (median)", "VO rate [Hz]"], rows)]


def _variant_errors(errors: Mapping[str, str]) -> list[str]:
    if not errors:
        return []
    return ["## Variants without a result", "", *[f"- **{n}**: {msg}" for n, msg in errors.items()], ""]


def render_report(doc: Mapping, plots: Iterable[str] = ()) -> str:
    """Markdown text of the report for a metrics.json document; ``plots`` are links relative to the report."""
    variants = doc["variants"]
    lines = [
        f"# {doc['scenario']}: {'PASSED' if doc['passed'] else 'FAILED'}",
        "",
        f"Seed {doc['seed']}, wall time {doc['wall_s']:.1f} s. Variants: {', '.join(variants)}.",
        "",
        *_table_2(variants),
        *_table_1(variants),
        *_accuracy(variants),
        *_gates(doc["gates"]),
        *_variant_errors(doc.get("variant_errors") or {}),
        *_updates(variants),
        *_timing(variants),
    ]
    return "\n".join(lines + plot_links(plots))


def plot_links(plots: Iterable[str]) -> list[str]:
    """A ``## Plots`` section with one image link per plot (none when there are none)."""
    plots = list(plots)
    return ["## Plots", ""] + [f"![{Path(p).stem}]({p})" for p in plots] + [""] if plots else []


def write_markdown(path: str | Path, render: Callable[[list[str]], str], plots: Iterable[str | Path] = ()) -> Path:
    """Write ``render(links)`` atomically, the plot paths made relative to the file's folder."""
    path = Path(path)
    rel = [Path(os.path.relpath(Path(p).resolve(), path.parent.resolve())).as_posix() for p in plots]
    atomic_write_text(path, render(rel))
    return path


def write_report(path: str | Path, doc: Mapping, plots: Iterable[str | Path] = ()) -> Path:
    """Write ``report.md`` atomically; plot paths are linked relative to the report's folder."""
    return write_markdown(path, lambda rel: render_report(doc, rel), plots)
