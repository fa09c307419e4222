"""Metrics on hand-made trajectories with known answers; NEES band; windows; update statistics."""

from __future__ import annotations

import numpy as np
import pytest

from evaluation.align import Associated
from evaluation.metrics import (
    ate_rmse,
    effective_sample_size,
    make_windows,
    nees_band_95,
    rmse_per_axis,
    rpe_translation_m,
    score,
    update_statistics,
    window_metrics,
)
from evaluation.synthetic import estimate_from_truth, gauss_markov_error, random_walk_track
from measurements import UpdateRecord

EYE = np.eye(3)


def _straight(n: int = 101, dt: float = 0.1, speed: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.arange(n) * dt
    return t, np.column_stack([speed * t, np.zeros(n), np.zeros(n)]), np.broadcast_to(EYE, (n, 3, 3)).copy()


def _assoc(t: np.ndarray, p_est: np.ndarray, p_gt: np.ndarray, R: np.ndarray, P: np.ndarray) -> Associated:
    return Associated(t, p_est, R, P, p_gt, R)


def test_constant_offset_known_answers() -> None:
    t, p, R = _straight()
    off = np.array([3.0, -4.0, 12.0])
    P = np.broadcast_to(np.diag([0.81, 4.0, 16.0]), (t.size, 3, 3)).copy()
    m = window_metrics(_assoc(t, p + off, p, R, P), 0.0, 10.0)
    assert m["rmse_m"] == pytest.approx({"x": 3.0, "y": 4.0, "z": 12.0})
    assert m["ate_rmse_m"] == pytest.approx(13.0)
    assert m["rmse_horizontal_m"] == pytest.approx(5.0)
    assert m["max_error_m"] == pytest.approx(13.0)
    assert m["nees_pos_mean"] == pytest.approx(9.0 / 0.81 + 4.0 + 9.0)
    assert m["within_3sigma"] == {"x": 0.0, "y": 1.0, "z": 1.0}
    # A constant offset is no drift at all.
    assert m["rpe_drift_pct"] == pytest.approx(0.0, abs=1e-9)
    assert m["n_samples"] == t.size


def test_rmse_and_ate_of_alternating_error() -> None:
    err = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, -2.0, 0.0]])
    assert rmse_per_axis(err) == pytest.approx({"x": np.sqrt(0.5), "y": np.sqrt(2.0), "z": 0.0})
    assert ate_rmse(err) == pytest.approx(np.sqrt(2.5))


def test_scale_drift_gives_known_rpe() -> None:
    # The estimate flies 2 % too far: every segment of length d is off by 0.02 d.
    t, p, R = _straight(n=1001, dt=0.1)
    a = _assoc(t, p * 1.02, p, R, np.broadcast_to(EYE, (t.size, 3, 3)).copy())
    e, dist = rpe_translation_m(a, 10.0)
    np.testing.assert_allclose(dist, 10.0, rtol=0.1)
    np.testing.assert_allclose(e, 0.02 * dist, rtol=1e-9)
    m = window_metrics(a, 0.0, 100.0)
    assert m["rpe_drift_pct"] == pytest.approx(2.0)
    assert [s["length_m"] for s in m["rpe_segments"]] == pytest.approx([10.0, 20.0, 30.0, 40.0, 50.0])
    fixed = window_metrics(a, 0.0, 100.0, segment_lengths_m=[7.0, 1000.0])
    assert [s["n_pairs"] > 0 for s in fixed["rpe_segments"]] == [True, False]  # longer than the path: no pairs
    assert fixed["rpe_drift_pct"] == pytest.approx(2.0) and fixed["rpe_segments"][1]["drift_pct_mean"] is None


def test_rpe_is_expressed_in_the_start_frame() -> None:
    # Heading error at the start of each segment rotates the estimated displacement: a yaw error of
    # phi on a segment of length d gives a translation error of 2 d sin(phi / 2).
    t, p, R = _straight(n=201, dt=0.1)
    phi = 0.1
    c, s = np.cos(phi), np.sin(phi)
    R_est = np.broadcast_to(np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]), (t.size, 3, 3)).copy()
    a = Associated(t, p, R_est, np.broadcast_to(EYE, (t.size, 3, 3)).copy(), p, R)
    e, dist = rpe_translation_m(a, 5.0)
    np.testing.assert_allclose(e, 2 * dist * np.sin(phi / 2), rtol=1e-9)


def test_no_covariance_gives_none_not_garbage() -> None:
    t, p, R = _straight()
    m = window_metrics(_assoc(t, p, p, R, np.zeros((t.size, 3, 3))), 0.0, 10.0)
    assert m["nees_pos_mean"] is None and m["within_3sigma"] == {"x": None, "y": None, "z": None}


def test_empty_window_is_named() -> None:
    t, p, R = _straight()
    with pytest.raises(ValueError, match=r"window \[50.0, 60.0\] s"):
        window_metrics(_assoc(t, p, p, R, np.zeros((t.size, 3, 3))), 50.0, 60.0)


def test_windows() -> None:
    assert make_windows(720.0, [(500.0, None)]) == {"full": (0.0, 720.0), "gps_outage": (500.0, 720.0)}
    assert make_windows(720.0, [(500.0, 900.0), (300.0, 360.0)]) == {
        "full": (0.0, 720.0),
        "gps_outage_1": (300.0, 360.0),
        "gps_outage_2": (500.0, 720.0),
    }
    assert make_windows(10.0) == {"full": (0.0, 10.0)}
    with pytest.raises(ValueError, match=r"outages\[0\]"):
        make_windows(720.0, [(800.0, 900.0)])
    with pytest.raises(ValueError, match="duration_s"):
        make_windows(-1.0)


def test_nees_of_consistent_iid_data_is_in_band_and_inconsistent_is_out() -> None:
    gt = random_walk_track(100.0, 200.0, seed=11)
    windows = {"full": (0.0, 100.0)}
    ok = score(estimate_from_truth(gt, 100.0, (1.0, 2.0, 0.5), seed=12, tau_s=0.005), gt, windows)["full"]
    lo, hi = ok["nees_band_95"]
    assert lo < ok["nees_pos_mean"] < hi
    assert ok["nees_n_eff"] > 0.5 * ok["n_samples"]  # white errors: nearly all samples independent
    assert all(0.99 < v < 1.0 for v in ok["within_3sigma"].values())
    bad = score(estimate_from_truth(gt, 100.0, (1.0, 2.0, 0.5), seed=12, tau_s=0.005, overconfidence=2.0), gt, windows)[
        "full"
    ]
    assert bad["nees_pos_mean"] > bad["nees_band_95"][1]
    under = score(
        estimate_from_truth(gt, 100.0, (1.0, 2.0, 0.5), seed=12, tau_s=0.005, overconfidence=0.5), gt, windows
    )["full"]
    assert under["nees_pos_mean"] < under["nees_band_95"][0]


def test_nees_band_coverage_on_correlated_consistent_errors() -> None:
    # Correlated (tau = 0.5 s at 100 Hz) consistent errors: the band over n_eff covers the mean ~95 %.
    rng = np.random.default_rng(21)
    hits = 0
    runs = 200
    for _ in range(runs):
        e = gauss_markov_error(np.ones((3000, 3)), 0.01, 0.5, rng)
        nees = np.sum(e**2, axis=1)
        lo, hi = nees_band_95(effective_sample_size(nees))
        hits += lo <= nees.mean() <= hi
    assert 0.88 <= hits / runs <= 0.995


def test_effective_sample_size_of_white_and_constant_series() -> None:
    rng = np.random.default_rng(5)
    x = rng.normal(size=5000)
    assert 0.8 * x.size < effective_sample_size(x) <= x.size
    assert effective_sample_size(np.ones(100)) == 100.0
    assert nees_band_95(1e6) == pytest.approx((3.0, 3.0), rel=0.01)


def test_update_statistics() -> None:
    def rec(sensor: str, t: float, ok: bool, reason: str, nis: float) -> UpdateRecord:
        return UpdateRecord(sensor, t, ok, reason, np.zeros(3 if sensor == "gps" else 1), EYE, nis, 11.3)

    updates = [
        rec("gps", 1.0, True, "ok", 2.0),
        rec("gps", 2.0, False, "chi2", 20.0),
        rec("gps", 3.0, False, "nan", float("nan")),
        rec("baro", 1.5, True, "ok", 1.0),
        rec("gps", 9.0, True, "ok", 5.0),
    ]
    s = update_statistics(updates, 0.0, 5.0)
    assert s["gps"] == {
        "n": 3,
        "accepted": 1,
        "rejected": {"chi2": 1, "nan": 1},
        "acceptance_rate": pytest.approx(1 / 3),
        "nis_mean": pytest.approx(11.0),
        "nis_dof": 3,
    }
    assert s["baro"]["n"] == 1 and s["baro"]["rejected"] == {}
    assert list(s) == ["baro", "gps"]


def test_nan_covariance_gives_none_and_scores_are_deterministic() -> None:
    t, p, R = _straight()
    P = np.broadcast_to(EYE, (t.size, 3, 3)).copy()
    P[5] = np.nan
    assert window_metrics(_assoc(t, p + 0.1, p, R, P), 0.0, 10.0)["nees_pos_mean"] is None
    gt = random_walk_track(20.0, 200.0, seed=1)
    est = estimate_from_truth(gt, 100.0, (1.0, 1.0, 1.0), seed=2)
    assert score(est, gt, {"full": (0.0, 20.0)}) == score(est, gt, {"full": (0.0, 20.0)})
