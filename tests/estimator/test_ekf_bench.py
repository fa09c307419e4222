"""The bench's rate sets produce the streams they name; the CLI reports both, thread CPU time first."""

from __future__ import annotations

import json

import numpy as np
import pytest

from estimator import bench
from estimator.synthetic import SyntheticConfig, generate
from measurements import BaroSample, GpsFix, ImuSample, RelativePose


def test_harness_rates_are_the_harness_stream() -> None:
    flight = generate(SyntheticConfig(duration_s=10.0, seed=0, **bench.RATES["harness"]))
    kinds = (ImuSample, GpsFix, BaroSample, RelativePose)
    by_type = {T: [r for r in flight.records if isinstance(r, T)] for T in kinds}
    assert len(by_type[ImuSample]) == 1000  # 100 Hz
    gps = by_type[GpsFix][1:]  # the first fix is the initialisation fix at the first IMU sample
    assert len(gps) == 40 and np.allclose([g.t_arrival_s - g.t_s for g in gps], 0.1)  # 4 Hz, 0.1 s latency
    assert len(by_type[BaroSample]) == 70  # 7 Hz
    vo = by_type[RelativePose]
    assert len(vo) == 99 and all(v.t_arrival_s == v.t_to_s for v in vo)  # 10 Hz, on time
    assert np.allclose(np.diff([v.t_to_s for v in vo]), 0.1)


def test_cli_reports_both_rate_sets_as_json(capsys) -> None:
    assert bench.main(["--duration", "6", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"harness", "stress"}
    for timing in out.values():
        assert timing["cpu_us_per_imu_mean"] > 0 and timing["cpu_us_per_imu_median"] > 0
    assert out["stress"]["imu_samples"] > 1.9 * out["harness"]["imu_samples"]


def test_unknown_rate_set_is_named() -> None:
    with pytest.raises(ValueError, match="rates: 'fast'"):
        bench.bench(6.0, rates="fast")
