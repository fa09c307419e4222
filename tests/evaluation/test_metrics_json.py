"""metrics.json: exactly the DESIGN.md §3 keys, strict JSON, atomic and byte-stable."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from evaluation.metrics_json import build_metrics, read_metrics_json, validate, write_metrics_json


def test_schema_keys_match_design(scored, tmp_path: Path) -> None:
    write_metrics_json(tmp_path / "metrics.json", scored.doc)
    doc = json.loads((tmp_path / "metrics.json").read_text())
    assert list(doc) == ["scenario", "seed", "wall_s", "passed", "variants", "gates"]
    assert doc["scenario"] == "gps_outage_500s" and doc["seed"] == 7 and doc["wall_s"] == 12.5
    assert doc["passed"] is False  # one gate fails on purpose
    assert set(doc["variants"]) == {"ekf", "ekf_no_vo"}
    ekf = doc["variants"]["ekf"]
    assert set(ekf["timing"]) == {"ekf_us_per_imu_median", "vo_hz"}
    assert set(ekf["windows"]) == {"full", "gps_outage"}
    w = ekf["windows"]["gps_outage"]
    assert {"t0", "t1", "rmse_m", "ate_rmse_m", "nees_pos_mean", "within_3sigma"} <= set(w)
    assert (w["t0"], w["t1"]) == (80.0, 120.0)
    assert set(w["rmse_m"]) == {"x", "y", "z"} and set(w["within_3sigma"]) == {"x", "y", "z"}
    assert all(isinstance(v, float) for v in w["rmse_m"].values())
    assert doc["variants"]["ekf_no_vo"]["timing"]["vo_hz"] is None
    for g in doc["gates"]:
        assert {"variant", "window", "metric", "value", "threshold", "passed"} <= set(g)
    assert [g["passed"] for g in doc["gates"]] == [True, True, False]


def test_round_trip_and_same_bytes(scored, tmp_path: Path) -> None:
    write_metrics_json(tmp_path / "a.json", scored.doc)
    write_metrics_json(tmp_path / "b.json", scored.doc)
    assert (tmp_path / "a.json").read_bytes() == (tmp_path / "b.json").read_bytes()
    back = read_metrics_json(tmp_path / "a.json")
    assert back["variants"]["ekf"]["windows"]["full"]["ate_rmse_m"] == pytest.approx(
        scored.doc["variants"]["ekf"]["windows"]["full"]["ate_rmse_m"]
    )


def test_nan_and_numpy_become_plain_json(tmp_path: Path) -> None:
    window = {
        "t0": np.float64(0.0),
        "t1": 10.0,
        "rmse_m": {"x": float("nan"), "y": np.float32(1.5), "z": 1.0},
        "ate_rmse_m": float("inf"),
        "nees_pos_mean": None,
        "within_3sigma": dict.fromkeys("xyz"),
        "n_samples": np.int64(3),
        "nees_band_95": (1.0, 2.0),
    }
    doc = build_metrics(
        "s",
        1,
        1.0,
        {"ekf": {"windows": {"full": window}, "timing": {"ekf_us_per_imu_median": None, "vo_hz": None}}},
        [],
    )
    assert doc["passed"] is True  # no gates: nothing failed
    write_metrics_json(tmp_path / "m.json", doc)
    w = json.loads((tmp_path / "m.json").read_text())["variants"]["ekf"]["windows"]["full"]
    assert (
        w["rmse_m"]["x"] is None and w["ate_rmse_m"] is None and w["n_samples"] == 3 and w["nees_band_95"] == [1.0, 2.0]
    )


def test_missing_key_is_named() -> None:
    timing = {"ekf_us_per_imu_median": 1.0, "vo_hz": 1.0}
    variants = {"ekf": {"windows": {"full": {"t0": 0.0}}, "timing": timing}}
    doc = {"scenario": "s", "seed": 1, "wall_s": 1.0, "passed": True, "gates": [], "variants": variants}
    with pytest.raises(ValueError, match=r"variants\.ekf\.windows\.full: missing key 't1'"):
        validate(doc)
