"""The optional barometer-bias state (beyond the paper, off by default) keeps the height consistent when
the barometer drifts; without it the filter is overconfident in z."""

from __future__ import annotations

import numpy as np

from estimator.bench import matching_config
from estimator.config import EkfConfig
from estimator.pipeline import run_estimator
from estimator.state import IDX
from estimator.synthetic import SyntheticConfig, generate, position_error_n
from measurements.config import load, merge, to_dict


def _z_within_3_sigma(bias_state: bool) -> tuple[float, np.ndarray]:
    sc = SyntheticConfig(duration_s=40.0, seed=0, baro_drift_m_sqrt_s=0.1)
    flight = generate(sc)
    baro = {"bias_state": bias_state, "bias_random_walk_m_sqrt_s": 0.1, "bias_sigma_m": 0.1}
    result = run_estimator(flight.records, load(EkfConfig, merge(to_dict(matching_config(sc)), {"baro": baro})))
    err = position_error_n(flight, result.track.t_s, result.track.p_nb_m, result.nav_origin)
    sigma_z = np.sqrt(result.track.P_p_nb_m2[:, 2, 2])
    return float(np.mean(np.abs(err[:, 2]) <= 3.0 * sigma_z)), result.P_diag[:, IDX.b_baro.start]


def test_baro_bias_state_restores_height_consistency() -> None:
    off, var_off = _z_within_3_sigma(False)
    on, var_on = _z_within_3_sigma(True)
    assert np.all(var_off == 0.0)  # inert when off: exactly the 21-state filter of the paper
    assert np.all(var_on > 0.0)
    assert on >= 0.95 > off
