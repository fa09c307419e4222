"""GPS back after a 120 s outage with a noisy, drifting IMU (beyond the paper): the recovery reset brings
the error under 3 m within 10 s; a naive filter (no reset) keeps rejecting GPS. A multipath jump with good
reported accuracy is rejected by the chi-square gate and does not trigger the reset."""

from __future__ import annotations

import numpy as np

from estimator.bench import matching_config
from estimator.config import EkfConfig
from estimator.pipeline import run_estimator
from estimator.synthetic import SyntheticConfig, generate, position_error_n
from measurements.config import load, merge, to_dict

T_BACK = 140.0


def _horizontal_error(recovery_rejections: int) -> tuple[np.ndarray, np.ndarray, dict[str, int]]:
    # The IMU is worse than the filter believes (vibration, bias drift): the state drifts beyond its P.
    sc = SyntheticConfig(
        duration_s=T_BACK + 20.0,
        seed=4,
        imu_rate_hz=100.0,
        with_vo=False,
        gps_outage_s=(20.0, T_BACK),
        accelerometer_noise_density=0.01,
        accelerometer_random_walk=1.5e-3,
    )
    nominal = matching_config(SyntheticConfig())
    cfg = load(EkfConfig, merge(to_dict(nominal), {"gps": {"recovery_rejections": recovery_rejections}}))
    flight = generate(sc)
    result = run_estimator(flight.records, cfg)
    err = position_error_n(flight, result.track.t_s, result.track.p_nb_m, result.nav_origin)
    return result.track.t_s, np.hypot(err[:, 0], err[:, 1]), result.counters


def test_gps_recovery_after_120_s_outage() -> None:
    t, err, counters = _horizontal_error(recovery_rejections=5)
    assert err[np.searchsorted(t, T_BACK) - 1] > 10.0  # it really drifted
    after = (t >= T_BACK + 10.0) & (t <= T_BACK + 20.0)
    assert err[after].max() < 3.0
    assert counters["gps_reset"] >= 1

    t, err, counters = _horizontal_error(recovery_rejections=0)  # naive: the 0.95 gate alone
    assert err[(t >= T_BACK + 10.0)].min() > 3.0
    assert counters.get("gps_reset", 0) == 0 and counters["gps_chi2"] > 40


def test_multipath_jump_is_rejected_not_reset_to() -> None:
    sc = SyntheticConfig(duration_s=40.0, seed=8, gps_jump=(15.0, 30.0, 8.0, -6.0, 4.0))
    flight = generate(sc)
    result = run_estimator(flight.records, matching_config(sc))
    err = position_error_n(flight, result.track.t_s, result.track.p_nb_m, result.nav_origin)
    horizontal = np.hypot(err[:, 0], err[:, 1])
    assert result.counters.get("gps_reset", 0) == 0
    jump = [u for u in result.updates if u.sensor == "gps" and 15.5 < u.t_s < 30.0]
    assert np.mean([not u.accepted for u in jump]) > 0.9
    assert horizontal.max() < 2.0
