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

Redraws (``--redraws DIR``, repeatable): the VO turns a last bit into another feature track, so a change that only
reshuffles last bits (another summation order, an inert state slot) is a new draw of every seed, and one draw can sit
low on every seed: on ci_outage three of five such no-op draws were ``worse`` in ``ekf`` x on ten of ten seeds (p
0.002) against the pinned one (docs/tuning.md, "Redraws"). A campaign of the base code swept over ``vo.redraw``
(``--sweep vo.redraw=1,2,3``) gives more draws: every setting of each DIR joins BASE's setting, each seed's base value
is the median over the draws that ran it, the verdict an exact rank test of OTHER among each seed's draws, and the
table adds the draws' spread (the median over seeds of max / min).

Exit codes: 0 no gate worse, 1 some gate worse, 2 bad usage or an unreadable campaign folder.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.stats import rankdata, wilcoxon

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
    base: tuple[float, ...]  # per seed: BASE's value
    other: tuple[float, ...]
    redraws: tuple[tuple[float, ...], ...] = ()  # per seed: the values of BASE's redraws that ran it (empty: none)

    @property
    def redrawn(self) -> bool:
        return any(self.redraws)

    @property
    def draws(self) -> tuple[tuple[float, ...], ...]:
        """Per seed: every draw of the base, BASE's own value first."""
        extra = self.redraws or ((),) * len(self.base)
        return tuple((b, *r) for b, r in zip(self.base, extra, strict=True))

    @property
    def base_median(self) -> np.ndarray:
        """Per seed: BASE's value, or the median over BASE and its redraws."""
        return np.array([np.median(d) for d in self.draws])

    @property
    def spread(self) -> tuple[float, ...]:
        """Per seed: max / min over the base draws (1 where one draw)."""
        return tuple(max(d) / min(d) for d in self.draws)

    @property
    def ratios(self) -> np.ndarray:
        return np.asarray(self.other) / self.base_median

    @property
    def worse_seeds(self) -> int:
        r = self.ratios
        return int(np.sum(r > 1.0) if self.comparison == "max" else np.sum(r < 1.0))

    def _rank_shift(self) -> tuple[float, float]:
        """With redraws: (OTHER's ranks among each seed's base draws and itself, summed, minus their mean under no
        change; the two-sided p-value). Were OTHER one more draw of BASE, each seed's rank would be uniform on 1..m
        (m values), independently per seed, which gives the exact distribution of the sum (ties share the mean rank
        and count at the nearer whole rank toward the middle). > 0: OTHER lies high among the draws."""
        null = np.ones(1)
        observed, mean = 0.0, 0.0
        for d, o in zip(self.draws, self.other, strict=True):
            m = len(d) + 1
            null = np.convolve(null, np.full(m, 1.0 / m))
            observed += float(rankdata([*d, o])[-1])
            mean += 0.5 * (m + 1)
        shift = observed - mean
        sums = np.arange(null.size) + len(self.draws)  # the smallest sum is one per seed
        p = float(null[np.abs(sums - mean) >= math.floor(abs(shift) + 1e-9)].sum())
        return shift, min(1.0, p)

    def _test(self) -> tuple[float, float]:
        """(shift, two-sided p-value): without redraws, the median log(other / base) and the Wilcoxon signed-rank test
        of log(other / base) = 0 (seeds with equal values dropped; p 1.0 where every pair is equal); with them,
        ``_rank_shift``."""
        if self.redrawn:
            return self._rank_shift()
        log_r = np.log(self.ratios)
        if not np.any(log_r != 0.0):
            return 0.0, 1.0
        return float(np.median(log_r)), float(wilcoxon(log_r, zero_method="wilcox", alternative="two-sided").pvalue)

    @property
    def p_value(self) -> float:
        return self._test()[1]

    def verdict(self, alpha: float) -> str:
        shift, p = self._test()
        if p >= alpha or shift == 0.0:
            return "no detectable difference"
        worse = shift > 0.0 if self.comparison == "max" else shift < 0.0
        return "worse" if worse else "better"


def _same_scenario(campaign: Mapping, base: Mapping, where: str) -> None:
    if campaign.get("scenario") != base.get("scenario"):
        raise ConfigError(f"{where}: scenario {campaign.get('scenario')!r}, BASE's is {base.get('scenario')!r}")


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


def _gates_of(campaign: Mapping, setting: str) -> dict[tuple[str, str], Mapping]:
    """A setting's gates by (``gate_label``, direction): a band's two gates on one metric stay apart."""
    return {(gate_label(g), g["comparison"]): g for g in campaign.get("gates", []) if g.get("setting") == setting}


def paired_gates(
    base: Mapping,
    base_setting: str,
    other: Mapping,
    other_setting: str,
    redraws: list[tuple[Mapping, str]] | None = None,
) -> list[Paired]:
    """The gates of ``base_setting`` that ``other_setting`` has too, paired by seed; with ``redraws`` ((campaign,
    setting) pairs: other draws of the base code), each seed's base value is the median over every draw that ran it."""
    others = _gates_of(other, other_setting)
    draws = [_gates_of(c, s) for c, s in redraws or []]
    out = []
    for key, g in _gates_of(base, base_setting).items():
        if key not in others:
            continue
        b = {seed: [v] for seed, v in _per_seed(g).items()}
        for d in draws:
            for seed, v in _per_seed(d.get(key, {})).items():
                if seed in b:
                    b[seed].append(v)
        o = _per_seed(others[key])
        seeds = tuple(sorted(set(b) & set(o)))
        base_v, other_v = tuple(b[s][0] for s in seeds), tuple(o[s] for s in seeds)
        extra = tuple(tuple(b[s][1:]) for s in seeds) if draws else ()
        out.append(Paired(key[0], key[1], seeds, base_v, other_v, extra))
    return out


def format_table(rows: list[Paired], alpha: float) -> str:
    """A Markdown table of ``paired_gates``; a gate with fewer than MIN_PAIRS common seeds is listed, not judged."""
    with_spread = any(r.redrawn for r in rows)
    header = ["gate", "seeds", "base median", "other median", "median ratio other / base", "seeds worse"]
    test = "p (rank among the draws)" if with_spread else "p (Wilcoxon)"
    header += [test, "verdict"] + (["base draws' spread (max / min)"] if with_spread else [])
    table: list[list[object]] = []
    for r in rows:
        n = len(r.seeds)
        spread = [f"{np.median(r.spread):.2f}" if r.seeds else ""] if with_spread else []
        if n < MIN_PAIRS:
            table.append(
                [f"`{r.gate}`", n, "", "", "", "", "", f"too few common seeds (at least {MIN_PAIRS})", *spread]
            )
            continue
        medians = [f"{np.median(r.base_median):.3g}", f"{np.median(r.other):.3g}", f"{np.median(r.ratios):.3f}"]
        row = [f"`{r.gate}`", n, *medians, f"{r.worse_seeds} of {n}", f"{r.p_value:.3g}", r.verdict(alpha), *spread]
        table.append(row)
    return "\n".join(_table(header, table)).rstrip()


def main(argv: list[str] | None = None) -> int:
    p = _Parser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("base", type=Path, help="the campaign folder of the code or setting compared against")
    p.add_argument("other", type=Path, nargs="?", help="another campaign folder of the scenario (default: BASE)")
    p.add_argument("--base-setting", help="BASE's setting (needed where BASE has several)")
    p.add_argument("--setting", help="OTHER's setting (needed where OTHER has several)")
    p.add_argument("--alpha", type=float, default=0.05, help="significance of a verdict (default 0.05)")
    p.add_argument(
        "--redraws",
        type=Path,
        action="append",
        default=[],
        metavar="DIR",
        help="a campaign of BASE's code swept over vo.redraw: its settings are more draws of the base (repeatable)",
    )
    args = p.parse_args(argv)
    try:
        if not 0.0 < args.alpha < 1.0:
            raise ConfigError(f"--alpha: {args.alpha} is not between 0 and 1")
        base = read_campaign(args.base)
        other_dir = args.other or args.base
        other = base if args.other is None else read_campaign(other_dir)
        _same_scenario(other, base, str(other_dir))
        base_setting = _setting(base, args.base_setting, "--base-setting", args.base)
        other_setting = _setting(other, args.setting, "--setting", other_dir)
        if args.other is None and base_setting == other_setting:
            raise ConfigError(f"--setting: compares {base_setting!r} with itself; name another setting of BASE")
        redraws = []
        for d in args.redraws:
            c = read_campaign(d)
            _same_scenario(c, base, f"--redraws {d}")
            redraws += [(c, s["id"]) for s in c.get("settings", [])]
        rows = paired_gates(base, base_setting, other, other_setting, redraws)
    except ConfigError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    draws = f" and {len(redraws)} redraws ({', '.join(str(d) for d in args.redraws)})" if redraws else ""
    print(f"base: {args.base} [{base_setting}]{draws}   other: {other_dir} [{other_setting}]")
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
