"""How much a gate on a few seeds depends on which seeds: the share of seed subsets failing it."""

from __future__ import annotations

import json

import pytest

from measurements.config import ConfigError
from scenarios.campaign import seed_luck
from scenarios.campaign.seed_luck import main, subset_failure_share


def test_share_of_subsets_whose_median_fails() -> None:
    per_seed = {1: 1.0, 2: 2.0, 3: 3.0, 4: 10.0}  # 3-seed medians: 2, 2, 3, 3
    assert subset_failure_share(per_seed, 2.5, "max", 3) == 0.5
    assert subset_failure_share(per_seed, 2.0, "min", 3) == 0.0  # a ratio gate: at or over passes
    assert subset_failure_share(per_seed, 2.0, "max", 3, stat="max") == 1.0
    assert subset_failure_share(per_seed, 0.5, "max", 1) == 1.0
    with pytest.raises(ConfigError, match="--k"):
        subset_failure_share(per_seed, 1.0, "max", 5)


def test_many_seeds_are_sampled_reproducibly(monkeypatch) -> None:
    monkeypatch.setattr(seed_luck, "MAX_SUBSETS", 50)
    per_seed = {s: float(s) for s in range(1, 21)}  # C(20, 3) = 1140 subsets: a sample of 50
    share = subset_failure_share(per_seed, 10.0, "max", 3)
    assert 0.2 < share < 0.8 and share == subset_failure_share(per_seed, 10.0, "max", 3)


def _campaign(tmp_path) -> str:
    gate = {
        "setting": "base",
        "variant": "ekf",
        "window": "gps_outage",
        "metric": "rmse_m.x",
        "truth": "true",
        "threshold": 2.5,
        "comparison": "max",
        "stat": "median",
        "per_seed": {"1": 1.0, "2": 2.0, "3": 3.0, "4": 10.0},
        "message": "[base] PASS ekf/gps_outage median(rmse_m.x) = 2.5 <= 2.5",
    }
    (tmp_path / "campaign.json").write_text(json.dumps({"gates": [gate]}))
    return str(tmp_path)


def test_cli_prints_a_row_per_gate(tmp_path, capsys) -> None:
    assert main([_campaign(tmp_path), "--seeds", "1,3,4"]) == 0
    out = capsys.readouterr().out
    assert "`ekf/gps_outage median(rmse_m.x)`" in out and "| 3 |" in out and "| 50 % |" in out


@pytest.mark.parametrize(
    ("args", "message"),
    [(["--seeds", "1,3,9"], "seed 9 is not in the campaign"), (["--seeds", "1,3"], "--k is 3")],
)
def test_cli_refuses_bad_seeds(tmp_path, capsys, args, message) -> None:
    assert main([_campaign(tmp_path), *args]) == 2
    assert message in capsys.readouterr().err


def test_cli_refuses_a_folder_without_a_campaign(tmp_path, capsys) -> None:
    assert main([str(tmp_path)]) == 2
    assert "not a readable campaign.json" in capsys.readouterr().err
