"""A campaign's ``report.md``: Table 2 as median (IQR) over seeds for both truths beside the paper, every
summarised metric with its per-seed values, the Monte Carlo NEES, the gates on their statistic, failures."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

from evaluation.metrics import AXES
from evaluation.report import PAPER_TABLE_2, _table, plot_links, write_markdown
from measurements.variants import kind_of


def _f(x: float | None, digits: int = 3) -> str:
    return "n/a" if x is None else f"{x:.{digits}f}"


def _mi(s: Mapping | None) -> str:
    """``median (q25–q75)``."""
    if not s or s.get("median") is None:
        return "—"
    return f"{s['median']:.3f} ({s['iqr'][0]:.3f}–{s['iqr'][1]:.3f})"


def _table_2(setting: str, res: Mapping, windows: Mapping[str, tuple[float, float]]) -> list[str]:
    rows = []
    for variant, by_window in res.items():
        if kind_of(variant).vo_alone:
            continue
        for window, m in by_window.items():
            t0, t1 = windows[window]
            paper = PAPER_TABLE_2.get((variant, round(t0, 1), round(t1, 1)))
            true = [_mi(m.get(f"rmse_m.{a}")) for a in AXES]
            ppr = [_mi(m.get(f"truth.paper.rmse_m.{a}")) for a in AXES]
            theirs = [f"{x:.4f}" for x in paper[1]] if paper else ["—"] * 3
            rows.append([f"{variant} ({t0:g}–{t1:g} s, {window})", *true, *ppr, *theirs])
    header = ["run", "true x", "true y", "true z", "paper-truth x", "paper-truth y", "paper-truth z"]
    return [
        f"### Path RMSE, median (IQR) over seeds [m] — setting `{setting}`",
        "",
        *_table([*header, "paper x", "paper y", "paper z"], rows),
    ]


def _metrics(setting: str, res: Mapping, seeds: list[int]) -> list[str]:
    rows = []
    for variant, by_window in res.items():
        for window, metrics in by_window.items():
            for metric, s in metrics.items():
                iqr = "n/a" if s["iqr"] is None else f"{s['iqr'][0]:.3f}–{s['iqr'][1]:.3f}"
                per = " ".join(_f(s["per_seed"].get(str(k))) for k in seeds)
                rows.append(
                    [variant, window, metric, _f(s["median"]), _f(s["mean"]), iqr, _f(s["min"]), _f(s["max"]), per]
                )
    header = [
        "variant",
        "window",
        "metric",
        "median",
        "mean",
        "IQR",
        "min",
        "max",
        f"seeds {' '.join(map(str, seeds))}",
    ]
    return [f"### Every metric over seeds — setting `{setting}`", "", *_table(header, rows)]


def _nees(setting: str, nees: Mapping) -> list[str]:
    rows = []
    for variant, s in nees.items():
        for window, w in s["windows"].items():
            band = f"[{s['band_95'][0]:.2f}, {s['band_95'][1]:.2f}]"
            rows.append([variant, window, s["n_seeds"], _f(w["anees_mean"], 2), band, _f(w["fraction_in_band"], 3)])
    if not rows:
        return []
    header = ["variant", "window", "seeds N", "mean ensemble NEES", "95 % band χ²(3N)/N", "fraction of times in band"]
    return [f"### Monte Carlo NEES (1 Hz grid) — setting `{setting}`", "", *_table(header, rows)]


def _gates(gates: list[Mapping]) -> list[str]:
    if not gates:
        return ["## Gates", "", "No gates.", ""]
    rows = []
    for g in gates:
        metric = g["metric"] + (f" / {g['ratio_to']}" if g.get("ratio_to") else "")
        op = "≤" if g["comparison"] == "max" else "≥"
        per = " ".join(_f(v) for v in g["per_seed"].values())
        rows.append(
            [
                "PASS" if g["passed"] else "**FAIL**",
                g["setting"],
                g["variant"],
                g["window"],
                metric,
                g["truth"],
                g["stat"],
                _f(g["value"]),
                f"{op} {g['threshold']:.4g}",
                _interval(g),
                per,
            ]
        )
    header = [
        "",
        "setting",
        "variant",
        "window",
        "metric",
        "truth",
        "stat",
        "value",
        "threshold",
        "95 % interval",
        "per seed",
    ]
    note = (
        "95 % interval: the statistic's bootstrap interval over the seeds (resampled with replacement). Where the"
        " threshold lies inside it (*undecided*), another draw of as many seeds could give the other verdict."
    )
    return ["## Gates (on a statistic across seeds)", "", note, "", *_table(header, rows)]


def _interval(g: Mapping) -> str:
    iv = g.get("interval_95")
    if iv is None:
        return "—"
    return f"{_f(iv[0])}–{_f(iv[1])}" + ("" if g.get("decisive") else " *undecided*")


def render_campaign_report(doc: Mapping, plots: Iterable[str] = ()) -> str:
    seeds = doc["seeds"]
    failed = [r for r in doc["runs"] if r["status"] != "ok"]
    lines = [
        f"# Campaign {doc['scenario']}: {'PASSED' if doc['passed'] else 'FAILED'}",
        "",
        f"Seeds {', '.join(map(str, seeds))}; settings: {', '.join(s['id'] for s in doc['settings'])}; "
        f"variants: {', '.join(doc['variants'])}. Runs: {len(doc['runs']) - len(failed)} finished, "
        f"{len(failed)} failed.",
        "",
        "True: against the simulator's trajectory. Paper truth: against GPS (minus the first fix) and the",
        "barometer (minus its value at rest), as the paper's Table 2 was scored (Fig. 13).",
        "",
    ]
    windows = {k: tuple(v) for k, v in doc["windows"].items()}
    for s in doc["settings"]:
        res = doc["results"].get(s["id"], {})
        lines += _table_2(s["id"], res, windows) + _nees(s["id"], doc["nees"].get(s["id"], {}))
    lines += _gates(doc["gates"])
    if failed:
        lines += ["## Failed runs", ""]
        for r in failed:
            where = "; ".join(line.strip() for line in r.get("traceback", [])[:-1])
            lines.append(f"- `{r['setting']}` seed {r['seed']}: {r['error']}" + (f" (at {where})" if where else ""))
        lines.append("")
    for s in doc["settings"]:
        lines += _metrics(s["id"], doc["results"].get(s["id"], {}), seeds)
    return "\n".join(lines + plot_links(plots))


def write_campaign_report(path: str | Path, doc: Mapping, plots: Iterable[str | Path] = ()) -> Path:
    return write_markdown(path, lambda rel: render_campaign_report(doc, rel), plots)
