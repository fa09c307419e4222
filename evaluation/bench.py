"""``python -m evaluation.bench``: median wall time of scoring a synthetic 720 s run (2 variants, 2 windows).

Stages timed separately: association + metrics (``score``), TUM/covariance writing, plots, metrics.json +
report, and optionally run.rrd. Timings depend on the machine and its load; nothing asserts them.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from evaluation.gates import Gate, check_gates
from evaluation.metrics import make_windows, score
from evaluation.metrics_json import build_metrics, variant_entry, write_metrics_json
from evaluation.plots import write_plots
from evaluation.report import write_report
from evaluation.synthetic import synthetic_run
from evaluation.trajectory_io import write_estimate, write_ground_truth
from evaluation.visualization import write_rrd

GATES = [
    Gate("ekf", "gps_outage", "rmse_m.x", 3.6),
    Gate("ekf_no_vo", "gps_outage", "rmse_horizontal_m", 5.0, comparison="min", ratio_to="ekf"),
]


def _median_s(fn: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m evaluation.bench", description=__doc__)
    parser.add_argument("--duration", type=float, default=720.0, help="synthetic run length [s] (default 720)")
    parser.add_argument("--repeats", type=int, default=3, help="repetitions per stage; the median is reported")
    parser.add_argument("--rrd", action="store_true", help="also time writing run.rrd")
    args = parser.parse_args(argv)
    if args.duration <= 0 or args.repeats < 1:
        parser.error("--duration must be > 0 and --repeats >= 1")
    run = synthetic_run(duration_s=args.duration)
    windows = make_windows(run.duration_s, run.outages)
    variants: dict = {}

    def do_score() -> None:
        for name, est in run.estimates.items():
            variants[name] = variant_entry(score(est, run.gt, windows, updates=run.updates[name]))

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)

        def do_files() -> None:
            write_ground_truth(out, run.gt)
            for name, est in run.estimates.items():
                write_estimate(out, name, est)

        def do_docs() -> None:
            doc = build_metrics("synthetic", 7, 0.0, variants, check_gates(variants, GATES))
            write_metrics_json(out / "metrics.json", doc)
            write_report(out / "report.md", doc)

        stages = {
            "score (associate + metrics)": do_score,
            "trajectory files": do_files,
            "plots": lambda: write_plots(out / "plots", run.gt, run.estimates, windows, run.updates),
            "metrics.json + report.md": do_docs,
        }
        if args.rrd:
            stages["run.rrd"] = lambda: write_rrd(out / "run.rrd", run.gt, run.estimates, None, run.updates, windows)
        n_est = sum(e.t_s.size for e in run.estimates.values())
        print(f"synthetic run: {args.duration:g} s, truth {run.gt.t_s.size} poses, estimates {n_est} poses")
        for label, fn in stages.items():
            print(f"{label:30s} median {_median_s(fn, args.repeats):8.3f} s over {args.repeats}")


if __name__ == "__main__":
    main()
