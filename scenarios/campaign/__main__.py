"""``python -m scenarios.campaign NAME_OR_FILE --seeds 10 [--sweep KEY=V1,V2]... [--backend local|ray]``.

A thin CLI over :func:`scenarios.campaign.run_campaign`. Exit codes as the runner's (DESIGN.md §3): 0 every
gate passes on its statistic across seeds, 1 a gate failed or a run failed, 2 bad usage or a bad scenario.
"""

from __future__ import annotations

import argparse
import sys
from datetime import UTC, datetime
from pathlib import Path

from measurements.config import ConfigError
from scenarios.campaign.execute import BACKENDS
from scenarios.campaign.plan import make_plan, parse_seeds, parse_sweep
from scenarios.run import EXIT_GATE_FAILED, EXIT_OK, EXIT_USAGE, _Parser
from sim_world.export import DEFAULT_CACHE


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m scenarios.campaign", description=__doc__.split("\n")[0])
    p.add_argument("scenario", help="a name from scenarios/ or a scenario file path")
    p.add_argument("--seeds", default="10", help="N (seeds 1..N), a list 3,7,11 or a range 1-20 (default 10)")
    p.add_argument(
        "--sweep",
        action="append",
        default=[],
        metavar="KEY=V1,V2",
        help="a scenario key by dotted path and its values; repeatable (the grid of every sweep)",
    )
    p.add_argument("--variants", help="comma-separated subset of the variants (default: the scenario's)")
    p.add_argument("--jobs", type=int, default=1, help="runs at once (each run also renders on a second core)")
    p.add_argument("--out", type=Path, help="campaign folder (default campaigns/<name>/<utc time>/); rerun to resume")
    p.add_argument("--backend", choices=BACKENDS, default="local", help="local process pool (default) or Ray")
    p.add_argument("--address", help="with --backend ray: an existing cluster's address (default: a local Ray)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.jobs < 1:
            raise ConfigError("--jobs: must be at least 1")
        if args.address and args.backend != "ray":
            raise ConfigError("--address: only with --backend ray")
        variants = tuple(v.strip() for v in args.variants.split(",") if v.strip()) if args.variants else None
        out = args.out or Path("campaigns") / Path(args.scenario).stem / datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
        sweeps = [parse_sweep(s) for s in args.sweep]
        plan = make_plan(args.scenario, parse_seeds(args.seeds), sweeps, variants, out, DEFAULT_CACHE)
        if args.backend == "ray":
            import importlib.util

            if importlib.util.find_spec("ray") is None:
                raise ConfigError("--backend ray: Ray is not installed; pip install 'mavfusion[ray]'")
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_USAGE

    from scenarios.campaign import run_campaign

    doc = run_campaign(plan, out, args.backend, args.jobs, args.address)
    for g in doc["gates"]:
        print("  " + g["message"])
    failed = [r for r in doc["runs"] if r["status"] != "ok"]
    for r in failed:
        print(f"  run {r['setting']} seed {r['seed']} FAILED: {r['error']}")
    print(f"{'PASSED' if doc['passed'] else 'FAILED'}: {out / 'campaign.json'}, {out / 'report.md'}")
    return EXIT_OK if doc["passed"] else EXIT_GATE_FAILED


if __name__ == "__main__":
    sys.exit(main())
