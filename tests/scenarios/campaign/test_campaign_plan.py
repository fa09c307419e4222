"""A campaign's plan: seeds, sweeps by dotted key, the grid, and validation before anything runs."""

from __future__ import annotations

import dataclasses

import pytest

from measurements.config import ConfigError
from scenarios.campaign.plan import make_plan, parse_seeds, parse_sweep, set_dotted, settings_grid
from scenarios.software import software_versions


@pytest.mark.parametrize(
    ("text", "seeds"),
    [("3", (1, 2, 3)), ("3,7,11", (3, 7, 11)), ("1-4", (1, 2, 3, 4)), ("5-6, 1,6", (1, 5, 6)), ("0-0", (0,))],
)
def test_parse_seeds(text: str, seeds: tuple[int, ...]) -> None:
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize("text", ["0", "a", "3-1", "1,,2", "-2"])
def test_bad_seeds_are_usage_errors(text: str) -> None:
    with pytest.raises(ConfigError, match="--seeds"):
        parse_seeds(text)


def test_sweep_values_are_yaml_and_the_grid_is_their_product() -> None:
    assert parse_sweep("vo.reprojection_weight=0.9,0.99") == ("vo.reprojection_weight", [0.9, 0.99])
    assert parse_sweep("estimator.baro.bias_state=true,false")[1] == [True, False]
    assert parse_sweep("estimator.vo.scale_random_walk_per_sqrt_s=3e-5,1e-4")[1] == [3e-5, 1e-4]  # YAML 1.1: strings
    grid = settings_grid([parse_sweep("a.b=1,2"), parse_sweep("c=x,y,z")])
    assert len(grid) == 6 and grid[0].id == "a.b=1,c=_x_" and grid[-1].overrides == (("a.b", 2), ("c", "z"))
    assert settings_grid([])[0].id == "base"
    for bad in ("novalue", "=1", "seed=1,2", "name=a"):
        with pytest.raises(ConfigError, match="--sweep"):
            parse_sweep(bad)
    with pytest.raises(ConfigError, match="swept twice"):
        settings_grid([parse_sweep("a=1"), parse_sweep("a=2")])


def test_set_dotted_into_mappings_and_lists_without_touching_the_original() -> None:
    data = {"timeline": [{"type": "gps_outage", "t0_s": 50.0}], "vo": {"w": 1}}
    out = set_dotted(set_dotted(data, "timeline.0.t0_s", 40.0), "estimator.baro.bias_state", True)
    assert out["timeline"][0]["t0_s"] == 40.0 and out["estimator"] == {"baro": {"bias_state": True}}
    assert data["timeline"][0]["t0_s"] == 50.0 and "estimator" not in data
    with pytest.raises(ConfigError, match="no item '3'"):
        set_dotted(data, "timeline.3.t0_s", 1.0)


def test_plan_validates_every_setting_and_shares_clean_renders(tmp_path) -> None:
    plan = make_plan("ci_outage", (1, 2), [parse_sweep("vo.reprojection_weight=0.5,0.9")], None, tmp_path, tmp_path)
    assert [j.seed for j in plan.jobs] == [1, 2, 1, 2] and len({j.key for j in plan.jobs}) == 4
    job = plan.jobs[0]
    regated = dataclasses.replace(job, data={**job.data, "gates": []})
    assert regated.key == job.key  # new gates re-judge a finished run, they do not run it again
    assert dataclasses.replace(job, data={**job.data, "seed": 99}).key != job.key
    assert dict(job.versions) == software_versions()  # another MuJoCo flies another flight: run it again
    assert dataclasses.replace(job, versions=(("mujoco", "0.0.1"),)).key != job.key
    assert all(j.data["images"] == "cache" for j in plan.jobs)  # seeds differ in noise only: render once
    assert [j.scenario().vo.reprojection_weight for j in plan.jobs] == [0.5, 0.5, 0.9, 0.9]
    assert plan.jobs[0].run_dir == (tmp_path / "runs" / "vo.reprojection_weight=0.5" / "seed_1").absolute()
    with pytest.raises(ConfigError, match=r"setting vo.no_such_key=1: vo.no_such_key: unknown key"):
        make_plan("ci_outage", (1,), [parse_sweep("vo.no_such_key=1")], None, tmp_path, tmp_path)
    with pytest.raises(ConfigError, match="--variants"):
        make_plan("ci_outage", (1,), [], ("ekf", "bogus"), tmp_path, tmp_path)


def test_a_long_setting_gets_an_id_that_names_a_file(tmp_path) -> None:
    """Six sweeps of long keys make a name past a file name's 255 bytes once "nees_" and a temp suffix are added:
    the id keeps its head and a hash of the whole, the same for the same setting and distinct from its neighbour's."""
    sweeps = [
        "vo.long_range_right_row_noise=disparity",
        "vo.long_range_stereo_sigma_d_px=0.08",
        "vo.long_range_subpixel=bspline",
        "vo.long_range_min_height_m=30",
        "estimator.vo.scale_random_walk_per_sqrt_s_per_m=0.00001,0.00002",
        "estimator.vo.scale_random_walk_from_height_m=30",
    ]
    a, b = settings_grid([parse_sweep(x) for x in sweeps])
    assert a.id != b.id and a.id == settings_grid([parse_sweep(x) for x in sweeps])[0].id
    assert len(a.id) <= 150 and a.id.startswith("vo.long_range_right_row_noise=_disparity_,")
    (tmp_path / f".nees_{a.id}.png.abcdefgh.tmp").write_bytes(b"")  # as the plot's atomic write names it
    short = settings_grid([parse_sweep("vo.long_range_min_height_m=30")])[0]
    assert short.id == "vo.long_range_min_height_m=30"  # a short id is as before
