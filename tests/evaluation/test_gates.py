"""Gates: pass/fail in both directions, ratio gates, messages, unknown names, YAML loading."""

from __future__ import annotations

import pytest

from evaluation.gates import Gate, GateError, check_gates, format_gate, load_gates
from measurements.config import ConfigError

VARIANTS = {
    "ekf": {"windows": {"gps_outage": {"rmse_m": {"x": 3.1, "y": 2.0, "z": 0.5}, "rmse_horizontal_m": 4.0}}},
    "ekf_no_vo": {"windows": {"gps_outage": {"rmse_m": {"x": 50.0, "y": 9.0, "z": 0.6}, "rmse_horizontal_m": 60.0}}},
    "vo_only": {"windows": {"gps_outage": {"rmse_m": {"x": 1.0, "y": 1.0, "z": 1.0}, "nees_pos_mean": None}}},
}


def test_max_gate_pass_and_fail() -> None:
    ok, bad = check_gates(
        VARIANTS, [Gate("ekf", "gps_outage", "rmse_m.x", 3.6), Gate("ekf", "gps_outage", "rmse_m.x", 3.0)]
    )
    assert {k: ok[k] for k in ("variant", "window", "metric", "value", "threshold", "passed")} == {
        "variant": "ekf",
        "window": "gps_outage",
        "metric": "rmse_m.x",
        "value": 3.1,
        "threshold": 3.6,
        "passed": True,
    }
    assert not bad["passed"]
    assert bad["message"] == "FAIL ekf/gps_outage rmse_m.x = 3.1, needs <= 3"
    assert ok["message"] == "PASS ekf/gps_outage rmse_m.x = 3.1 <= 3.6"


def test_ratio_gate_min() -> None:
    g = Gate("ekf_no_vo", "gps_outage", "rmse_horizontal_m", 5.0, comparison="min", ratio_to="ekf")
    (r,) = check_gates(VARIANTS, [g])
    assert r["value"] == pytest.approx(15.0) and r["passed"] and r["ratio_to"] == "ekf"
    assert "rmse_horizontal_m / ekf = 15 >= 5" in r["message"]
    (r,) = check_gates(VARIANTS, [Gate("ekf_no_vo", "gps_outage", "rmse_m.z", 5.0, "min", "ekf")])
    assert not r["passed"] and "needs >= 5" in r["message"]


def test_missing_value_fails_with_not_available() -> None:
    (r,) = check_gates(VARIANTS, [Gate("vo_only", "gps_outage", "nees_pos_mean", 5.0)])
    assert r["value"] is None and not r["passed"] and "not available" in format_gate(r)


@pytest.mark.parametrize(
    ("gate", "match"),
    [
        (Gate("ekf_ideal_vo", "gps_outage", "rmse_m.x", 1.0), "variant 'ekf_ideal_vo'.*variants: ekf, ekf_no_vo"),
        (Gate("ekf", "gps_outage_2", "rmse_m.x", 1.0), "window 'gps_outage_2'.*windows: gps_outage"),
        (Gate("ekf", "gps_outage", "rmse_m.w", 1.0), "no key 'w' under rmse_m.*keys: x, y, z"),
        (Gate("ekf", "gps_outage", "rmse_m", 1.0), "not a number"),
    ],
)
def test_unknown_names_are_clear_errors(gate: Gate, match: str) -> None:
    with pytest.raises(GateError, match=match):
        check_gates(VARIANTS, [gate])


def test_load_gates_from_yaml_dicts() -> None:
    gates = load_gates(
        [
            {"variant": "ekf", "window": "gps_outage", "metric": "rmse_m.x", "threshold": 3.6},
            {"variant": "ekf_no_vo", "window": "full", "metric": "ate_rmse_m", "threshold": 5}
            | {"comparison": "min", "ratio_to": "ekf"},
        ]
    )
    assert gates[1] == Gate("ekf_no_vo", "full", "ate_rmse_m", 5.0, "min", "ekf")
    with pytest.raises(ConfigError, match=r"gates\[0\].comparison: 'less'"):
        load_gates([{"variant": "ekf", "window": "full", "metric": "x", "threshold": 1, "comparison": "less"}])
    with pytest.raises(ConfigError, match=r"gates\[0\].thresh: unknown key"):
        load_gates([{"variant": "ekf", "window": "full", "metric": "x", "thresh": 1}])
    with pytest.raises(ConfigError, match="expected a list"):
        load_gates({"variant": "ekf"})


def _numbers(node, prefix: str = "") -> set[str]:
    if isinstance(node, dict):
        return set().union(*(_numbers(v, f"{prefix}{k}.") for k, v in node.items())) if node else set()
    return {prefix[:-1]} if node is None or (isinstance(node, int | float) and not isinstance(node, bool)) else set()


def test_window_numbers_are_the_numbers_of_a_scored_window(scored) -> None:
    """The list gates are checked against at load (WINDOW_NUMBERS) is what window_metrics gives."""
    from evaluation.gates import is_window_number
    from evaluation.metrics import UPDATE_NUMBERS, WINDOW_NUMBERS

    window = scored.doc["variants"]["ekf"]["windows"]["full"]
    numbers = _numbers({k: v for k, v in window.items() if k not in ("updates", "truth")})  # truth: a gate key
    assert numbers == set(WINDOW_NUMBERS)
    for sensor, stats in window["updates"].items():
        assert {k for k, v in stats.items() if not isinstance(v, dict)} == set(UPDATE_NUMBERS)
        assert all(is_window_number(f"updates.{sensor}.{k}") for k in UPDATE_NUMBERS)
    assert is_window_number("updates.gps.rejected.chi2") and not is_window_number("updates.gps")


@pytest.mark.parametrize(
    ("gate", "message"),
    [
        ({"metric": "rmse_m.w"}, r"gates\[0\]\.metric: 'rmse_m\.w' is not a number of a window"),
        ({"metric": "rpe_segments"}, r"is not a number of a window"),
        ({"ratio_to": "ekf"}, r"gates\[0\]\.ratio_to: 'ekf' is the gate's own variant"),
    ],
)
def test_gates_on_what_cannot_be_read_are_refused_at_load(gate: dict, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        load_gates([{"variant": "ekf", "window": "full", "metric": "rmse_m.x", "threshold": 1.0, **gate}])


def test_gate_names_its_truth() -> None:
    paper = {"rmse_m": {"x": 1.2, "y": 1.0, "z": 0.3}}
    variants = {
        "ekf": {"windows": {"gps_outage": {"rmse_m": {"x": 3.1, "y": 2.0, "z": 0.5}, "truth": {"paper": paper}}}}
    }
    true_gate, paper_gate = (
        Gate("ekf", "gps_outage", "rmse_m.x", 2.0),
        Gate("ekf", "gps_outage", "rmse_m.x", 2.0, truth="paper"),
    )
    r_true, r_paper = check_gates(variants, [true_gate, paper_gate])
    assert (r_true["value"], r_true["passed"], r_true["truth"]) == (3.1, False, "true")
    assert (r_paper["value"], r_paper["passed"], r_paper["truth"]) == (1.2, True, "paper")
    assert r_paper["message"] == "PASS ekf/gps_outage rmse_m.x [paper truth] = 1.2 <= 2"
    with pytest.raises(GateError, match="not scored against it"):
        check_gates({"ekf": {"windows": {"gps_outage": {"rmse_m": {"x": 1.0}}}}}, [paper_gate])


def test_gate_truth_and_stat_are_validated_at_load() -> None:
    base = {"variant": "ekf", "window": "full", "metric": "rmse_m.x", "threshold": 1.0}
    (g,) = load_gates([{**base, "truth": True}])  # YAML's `truth: true` is a boolean
    assert g.truth == "true" and g.stat == "median"
    assert load_gates([{**base, "truth": "paper", "stat": "p90"}])[0].stat == "p90"
    with pytest.raises(ConfigError, match=r"gates\[0\].truth: 'gps' is not allowed; allowed values: true, paper"):
        load_gates([{**base, "truth": "gps"}])
    with pytest.raises(ConfigError, match=r"gates\[0\].stat: 'p99.9' is not allowed"):
        load_gates([{**base, "stat": "p99.9"}])
