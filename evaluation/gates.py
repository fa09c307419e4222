"""Accuracy gates over the metrics of a run (what CI and the runner's exit code check).

A gate reads one number from ``variants[variant]["windows"][window]`` by a dotted path (``rmse_m.x``),
or the ratio of that number to the same number of another variant (``ratio_to``), and compares it with
``threshold``: ``comparison="max"`` passes when value <= threshold, ``"min"`` when value >= threshold.
Example, "ekf_no_vo horizontally at least 5x worse than ekf in the outage"::

    Gate("ekf_no_vo", "gps_outage", "rmse_horizontal_m", 5.0, comparison="min", ratio_to="ekf")

``truth`` names what the metric is taken against: ``true`` (the simulator's truth, the default) or
``paper`` (the paper's GPS + barometer truth, the window's ``truth.paper`` block). ``stat`` is how a
campaign reduces the gate's per-seed values to one (``median``, ``mean``, ``min``, ``max``, ``p90``, ...);
a single run has one value per gate, which every statistic leaves as it is.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from evaluation.metrics import TRUTHS, UPDATE_NUMBERS, WINDOW_NUMBERS, window_for_truth
from measurements.config import ConfigError, load

STATS = ("median", "mean", "min", "max", "p10", "p25", "p75", "p90", "p95")


class GateError(ValueError):
    """A gate that names a variant, window or metric the run does not have."""


@dataclass(frozen=True, slots=True)
class Gate:
    variant: str
    window: str
    metric: str  # dotted path into the window dict, e.g. "rmse_m.x"
    threshold: float
    comparison: Literal["max", "min"] = field(default="max", metadata={"choices": ("max", "min")})
    ratio_to: str | None = None  # value = metric(variant) / metric(ratio_to)
    truth: str = field(default="true", metadata={"choices": TRUTHS})
    stat: str = field(default="median", metadata={"choices": STATS})  # across a campaign's seeds


def load_gates(data: Any, path: str = "gates") -> list[Gate]:
    """Gates from a YAML list of mappings; errors name the entry (``gates[2].comparison: ...``)."""
    if not isinstance(data, list):
        raise ConfigError(f"{path}: expected a list of gates, got {type(data).__name__}")
    gates = [load(Gate, _yaml_truth(g), f"{path}[{i}]") for i, g in enumerate(data)]
    for i, g in enumerate(gates):
        if not is_window_number(g.metric):
            raise ConfigError(
                f"{path}[{i}].metric: {g.metric!r} is not a number of a window; metrics: {', '.join(WINDOW_NUMBERS)},"
                f" updates.<sensor>.{{{','.join(UPDATE_NUMBERS)}}}, updates.<sensor>.rejected.<reason>"
            )
        if g.ratio_to == g.variant:
            raise ConfigError(f"{path}[{i}].ratio_to: {g.ratio_to!r} is the gate's own variant (the ratio is 1)")
    return gates


def is_window_number(metric: str) -> bool:
    """Whether ``metric`` is the dotted path of a number that every window dict has (or may have: updates)."""
    parts = metric.split(".")
    if parts[0] == "updates":
        return (len(parts) == 3 and parts[2] in UPDATE_NUMBERS) or (len(parts) == 4 and parts[2] == "rejected")
    return metric in WINDOW_NUMBERS


def _yaml_truth(g: Any) -> Any:
    """YAML reads ``truth: true`` as a boolean: take it as the name ``"true"``."""
    if isinstance(g, Mapping) and g.get("truth") is True:
        return {**g, "truth": "true"}
    return g


def _lookup(
    variants: Mapping[str, Mapping], variant: str, window: str, metric: str, truth: str = "true"
) -> float | None:
    if variant not in variants:
        raise GateError(f"gate variant {variant!r}: not in this run; variants: {', '.join(sorted(variants))}")
    windows = variants[variant].get("windows", {})
    if window not in windows:
        raise GateError(f"gate window {window!r}: not scored for {variant}; windows: {', '.join(sorted(windows))}")
    node: Any = window_for_truth(windows[window], truth)
    if node is None:
        raise GateError(f"gate truth {truth!r}: {variant}/{window} was not scored against it (no GPS reference)")
    for i, key in enumerate(metric.split(".")):
        if not isinstance(node, Mapping) or key not in node:
            here = ".".join(metric.split(".")[:i]) or "<window>"
            keys = ", ".join(sorted(node)) if isinstance(node, Mapping) else "none (not a mapping)"
            raise GateError(f"gate metric {metric!r}: no key {key!r} under {here} of {variant}/{window}; keys: {keys}")
        node = node[key]
    if node is None:
        return None
    if isinstance(node, bool) or not isinstance(node, int | float):
        raise GateError(f"gate metric {metric!r} of {variant}/{window} is not a number: {node!r}")
    return float(node)


def evaluate_gate(variants: Mapping[str, Mapping], gate: Gate) -> dict:
    """One gate's result: variant, window, metric, value, threshold, passed (+ comparison, ratio_to, message)."""
    value = _lookup(variants, gate.variant, gate.window, gate.metric, gate.truth)
    if gate.ratio_to is not None and value is not None:
        other = _lookup(variants, gate.ratio_to, gate.window, gate.metric, gate.truth)
        value = None if other is None or other == 0.0 else value / other
    available = value is not None and math.isfinite(value)
    passed = available and passes(value, gate.threshold, gate.comparison)
    result = {
        "variant": gate.variant,
        "window": gate.window,
        "metric": gate.metric,
        "value": value if available else None,
        "threshold": gate.threshold,
        "passed": bool(passed),
        "comparison": gate.comparison,
        "truth": gate.truth,
    }
    if gate.ratio_to is not None:
        result["ratio_to"] = gate.ratio_to
    result["message"] = format_gate(result)
    return result


def check_gates(variants: Mapping[str, Mapping], gates: Iterable[Gate]) -> list[dict]:
    """Results of every gate, in order (``variants`` as in metrics.json: name -> {"windows": ...})."""
    return [evaluate_gate(variants, g) for g in gates]


def passes(value: float, threshold: float, comparison: str) -> bool:
    """A gate's verdict on a value: ``comparison`` "max" passes at or under the threshold, "min" at or over."""
    return value <= threshold if comparison == "max" else value >= threshold


def gate_label(result: Mapping) -> str:
    """``ekf/gps_outage rmse_m.x``: what a gate result measures (ratio, truth and statistic included)."""
    quantity = result["metric"] + (f" / {result['ratio_to']}" if result.get("ratio_to") else "")
    if result.get("truth", "true") != "true":
        quantity += f" [{result['truth']} truth]"
    if result.get("stat"):
        quantity = f"{result['stat']}({quantity})"
    return f"{result['variant']}/{result['window']} {quantity}"


def format_gate(result: Mapping) -> str:
    """``PASS ekf/gps_outage rmse_m.x = 3.1 <= 3.6`` or ``FAIL ... = 4.2, needs <= 3.6``."""
    op = "<=" if result.get("comparison", "max") == "max" else ">="
    value = "n/a (not available)" if result["value"] is None else f"{result['value']:.4g}"
    where = f"{gate_label(result)} = {value}"
    if result["passed"]:
        return f"PASS {where} {op} {result['threshold']:.4g}"
    return f"FAIL {where}, needs {op} {result['threshold']:.4g}"
