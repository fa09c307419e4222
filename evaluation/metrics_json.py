"""``metrics.json`` of a run folder, exactly the schema of DESIGN.md §3 (CI and users' scripts read it).

Beyond it (added, nothing renamed): ``windows.<w>.truth.paper`` holds the window's accuracy against the
paper's truth (GPS and barometer relative to take-off); the window's own keys stay the true truth's.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from measurements.io import atomic_write_text

TOP_KEYS = ("scenario", "seed", "wall_s", "passed", "variants", "gates")
WINDOW_KEYS = ("t0", "t1", "rmse_m", "ate_rmse_m", "nees_pos_mean", "within_3sigma")
AXIS_KEYS = ("x", "y", "z")
TIMING_KEYS = ("ekf_us_per_imu_median", "vo_hz")
GATE_KEYS = ("variant", "window", "metric", "value", "threshold", "passed")


def variant_entry(
    windows: Mapping[str, Mapping],
    ekf_us_per_imu_median: float | None = None,
    vo_hz: float | None = None,
    **extra: Any,
) -> dict:
    """``variants.<name>``: the window dicts of :func:`evaluation.metrics.score` and the timing block."""
    return {
        "windows": dict(windows),
        "timing": {"ekf_us_per_imu_median": ekf_us_per_imu_median, "vo_hz": vo_hz},
        **extra,
    }


def build_metrics(
    scenario: str, seed: int, wall_s: float, variants: Mapping[str, Mapping], gates: list[Mapping]
) -> dict:
    """The whole document; ``passed`` is true when every gate passed. Raises ValueError on a missing key."""
    doc = {
        "scenario": str(scenario),
        "seed": int(seed),
        "wall_s": float(wall_s),
        "passed": all(bool(g["passed"]) for g in gates),
        "variants": {name: dict(v) for name, v in variants.items()},
        "gates": [dict(g) for g in gates],
    }
    validate(doc)
    return doc


def validate(doc: Mapping) -> None:
    """Check the DESIGN.md §3 keys; the error names the path of the first missing key."""
    _require(doc, TOP_KEYS, "metrics")
    for name, v in doc["variants"].items():
        _require(v, ("windows", "timing"), f"variants.{name}")
        _require(v["timing"], TIMING_KEYS, f"variants.{name}.timing")
        for wname, w in v["windows"].items():
            where = f"variants.{name}.windows.{wname}"
            _require(w, WINDOW_KEYS, where)
            _require(w["rmse_m"], AXIS_KEYS, f"{where}.rmse_m")
            _require(w["within_3sigma"], AXIS_KEYS, f"{where}.within_3sigma")
            for truth, block in w.get("truth", {}).items():  # other truths (``paper``): the accuracy keys
                _require(block, ("rmse_m", "ate_rmse_m"), f"{where}.truth.{truth}")
                _require(block["rmse_m"], AXIS_KEYS, f"{where}.truth.{truth}.rmse_m")
    for i, g in enumerate(doc["gates"]):
        _require(g, GATE_KEYS, f"gates[{i}]")


def write_metrics_json(path: str | Path, doc: Mapping) -> None:
    """Write atomically, indented; NaN and infinities become null (strict JSON)."""
    validate(doc)
    atomic_write_text(path, json.dumps(_plain(doc), indent=2, allow_nan=False) + "\n")


def read_metrics_json(path: str | Path) -> dict:
    doc = json.loads(Path(path).read_text())
    validate(doc)
    return doc


def _require(node: Any, keys: tuple[str, ...], where: str) -> None:
    if not isinstance(node, Mapping):
        raise ValueError(f"{where}: expected a mapping, got {type(node).__name__}")
    missing = [k for k in keys if k not in node]
    if missing:
        raise ValueError(f"{where}: missing key {missing[0]!r}")


def _plain(x: Any) -> Any:
    if isinstance(x, Mapping):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, list | tuple | np.ndarray):
        return [_plain(v) for v in x]
    if isinstance(x, bool | np.bool_):
        return bool(x)
    if isinstance(x, int | np.integer):
        return int(x)
    if isinstance(x, float | np.floating):
        return float(x) if math.isfinite(x) else None
    return x
