"""Degenerate input never kills the filter: each bad record is rejected and counted, estimation goes on,
and the covariance stays symmetric positive semi-definite."""

from __future__ import annotations

import dataclasses

import numpy as np

from estimator.bench import matching_config
from estimator.pipeline import run_estimator
from estimator.state import IDX
from estimator.state_helper import StateHelper
from estimator.synthetic import SyntheticConfig, generate, position_error_n
from measurements import BaroSample, GpsFix, ImuSample, RelativePose

SC = SyntheticConfig(duration_s=12.0, seed=2)


def _corrupt(records: list) -> list:
    out: list = []
    n_imu = n_gps = n_baro = n_vo = 0
    for r in records:
        if isinstance(r, ImuSample):
            n_imu += 1
            if 5.0 < r.t_s <= 5.2:  # an IMU gap of 0.2 s
                continue
            if n_imu == 700:
                out.append(dataclasses.replace(r, gyro_b_rad_s=np.array([np.nan, 0.0, 0.0])))
                continue
            if n_imu == 800:
                out.append(dataclasses.replace(r, accel_b_m_s2=np.array([0.0, np.inf, 0.0])))
                continue
            out.append(r)
            if n_imu == 900:
                out.append(r)  # duplicated timestamp
            if n_imu == 1000:
                out.append(dataclasses.replace(r, t_s=r.t_s - 0.5))  # out of order
            if n_imu == 1100:
                out.append(dataclasses.replace(r, t_s=r.t_s + 1000.0))  # a corrupt timestamp far ahead
        elif isinstance(r, GpsFix):
            n_gps += 1
            if n_gps == 20:
                out.append(dataclasses.replace(r, lat_deg=np.nan))
                continue
            out.append(r)
            if n_gps == 25:
                out.append(r)
            if n_gps == 30:
                out.append(dataclasses.replace(r, t_s=r.t_s - 1.0))
            if n_gps == 35:
                out.append(dataclasses.replace(r, t_s=r.t_s + 0.01, num_sats=2))
            if n_gps == 40:
                out.append(dataclasses.replace(r, t_s=r.t_s + 500.0))  # far ahead of the IMU
        elif isinstance(r, BaroSample):
            n_baro += 1
            if n_baro == 50:
                out.append(dataclasses.replace(r, pressure_pa=np.nan))
                continue
            if n_baro == 60:
                out.append(dataclasses.replace(r, pressure_pa=-5.0))
                continue
            out.append(r)
        elif isinstance(r, RelativePose):
            n_vo += 1
            if n_vo == 40:
                out.append(dataclasses.replace(r, cov=np.full((6, 6), np.nan)))
            elif n_vo == 50:
                out.append(dataclasses.replace(r, cov=-np.eye(6)))
            elif n_vo == 60:
                out.append(dataclasses.replace(r, R_c0c1=2.0 * np.eye(3)))
            else:
                out.append(r)
        else:
            out.append(r)
    out.append("not a measurement")
    return out


def test_degenerate_inputs_are_rejected_counted_and_survived() -> None:
    flight = generate(SC)
    cfg = matching_config(SC)
    result = run_estimator(_corrupt(flight.records), cfg)
    c = result.counters
    expected = {
        "imu_nan": 2,
        "imu_duplicate": 1,
        "imu_out_of_order": 1,
        "imu_gap": 1,
        "imu_time_jump": 1,
        "gps_future": 1,
        "gps_nan": 1,
        "gps_duplicate": 1,
        "gps_out_of_order": 1,
        "gps_health": 1,
        "baro_nan": 1,
        "baro_invalid": 1,
        "vo_nan": 1,
        "vo_bad_cov": 1,
        "vo_bad_rotation": 1,
        "unknown_record": 1,
    }
    for key, n in expected.items():
        assert c.get(key) == n, (key, c.get(key))
    rejected = [u for u in result.updates if u.reason in ("nan", "bad_cov", "bad_rotation", "duplicate")]
    assert rejected and not any(u.accepted for u in rejected)
    # estimation went on: same accuracy as the clean run
    err = position_error_n(flight, result.track.t_s, result.track.p_nb_m, result.nav_origin)
    assert result.track.t_s[-1] == flight.t_s[-1]
    assert np.all(np.diff(result.track.t_s) > 0)  # rejected samples add no output rows
    assert np.abs(err[-200:]).max() < 1.0
    assert np.all(np.isfinite(result.track.p_nb_m)) and np.all(result.P_diag[:, : IDX.theta_nl.stop] > 0)
    for P in result.track.P_p_nb_m2[::100]:
        np.testing.assert_allclose(P, P.T, atol=1e-12)
        assert np.linalg.eigvalsh(P).min() > 0


def test_covariance_repair_is_counted() -> None:
    helper = StateHelper(matching_config(SC).imu, 1e-12)
    P = np.eye(IDX.dim)
    P[0, 1] = P[1, 0] = 2.0  # indefinite
    P_fixed = helper.ensure_spd(P)
    assert helper.repairs == 1
    assert np.linalg.eigvalsh(P_fixed).min() > 0
    np.testing.assert_allclose(P_fixed, P_fixed.T)
    helper.ensure_spd(np.eye(IDX.dim))
    assert helper.repairs == 1


def test_real_imu_dropout_is_bridged() -> None:
    flight = generate(SC)
    records = [r for r in flight.records if not (isinstance(r, ImuSample) and 6.0 < r.t_s <= 7.5)]
    result = run_estimator(records, matching_config(SC))
    assert result.counters["imu_time_jump"] == 1 and result.counters["imu_gap_long"] == 1  # 1.5 s > imu.max_gap_s
    assert result.track.t_s[-1] == flight.t_s[-1]
    err = position_error_n(flight, result.track.t_s, result.track.p_nb_m, result.nav_origin)
    assert np.abs(err[-200:]).max() < 1.5
