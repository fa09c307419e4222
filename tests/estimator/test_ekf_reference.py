"""The EKF's numbers are frozen: the estimate on bench-like streams equals a stored run of the reference code.

``data/ekf_reference.npz`` was written by the dense-covariance implementation (commit f4359f5, before the
block-sparse propagation). Regenerate only for an intended change of results:
``python tests/estimator/test_ekf_reference.py``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from estimator.bench import RATES, matching_config
from estimator.pipeline import run_estimator
from estimator.synthetic import SyntheticConfig, generate

_DATA = Path(__file__).parent / "data" / "ekf_reference.npz"
_EVERY = 40  # stored track rows: every 40th IMU sample (and the last)
_REFERENCE_DIM = 22  # error-state dimension of the stored run

# The bench's rate sets (harness: VO on time; stress: delayed VO replays), the latter also with the
# barometer-bias state, a GPS outage and the pseudo-absolute VO mode.
CASES = {
    "harness": (dict(duration_s=40.0, seed=1, **RATES["harness"]), {}),
    "stress": (dict(duration_s=20.0, seed=2, **RATES["stress"]), {}),
    "stress_baro_bias_pseudo": (
        dict(duration_s=20.0, seed=3, baro_drift_m_sqrt_s=0.05, gps_outage_s=(10.0, 16.0), **RATES["stress"]),
        {"baro": {"bias_state": True}, "vo": {"vo_mode": "pseudo_absolute", "pseudo_absolute_until_s": 12.0}},
    ),
}


def run_case(name: str) -> dict[str, np.ndarray]:
    """The arrays compared for one case: track rows, P diagonal, final P and the update records' NIS."""
    sc_kwargs, overrides = CASES[name]
    sc = SyntheticConfig(**sc_kwargs)
    cfg = matching_config(sc)
    for section, values in overrides.items():
        cfg = dataclasses.replace(cfg, **{section: dataclasses.replace(getattr(cfg, section), **values)})
    res = run_estimator(generate(sc).records, cfg)
    tr = res.track
    rows = np.unique(np.r_[np.arange(0, tr.t_s.size, _EVERY), tr.t_s.size - 1])
    track = np.hstack([tr.t_s[:, None], tr.p_nb_m, tr.R_nb.reshape(-1, 9), tr.v_n_m_s, tr.b_g_rad_s, tr.b_a_m_s2])
    nis = np.array([[u.t_s, float(u.accepted), u.nis] for u in res.updates])
    P_diag = res.P_diag[rows, :_REFERENCE_DIM]  # the stored run predates the GPS-error slots (IDX.b_gps)
    return {f"{name}_track": track[rows], f"{name}_P_diag": P_diag, f"{name}_nis": nis}


@pytest.mark.parametrize("name", sorted(CASES))
def test_estimate_equals_stored_reference(name: str) -> None:
    ref = np.load(_DATA)
    got = run_case(name)
    for key in got:
        assert got[key].shape == ref[key].shape, key
    # states (m, rad, m/s) to 1e-9 absolute, variances to 1e-9 relative; NIS (~1) to 1e-8 absolute, since a
    # rounding-level change of a residual (1e-11 m) moves the NIS of a near-zero innovation by ~1e-9
    np.testing.assert_allclose(got[f"{name}_track"], ref[f"{name}_track"], rtol=0.0, atol=1e-9)
    np.testing.assert_allclose(got[f"{name}_P_diag"], ref[f"{name}_P_diag"], rtol=1e-9, atol=1e-20)
    np.testing.assert_allclose(got[f"{name}_nis"], ref[f"{name}_nis"], rtol=1e-9, atol=1e-8, equal_nan=True)


def main() -> None:
    arrays: dict[str, np.ndarray] = {}
    for name in sorted(CASES):
        arrays |= run_case(name)
    np.savez_compressed(_DATA, **arrays)
    print(f"wrote {_DATA}: " + ", ".join(f"{k} {v.shape}" for k, v in arrays.items()))


if __name__ == "__main__":
    main()
