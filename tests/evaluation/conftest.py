"""A small scored synthetic run shared by the metrics.json, report, plot and rerun tests."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from evaluation.gates import Gate, check_gates
from evaluation.metrics import make_windows, score
from evaluation.metrics_json import build_metrics, variant_entry
from evaluation.synthetic import SyntheticRun, synthetic_run


@dataclass(frozen=True)
class ScoredRun:
    run: SyntheticRun
    windows: dict[str, tuple[float, float]]
    doc: dict
    gates: list[Gate]


GATES = [
    Gate("ekf", "gps_outage", "rmse_m.x", 3.6),
    Gate("ekf_no_vo", "gps_outage", "rmse_horizontal_m", 5.0, comparison="min", ratio_to="ekf"),
    Gate("ekf", "full", "nees_pos_mean", 1.0),  # fails on purpose
]


@pytest.fixture(scope="session")
def scored() -> ScoredRun:
    run = synthetic_run(duration_s=120.0, seed=3, outages=[(80.0, 120.0)])
    windows = make_windows(run.duration_s, run.outages)
    variants = {
        name: variant_entry(
            score(est, run.gt, windows, updates=run.updates[name]),
            ekf_us_per_imu_median=55.0,
            vo_hz=20.0 if name == "ekf" else None,
        )
        for name, est in run.estimates.items()
    }
    doc = build_metrics("gps_outage_500s", 7, 12.5, variants, check_gates(variants, GATES))
    return ScoredRun(run, windows, doc, GATES)
