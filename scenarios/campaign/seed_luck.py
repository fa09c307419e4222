"""``python -m scenarios.campaign.seed_luck CAMPAIGN_DIR [--k 3] [--seeds 1,3,4]``: how much a gate on a few
seeds depends on which seeds they are.

For every gate of a campaign (``campaign.json``, each gate's per-seed values) over more seeds than a gate uses:
the gate's statistic over the chosen seeds, the median and IQR over all of them, and the share of all k-seed
subsets whose statistic fails the gate. That share is how often the code that the campaign measured would fail
its own gate had the CI used k other seeds: near 0 % a gate can tell a regression from luck, near 50 % it is a
coin flip, above it the gate was set on a lucky subset (this is why the CI runs ten seeds, not three). Exit
codes: 0 printed, 2 bad usage or an unreadable campaign folder.
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from evaluation.gates import gate_label, passes
from evaluation.report import _table
from measurements.cli import guarded
from measurements.config import ConfigError
from scenarios.campaign.aggregate import read_campaign, statistic
from scenarios.campaign.plan import parse_seeds
from scenarios.run import EXIT_OK, EXIT_USAGE, _Parser

PROG = "python -m scenarios.campaign.seed_luck"
MAX_SUBSETS = 20_000  # C(n, k) above this: a seeded random sample of the subsets


def subset_failure_share(
    per_seed: Mapping[int, float], threshold: float, comparison: str, k: int, stat: str = "median"
) -> float:
    """The share of the k-seed subsets of ``per_seed`` whose ``stat`` fails the gate (all subsets, or a seeded
    sample of MAX_SUBSETS of them)."""
    seeds = sorted(per_seed)
    if not 1 <= k <= len(seeds):
        raise ConfigError(f"--k: {k} seeds out of the campaign's {len(seeds)}")
    subsets: Sequence[tuple[int, ...]] = list(itertools.islice(itertools.combinations(seeds, k), MAX_SUBSETS + 1))
    if len(subsets) > MAX_SUBSETS:
        rng = np.random.default_rng(0)
        subsets = [tuple(int(s) for s in rng.choice(seeds, size=k, replace=False)) for _ in range(MAX_SUBSETS)]
    verdicts = [not passes(statistic([per_seed[s] for s in sub], stat), threshold, comparison) for sub in subsets]
    return float(np.mean(verdicts))


def rows(campaign: Mapping, k: int, chosen: Sequence[int]) -> list[dict]:
    """One row per gate whose every seed has a value: what it measures (``gate_label``), its statistic over ``chosen``,
    the median and IQR over all seeds and ``subset_failure_share``."""
    out = []
    for g in campaign.get("gates", []):
        per_seed = {int(s): v for s, v in g.get("per_seed", {}).items()}
        if len(per_seed) <= k or any(v is None for v in per_seed.values()):
            continue
        missing = [s for s in chosen if s not in per_seed]
        if missing:
            raise ConfigError(f"--seeds: seed {missing[0]} is not in the campaign (seeds {sorted(per_seed)})")
        vals = list(per_seed.values())
        out.append(
            {
                "gate": gate_label(g),
                "setting": g.get("setting", ""),
                "threshold": g["threshold"],
                "comparison": g["comparison"],
                "chosen": statistic([per_seed[s] for s in chosen], g.get("stat", "median")),
                "median": float(np.median(vals)),
                "iqr": [float(np.percentile(vals, 25)), float(np.percentile(vals, 75))],
                "n": len(vals),
                "share_failing": subset_failure_share(
                    per_seed, g["threshold"], g["comparison"], k, g.get("stat", "median")
                ),
            }
        )
    return out


def format_rows(table: list[dict], k: int, chosen: Sequence[int]) -> str:
    """A Markdown table of ``rows``."""
    seeds = ", ".join(map(str, chosen))
    header = ["setting", "gate", "threshold", f"over seeds {seeds}", "median over all (IQR)"]
    header.append(f"{k}-seed subsets failing")
    body = [
        [
            r["setting"],
            f"`{r['gate']}`",
            f"{'≤' if r['comparison'] == 'max' else '≥'} {r['threshold']:g}",
            f"{r['chosen']:.3g}",
            f"{r['median']:.3g} ({r['iqr'][0]:.3g}-{r['iqr'][1]:.3g}), n = {r['n']}",
            f"{100 * r['share_failing']:.0f} %",
        ]
        for r in table
    ]
    return "\n".join(_table(header, body)).rstrip()


def main(argv: list[str] | None = None) -> int:
    p = _Parser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("campaign", type=Path, help="a campaign folder (its campaign.json)")
    p.add_argument("--k", type=int, default=3, help="seeds per subset, as many as a CI would run (default 3)")
    p.add_argument("--seeds", default="1,3,4", help="one k-seed subset to show beside the share (default 1,3,4)")
    args = p.parse_args(argv)
    try:
        campaign = read_campaign(args.campaign)
        chosen = parse_seeds(args.seeds)
        if len(chosen) != args.k:
            raise ConfigError(f"--seeds: {len(chosen)} seeds, but --k is {args.k}")
        table = rows(campaign, args.k, chosen)
    except ConfigError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    if not table:
        print(f"{args.campaign / 'campaign.json'}: no gate with a value on more than {args.k} seeds")
        return EXIT_OK
    print(format_rows(table, args.k, chosen))
    return EXIT_OK


if __name__ == "__main__":
    raise SystemExit(guarded(main, PROG))
