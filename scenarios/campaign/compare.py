"""``python -m scenarios.campaign.compare BASE [OTHER] [--base-setting ID] [--setting ID]``: is a change better or
worse than the code it replaces, seed by seed?

Two campaigns of one scenario over the same seeds (or two settings of one campaign) fly the same trajectories and
draw the same sensor noise seed by seed, so their gates' per-seed values (``campaign.json``) come in pairs. A gate's
median over ten seeds moves by luck as much as by a change (on ci_low_altitude the per-seed `ekf` z spans
0.05-0.53 m around a 0.14 m median); the paired ratio does not carry the seed-to-seed spread. For every gate of the
base setting that the other setting has too, on their common seeds: both medians, the median of the per-seed
ratios other / base, on how many seeds the other setting is worse (in the gate's direction: larger for a ``<=``
gate, smaller for a ``>=`` one), and the two-sided Wilcoxon signed-rank p-value of the log ratios. A gate is
``worse`` or ``better`` where p < ``--alpha`` (default 0.05), ``no detectable difference`` elsewhere.

Exit codes: 0 no gate worse, 1 some gate worse, 2 bad usage or an unreadable campaign folder.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.stats import wilcoxon

from evaluation.gates import gate_label
from evaluation.report import _table
from measurements.cli import EXIT_GATE_FAILED, EXIT_OK, EXIT_USAGE, guarded
from measurements.config import ConfigError
from scenarios.campaign.aggregate import read_campaign
from scenarios.run import _Parser

PROG = "python -m scenarios.campaign.compare"
MIN_PAIRS = 6  # with fewer pairs no two-sided signed-rank p-value falls below 0.05 (n = 6: p >= 2 / 64)


@dataclass(frozen=True)
class Paired:
    """One gate's values on the seeds both settings ran."""

    gate: str
    comparison: str  # the gate's: "max" (larger is worse) or "min" (smaller is worse)
    seeds: tuple[int, ...]
    base: tuple[float, ...]
    other: tuple[float, ...]

    @property
    def ratios(self) -> np.ndarray:
        return np.asarray(self.other) / np.asarray(self.base)

    @property
    def worse_seeds(self) -> int:
        r = self.ratios
        return int(np.sum(r > 1.0) if self.comparison == "max" else np.sum(r < 1.0))

    @property
    def p_value(self) -> float:
        """Two-sided Wilcoxon signed-rank test of log(other / base) = 0 (seeds with equal values dropped); 1.0 where
        every pair is equal."""
        log_r = np.log(self.ratios)
        if not np.any(log_r != 0.0):
            return 1.0
        return float(wilcoxon(log_r, zero_method="wilcox", alternative="two-sided").pvalue)

    def verdict(self, alpha: float) -> str:
        median_log = float(np.median(np.log(self.ratios)))
        if self.p_value >= alpha or median_log == 0.0:
            return "no detectable difference"
        worse = median_log > 0.0 if self.comparison == "max" else median_log < 0.0
        return "worse" if worse else "better"


def _setting(campaign: Mapping, wanted: str | None, flag: str, folder: Path) -> str:
    settings = [s["id"] for s in campaign.get("settings", [])]
    if wanted is not None:
        if wanted not in settings:
            raise ConfigError(f"{flag}: {wanted!r} is not a setting of {folder} (settings: {', '.join(settings)})")
        return wanted
    if len(settings) != 1:
        raise ConfigError(f"{flag}: {folder} has {len(settings)} settings; name one of {', '.join(settings)}")
    return settings[0]


def _per_seed(gate: Mapping) -> dict[int, float]:
    """The seeds with a positive finite value (a ratio needs one; a missing value is a failed run, not a pair)."""
    out = {}
    for seed, v in gate.get("per_seed", {}).items():
        if isinstance(v, int | float) and math.isfinite(v) and v > 0.0:
            out[int(seed)] = float(v)
    return out


def paired_gates(base: Mapping, base_setting: str, other: Mapping, other_setting: str) -> list[Paired]:
    """The gates of ``base_setting`` that ``other_setting`` has too (matched by ``gate_label`` and direction: a band's
    two gates on one metric stay apart), paired by seed."""
    others = {(gate_label(g), g["comparison"]): g for g in other.get("gates", []) if g.get("setting") == other_setting}
    out = []
    for g in base.get("gates", []):
        label = gate_label(g)
        if g.get("setting") != base_setting or (label, g["comparison"]) not in others:
            continue
        b, o = _per_seed(g), _per_seed(others[(label, g["comparison"])])
        seeds = tuple(sorted(set(b) & set(o)))
        out.append(Paired(label, g["comparison"], seeds, tuple(b[s] for s in seeds), tuple(o[s] for s in seeds)))
    return out


def format_table(rows: list[Paired], alpha: float) -> str:
    """A Markdown table of ``paired_gates``; a gate with fewer than MIN_PAIRS common seeds is listed, not judged."""
    header = ["gate", "seeds", "base median", "other median", "median ratio other / base", "seeds worse"]
    header += ["p (Wilcoxon)", "verdict"]
    table: list[list[object]] = []
    for r in rows:
        n = len(r.seeds)
        if n < MIN_PAIRS:
            table.append([f"`{r.gate}`", n, "", "", "", "", "", f"too few common seeds (at least {MIN_PAIRS})"])
            continue
        medians = [f"{np.median(r.base):.3g}", f"{np.median(r.other):.3g}", f"{np.median(r.ratios):.3f}"]
        table.append([f"`{r.gate}`", n, *medians, f"{r.worse_seeds} of {n}", f"{r.p_value:.3g}", r.verdict(alpha)])
    return "\n".join(_table(header, table)).rstrip()


def main(argv: list[str] | None = None) -> int:
    p = _Parser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("base", type=Path, help="the campaign folder of the code or setting compared against")
    p.add_argument("other", type=Path, nargs="?", help="another campaign folder of the scenario (default: BASE)")
    p.add_argument("--base-setting", help="BASE's setting (needed where BASE has several)")
    p.add_argument("--setting", help="OTHER's setting (needed where OTHER has several)")
    p.add_argument("--alpha", type=float, default=0.05, help="significance of a verdict (default 0.05)")
    args = p.parse_args(argv)
    try:
        if not 0.0 < args.alpha < 1.0:
            raise ConfigError(f"--alpha: {args.alpha} is not between 0 and 1")
        base = read_campaign(args.base)
        other_dir = args.other or args.base
        other = base if args.other is None else read_campaign(other_dir)
        if base.get("scenario") != other.get("scenario"):
            raise ConfigError(f"{other_dir}: scenario {other.get('scenario')!r}, BASE's is {base.get('scenario')!r}")
        base_setting = _setting(base, args.base_setting, "--base-setting", args.base)
        other_setting = _setting(other, args.setting, "--setting", other_dir)
        if args.other is None and base_setting == other_setting:
            raise ConfigError(f"--setting: compares {base_setting!r} with itself; name another setting of BASE")
        rows = paired_gates(base, base_setting, other, other_setting)
    except ConfigError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    print(f"base: {args.base} [{base_setting}]   other: {other_dir} [{other_setting}]")
    print(format_table(rows, args.alpha) if rows else "no gate of the base setting is in the other")
    judged = [r for r in rows if len(r.seeds) >= MIN_PAIRS]
    called = [r for r in judged if r.verdict(args.alpha) != "no detectable difference"]
    worse = [r for r in called if r.verdict(args.alpha) == "worse"]
    print(
        f"{len(called)} of {len(judged)} gates differ at p < {args.alpha:g} ({len(worse)} worse); with no change at "
        f"all about {args.alpha * len(judged):.2g} would by luck, so weigh a lone verdict near {args.alpha:g} with care"
    )
    return EXIT_GATE_FAILED if worse else EXIT_OK


if __name__ == "__main__":
    raise SystemExit(guarded(main, PROG))
