"""Delayed measurements (Sec. 4.4, Fig. 8): fusing late through the ring buffer gives the in-order result."""

from __future__ import annotations

import dataclasses

import numpy as np

from estimator.bench import matching_config
from estimator.ekf import Ekf
from estimator.synthetic import SyntheticConfig, generate
from measurements import BaroSample, GpsFix, ImuSample, RelativePose


def _in_order(records: list) -> list:
    """The same measurements, each arriving at its own measurement time (IMU first on ties)."""
    out = []
    for r in records:
        if isinstance(r, RelativePose):
            r = dataclasses.replace(r, t_arrival_s=r.t_to_s)
        elif not isinstance(r, ImuSample):
            r = dataclasses.replace(r, t_arrival_s=r.t_s)
        out.append(r)
    arrival = {ImuSample: lambda r: r.t_s, RelativePose: lambda r: r.t_to_s}
    return sorted(out, key=lambda r: (arrival.get(type(r), lambda r: r.t_s)(r), not isinstance(r, ImuSample)))


def _feed(records: list, ekf: Ekf) -> Ekf:
    for r in records:
        ekf.process(r)
    ekf.flush()
    return ekf


def test_delayed_path_equals_in_order_fusion() -> None:
    sc = SyntheticConfig(duration_s=12.0, seed=3, gps_latency_s=0.3, vo_latency_s=0.12)
    flight = generate(sc)
    cfg = matching_config(sc)
    late = _feed(flight.records, Ekf(cfg))
    in_order = _feed(_in_order(flight.records), Ekf(cfg))
    assert late.counters["reintegrated_steps"] > 1000  # the delayed path really ran
    assert in_order.counters.get("reintegrated_steps", 0) < late.counters["reintegrated_steps"] / 10
    xa, xb = late.state, in_order.state
    np.testing.assert_allclose(xa.p_nb, xb.p_nb, rtol=0, atol=1e-9)
    np.testing.assert_allclose(xa.R_nb, xb.R_nb, rtol=0, atol=1e-12)
    np.testing.assert_allclose(xa.v_b, xb.v_b, rtol=0, atol=1e-9)
    np.testing.assert_allclose(xa.b_a, xb.b_a, rtol=0, atol=1e-12)
    np.testing.assert_allclose(late.covariance, in_order.covariance, rtol=1e-9, atol=1e-15)
    # the final update records (decisions and innovations) agree as well
    fused_a = {(u.sensor, u.t_s): u for u in late.updates if np.isfinite(u.nis)}
    fused_b = {(u.sensor, u.t_s): u for u in in_order.updates if np.isfinite(u.nis)}
    assert fused_a.keys() == fused_b.keys() and len(fused_a) > 300
    for key, ua in fused_a.items():
        ub = fused_b[key]
        assert ua.accepted == ub.accepted
        np.testing.assert_allclose(ua.innovation, ub.innovation, rtol=0, atol=1e-9)


def test_delayed_measurement_inside_buffer_is_fused_older_is_rejected() -> None:
    sc = SyntheticConfig(duration_s=8.0, seed=1, with_vo=False, with_baro=False)
    flight = generate(sc)
    ekf = Ekf(matching_config(sc))
    for r in flight.records:
        ekf.process(r)
    now = ekf.state.t_s
    pressure = 101325.0 * (1 - 0.0065 * 150.0 / 288.15) ** 5.2559
    ekf.process(BaroSample(now - 3.0, now, pressure, 288.0))  # the first baro: sets the reference
    assert ekf.counters["baro_too_old"] == 1
    assert ekf.updates[-1].reason == "too_old" and not ekf.updates[-1].accepted
    ekf.process(BaroSample(now - 1.5, now, pressure, 288.0))  # inside the 2 s buffer: fused at its time
    ekf.flush()
    assert ekf.counters["baro_ok"] + ekf.counters.get("baro_chi2", 0) == 1
    assert ekf.counters["reintegrated_steps"] >= int(1.5 * sc.imu_rate_hz) - 1
    assert isinstance(flight.records[0], ImuSample | GpsFix)
