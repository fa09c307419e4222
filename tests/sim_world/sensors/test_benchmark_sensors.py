"""Benchmark: every non-camera sensor plus ground truth for the 720 s flight at 500 Hz (360k steps)."""

from __future__ import annotations

import pytest
from sensor_traces import circle_trace

from sim_world.sensors.events import GpsOutage
from sim_world.sensors.suite import load_suite_config, simulate_sensors


@pytest.mark.slow
def test_benchmark_all_non_camera_sensors_720s_at_500hz(benchmark) -> None:
    trace = circle_trace(720.0, 500.0)
    cfg = load_suite_config({})
    events = [GpsOutage(t0_s=500.0)]

    def run():
        streams = simulate_sensors(trace, cfg, events, seed=7)
        return streams, len(streams.imu.samples)

    streams, n_imu = benchmark.pedantic(run, rounds=1, iterations=1)
    assert n_imu == 72000 and len(streams.gps) == 2000 and streams.gps[-1].t_s < 500.0
