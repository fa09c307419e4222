"""``python -m scenarios.run NAME_OR_FILE``: simulate, estimate, score and report in one go.

A thin CLI over :func:`scenarios.runner.run_scenario`. Exit codes (DESIGN.md §3, ``measurements.cli``):
0 every gate passes, 1 a gate failed, 2 bad usage or a bad scenario (every check runs before the
simulation), 3 an internal error (one line naming the traceback's log file), 130 interrupted.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from measurements.cli import (
    EXIT_GATE_FAILED,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_USAGE,
    exit_with,
    guarded,
)
from measurements.config import ConfigError

# The heavy modules (simulator, renderer, estimator) are imported inside guarded(), so that a Ctrl-C while they
# load is the same one line and exit 130.

__all__ = ["EXIT_GATE_FAILED", "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_OK", "EXIT_USAGE", "main"]
PROG = "python -m scenarios.run"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # exit 2 with usage, as argparse does, but via our constant
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_USAGE)


def build_parser() -> argparse.ArgumentParser:
    from measurements.variants import NAMES

    p = _Parser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("scenario", nargs="?", help="a name from scenarios/ (see --list) or a scenario file path")
    p.add_argument("--list", action="store_true", help="list the known scenarios and exit")
    p.add_argument("--seed", type=int, help="override the scenario's seed")
    p.add_argument("--out", type=Path, help="run folder (default runs/<name>/<utc time>/)")
    p.add_argument("--rerun", action="store_true", help="also write run.rrd for the rerun viewer")
    p.add_argument("--variants", help=f"comma-separated subset of: {', '.join(NAMES)}")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.add_argument("--no-cache", action="store_true", help="rebuild the dataset even if cached")
    return p


def list_scenarios() -> str:
    from scenarios.registry import find_scenario, known_scenarios, read_scenario_file

    lines = []
    for name in known_scenarios():
        try:
            desc = read_scenario_file(find_scenario(name)).get("description", "")
        except ConfigError as e:
            desc = f"(invalid: {e})"
        lines.append(f"{name:<22} {desc}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    return guarded(lambda: _main(argv), PROG)


def _main(argv: list[str] | None) -> int:
    from measurements.variants import NAMES
    from scenarios.registry import known_scenarios
    from scenarios.spec import load_scenario

    args = build_parser().parse_args(argv)
    if args.list:
        print(list_scenarios())
        return EXIT_OK
    if not args.scenario:
        print("error: name a scenario (or --list); known scenarios: " + ", ".join(known_scenarios()), file=sys.stderr)
        return EXIT_USAGE
    try:
        scenario = load_scenario(args.scenario, seed=args.seed)
        variants = None  # every variant of the scenario, external ones included
        if args.variants:
            variants = tuple(v.strip() for v in args.variants.split(",") if v.strip())
            allowed = (*NAMES, *(e.name for e in scenario.external))
            bad = [v for v in variants if v not in allowed]
            if bad or not variants:
                raise ConfigError(f"--variants: {bad or args.variants!r} not allowed; allowed: {', '.join(allowed)}")
        if args.out is not None and args.out.exists() and not args.out.is_dir():
            raise ConfigError(f"--out: {args.out} is an existing file; give a folder")
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_USAGE

    from measurements.euroc.dataset import DatasetError
    from scenarios.runner import RunOptions, run_scenario
    from sim_world.render.gl import GLUnavailableError

    try:
        result = run_scenario(
            scenario,
            RunOptions(
                out_dir=args.out,
                variants=variants,
                rerun=args.rerun,
                progress=not args.no_progress,
                use_cache=not args.no_cache,
            ),
        )
    except (GLUnavailableError, DatasetError) as e:  # the GL message names the packages to install
        print(f"error: {e}", file=sys.stderr)
        return EXIT_USAGE
    print(result.summary)
    return EXIT_OK if result.passed else EXIT_GATE_FAILED


if __name__ == "__main__":
    exit_with(main())
