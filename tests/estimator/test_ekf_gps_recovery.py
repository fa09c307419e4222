"""GPS back after a 120 s outage with a noisy, drifting IMU (beyond the paper): the recovery reset brings
the error under 3 m within 10 s; a naive filter (no reset) keeps rejecting GPS. A multipath jump with good
reported accuracy is rejected by the chi-square gate and does not trigger the reset, unless the rejections
last ``recovery_lockout_s``. The recovery also works with the GPS-error state (``gps.bias_state``) on
Gauss-Markov GPS errors."""

from __future__ import annotations

import numpy as np

from estimator.bench import matching_config
from estimator.config import EkfConfig
from estimator.pipeline import run_estimator
from estimator.synthetic import SyntheticConfig, generate, position_error_n
from measurements.config import load, merge, to_dict

T_BACK = 140.0


# GPS error with the GPS-error state: white 0.3 m plus a Gauss-Markov 1.4 m, tau 180 s, per horizontal axis
_MARKOV = {"gps_h_acc_m": 0.3, "gps_markov_sigma_m": 1.4, "gps_markov_tau_s": 180.0}


def _horizontal_error(
    recovery_rejections: int, gps_bias_state: bool = False
) -> tuple[np.ndarray, np.ndarray, dict[str, int]]:
    # The IMU is worse than the filter believes (vibration, bias drift): the state drifts beyond its P.
    sc = SyntheticConfig(
        duration_s=T_BACK + 20.0,
        seed=4,
        imu_rate_hz=100.0,
        with_vo=False,
        gps_outage_s=(20.0, T_BACK),
        accelerometer_noise_density=0.01,
        accelerometer_random_walk=1.5e-3,
        **(_MARKOV if gps_bias_state else {}),
    )
    nominal = matching_config(SyntheticConfig())
    gps = {"recovery_rejections": recovery_rejections, "bias_state": gps_bias_state, "bias_sigma_m": 1.4}
    cfg = load(EkfConfig, merge(to_dict(nominal), {"gps": gps}))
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


def test_gps_recovery_after_120_s_outage_with_gps_error_state() -> None:
    """The same outage on Gauss-Markov GPS errors with the GPS-error state on: GPS is taken back (reset), the
    error returns under 3 m and the fixes after the reset are accepted again."""
    t, err, counters = _horizontal_error(recovery_rejections=5, gps_bias_state=True)
    assert err[np.searchsorted(t, T_BACK) - 1] > 10.0
    after = (t >= T_BACK + 10.0) & (t <= T_BACK + 20.0)
    assert err[after].max() < 3.0
    assert counters["gps_reset"] >= 1
    assert counters["gps_ok"] > 0.85 * 5 * 40.0  # most of the 200 fixes (20 s before the outage, 20 s after)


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


def test_a_lasting_lockout_ends_in_a_reset() -> None:
    """GPS rejected for 30 s since the last accepted fix (here a lasting offset; in flight a state dragged off
    by bad VO, GPS never lost) is taken back; switched off, the filter stays locked out."""
    sc = SyntheticConfig(duration_s=80.0, seed=8, gps_jump=(15.0, 80.0, 8.0, -6.0, 4.0))
    flight = generate(sc)
    nominal = matching_config(sc)
    for lockout_s, resets in ((30.0, True), (1e6, False)):
        cfg = load(EkfConfig, merge(to_dict(nominal), {"gps": {"recovery_lockout_s": lockout_s}}))
        result = run_estimator(flight.records, cfg)
        gps = [u for u in result.updates if u.sensor == "gps"]
        reset_t = [u.t_s for u in gps if u.reason == "reset"]
        after = [u.accepted for u in gps if u.t_s > 55.0]
        if resets:
            last_ok = max(u.t_s for u in gps if u.accepted and u.reason != "reset" and u.t_s < reset_t[0])
            assert 30.0 <= reset_t[0] - last_ok < 31.0
            assert np.mean(after) > 0.85  # GPS followed again
        else:
            assert reset_t == [] and np.mean(after) < 0.1
