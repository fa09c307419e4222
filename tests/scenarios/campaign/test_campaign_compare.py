"""Two settings compared seed by seed: paired ratios, the signed-rank test, verdicts and exit codes."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.stats import wilcoxon

from scenarios.campaign.compare import MIN_PAIRS, Paired, main, paired_gates

SEEDS = range(1, 11)
# ten seeds whose values spread over a factor of ten, as ci_low_altitude's z does (0.05-0.53 m)
SPREAD = {s: 0.05 * 1.3 ** (s - 1) for s in SEEDS}


def _gate(setting: str, per_seed: dict, metric: str = "rmse_m.z", comparison: str = "max", **extra) -> dict:
    return {
        "setting": setting,
        "variant": "ekf",
        "window": "gps_outage",
        "metric": metric,
        "truth": "true",
        "stat": "median",
        "threshold": 1.0,
        "comparison": comparison,
        "per_seed": {str(s): v for s, v in per_seed.items()},
        **extra,
    }


def _write(folder, settings: list[str], gates: list[dict], scenario: str = "ci_low_altitude") -> str:
    folder.mkdir(parents=True, exist_ok=True)
    doc = {"scenario": scenario, "settings": [{"id": s, "overrides": {}} for s in settings], "gates": gates}
    (folder / "campaign.json").write_text(json.dumps(doc))
    return str(folder)


def test_a_small_consistent_change_is_found_under_a_large_spread() -> None:
    # 5 % worse on every seed: far inside the seed-to-seed spread, which hides it from a median gate
    p = Paired("g", "max", tuple(SEEDS), tuple(SPREAD.values()), tuple(1.05 * v for v in SPREAD.values()))
    assert p.worse_seeds == 10 and p.p_value < 0.01 and p.verdict(0.05) == "worse"
    assert np.allclose(np.median(p.ratios), 1.05)
    # the same pairs swapped: better; for a ">=" gate (a ratio to a baseline) larger is better
    assert Paired("g", "max", p.seeds, p.other, p.base).verdict(0.05) == "better"
    assert Paired("g", "min", p.seeds, p.base, p.other).verdict(0.05) == "better"


def test_a_reshuffle_of_lucky_seeds_is_no_difference() -> None:
    rng = np.random.default_rng(3)
    ratios = np.exp(rng.normal(0.0, 0.4, size=10))  # no change on average, each seed moved a lot
    p = Paired("g", "max", tuple(SEEDS), tuple(SPREAD.values()), tuple(np.array(list(SPREAD.values())) * ratios))
    assert p.p_value == pytest.approx(wilcoxon(np.log(ratios)).pvalue)
    assert p.verdict(0.05) == "no detectable difference"
    same = Paired("g", "max", tuple(SEEDS), tuple(SPREAD.values()), tuple(SPREAD.values()))
    assert same.p_value == 1.0 and same.verdict(0.05) == "no detectable difference" and same.worse_seeds == 0


def test_gates_pair_by_label_and_common_seeds() -> None:
    base = {"gates": [_gate("base", {1: 1.0, 2: 2.0, 3: None}), _gate("base", {1: 1.0}, metric="rmse_m.x")]}
    other = {"gates": [_gate("b", {2: 4.0, 1: 3.0, 3: 1.0, 4: 1.0}), _gate("base", {1: 9.0}, metric="rmse_m.x")]}
    (z,) = paired_gates(base, "base", other, "b")  # x is not a gate of setting "b"
    assert z.seeds == (1, 2) and z.base == (1.0, 2.0) and z.other == (3.0, 4.0)  # seed 3 failed in base


def test_a_bands_two_gates_pair_with_their_own_direction() -> None:
    base = {"gates": [_gate("base", {1: 1.0}, metric="nees_pos_mean"),
                      _gate("base", {1: 1.0}, metric="nees_pos_mean", comparison="min")]}  # fmt: skip
    other = {"gates": [_gate("b", {1: 5.0}, metric="nees_pos_mean"),
                       _gate("b", {1: 7.0}, metric="nees_pos_mean", comparison="min")]}  # fmt: skip
    upper, lower = paired_gates(base, "base", other, "b")
    assert (upper.comparison, upper.other) == ("max", (5.0,)) and (lower.comparison, lower.other) == ("min", (7.0,))


def test_cli_judges_two_settings_of_one_campaign(tmp_path, capsys) -> None:
    worse = {s: 1.2 * v for s, v in SPREAD.items()}
    gates = [_gate("base", SPREAD), _gate("b", worse)]
    folder = _write(tmp_path / "c", ["base", "b"], gates)
    assert main([folder, "--base-setting", "base", "--setting", "b"]) == 1
    out = capsys.readouterr().out
    assert "`ekf/gps_outage median(rmse_m.z)` | 10 |" in out and "| 1.200 | 10 of 10 |" in out and "| worse |" in out
    assert "1 of 1 gates differ at p < 0.05 (1 worse); with no change at all about 0.05 would by luck" in out
    assert main([folder, "--base-setting", "b", "--setting", "base"]) == 0
    assert "| better |" in capsys.readouterr().out


def test_cli_compares_two_campaign_folders(tmp_path, capsys) -> None:
    base = _write(tmp_path / "a", ["base"], [_gate("base", SPREAD)])
    other = _write(tmp_path / "b", ["x=1"], [_gate("x=1", {s: v for s, v in SPREAD.items() if s < MIN_PAIRS})])
    assert main([base, other]) == 0
    assert f"too few common seeds (at least {MIN_PAIRS})" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["{c}"], "--base-setting: {c} has 2 settings; name one of base, b"),
        (["{c}", "--base-setting", "nope", "--setting", "b"], "--base-setting: 'nope' is not a setting of {c}"),
        (["{c}", "--base-setting", "b", "--setting", "b"], "compares 'b' with itself"),
        (["{c}", "{o}", "--base-setting", "b"], "scenario 'ci_outage', BASE's is 'ci_low_altitude'"),
        (["{c}", "--alpha", "1.5"], "--alpha: 1.5 is not between 0 and 1"),
        (["{c}/missing"], "not a readable campaign.json"),
    ],
)
def test_cli_refuses_bad_usage_in_one_line(tmp_path, capsys, args, message) -> None:
    c = _write(tmp_path / "c", ["base", "b"], [_gate("base", SPREAD), _gate("b", SPREAD)])
    o = _write(tmp_path / "o", ["base"], [_gate("base", SPREAD)], scenario="ci_outage")
    assert main([a.format(c=c, o=o) for a in args]) == 2
    err = capsys.readouterr().err
    assert message.format(c=c) in err and err.count("\n") == 1


def _draws(rng: np.random.Generator, k: int) -> np.ndarray:
    """(10, k): k draws of each seed's value that scatter a factor of about 1.5 around SPREAD (a VO redraw)."""
    return np.array(list(SPREAD.values()))[:, None] * np.exp(rng.normal(0.0, 0.4, size=(10, k)))


def test_redraws_tell_a_lucky_base_draw_from_a_regression() -> None:
    draws = _draws(np.random.default_rng(4), 5)
    low = np.argsort(draws, axis=1)
    lucky = draws[np.arange(10), low[:, 0]]  # the base drew the lowest of five on every seed
    rest = np.take_along_axis(draws, low[:, 1:], axis=1)  # the other four, in no particular order but rank
    rest = np.array([np.random.default_rng(s).permutation(r) for s, r in enumerate(rest)])
    redraws, noop = tuple(map(tuple, rest[:, :3])), tuple(rest[:, 3])
    alone = Paired("g", "max", tuple(SEEDS), tuple(lucky), noop)
    assert alone.verdict(0.05) == "worse" and alone.p_value < 0.01  # one draw: a no-op looks like a regression
    with_redraws = Paired("g", "max", tuple(SEEDS), tuple(lucky), noop, redraws)
    assert with_redraws.redrawn and with_redraws.verdict(0.05) == "no detectable difference"
    assert np.allclose(with_redraws.base_median, np.median(np.column_stack([lucky, rest[:, :3]]), axis=1))
    assert all(s >= 1.0 for s in with_redraws.spread)
    above = tuple(1.5 * draws.max(axis=1))
    worse = Paired("g", "max", tuple(SEEDS), tuple(lucky), above, redraws)
    assert worse.verdict(0.05) == "worse" and worse.p_value < 1e-4  # above every draw on every seed
    assert Paired("g", "min", tuple(SEEDS), tuple(lucky), above, redraws).verdict(0.05) == "better"


def test_redraw_rank_test_is_uniform_under_no_change() -> None:
    """A no-op (one more draw of the same distribution) is called at the test's level or below (exact ranks)."""
    rng = np.random.default_rng(11)
    called = 0
    for _ in range(400):
        d = _draws(rng, 5)
        p = Paired("g", "max", tuple(SEEDS), tuple(d[:, 0]), tuple(d[:, 4]), tuple(map(tuple, d[:, 1:4])))
        called += p.verdict(0.05) != "no detectable difference"
    assert 0.02 < called / 400 < 0.08


def test_gates_pair_with_the_redraws_of_the_base() -> None:
    base = {"gates": [_gate("base", {1: 1.0, 2: 2.0, 3: 3.0})]}
    other = {"gates": [_gate("b", {1: 3.0, 2: 4.0, 3: 1.0})]}
    redraw = {"gates": [_gate("vo.redraw=1", {1: 2.0, 3: 5.0}), _gate("vo.redraw=2", {1: 4.0, 2: 1.0})]}
    (z,) = paired_gates(base, "base", other, "b", [(redraw, "vo.redraw=1"), (redraw, "vo.redraw=2")])
    assert z.seeds == (1, 2, 3) and z.base == (1.0, 2.0, 3.0) and z.redraws == ((2.0, 4.0), (1.0,), (5.0,))
    assert np.allclose(z.base_median, [2.0, 1.5, 4.0])


def test_cli_takes_redraws_and_shows_their_spread(tmp_path, capsys) -> None:
    base = _write(tmp_path / "a", ["base"], [_gate("base", SPREAD)])
    redraws = _write(tmp_path / "r", ["vo.redraw=1", "vo.redraw=2"],
                     [_gate("vo.redraw=1", {s: 1.2 * v for s, v in SPREAD.items()}),
                      _gate("vo.redraw=2", {s: 1.4 * v for s, v in SPREAD.items()})])  # fmt: skip
    other = _write(tmp_path / "b", ["x=1"], [_gate("x=1", {s: 1.25 * v for s, v in SPREAD.items()})])
    assert main([base, other]) == 1  # against the one draw: 25 % worse on every seed
    capsys.readouterr()
    assert main([base, other, "--redraws", redraws]) == 0  # inside the draws on every seed
    out = capsys.readouterr().out
    assert "and 2 redraws" in out and "p (rank among the draws)" in out and "| 1.40 |" in out
    wrong = _write(tmp_path / "w", ["base"], [_gate("base", SPREAD)], scenario="ci_outage")
    assert main([base, other, "--redraws", wrong]) == 2
    assert "--redraws" in capsys.readouterr().err
