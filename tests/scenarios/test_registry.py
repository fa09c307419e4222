"""The scenario registry and the top level of a scenario file belong to scenarios/ (scenarios.registry);
sim_world.spec is strict on the world's sections alone."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from measurements.config import ConfigError
from scenarios.registry import RUNNER_KEYS, load_world, world_sections
from sim_world.spec import SIM_KEYS, load_sim_spec

TINY = {"name": "tiny", "mission": {"preset": "ci_low_altitude"}}
EVERY_KEY = (
    "description, estimator, gates, images, mission, name, physics_rate_hz, seed, sensors, timeline, variants, "
    "vo, world"
)  # the message of the check when sim_world.spec held it (before issue 12)


def test_a_top_level_typo_names_every_allowed_key() -> None:
    assert not set(SIM_KEYS) & set(RUNNER_KEYS)
    with pytest.raises(ConfigError, match=f"^colour: unknown key; allowed keys: {EVERY_KEY}$"):
        world_sections({**TINY, "colour": "red"})
    with pytest.raises(ConfigError, match=r"^<root>: a scenario file must be a mapping$"):
        world_sections([1, 2])


def test_the_world_gets_its_own_sections_and_rejects_the_runners() -> None:
    data = {**TINY, "variants": ["ekf"], "gates": [], "estimator": {}, "vo": {}}
    assert world_sections(data) == TINY
    with pytest.raises(ConfigError, match=r"^variants: unknown key; allowed keys: description, images, mission, "):
        load_sim_spec(data)
    assert load_sim_spec(world_sections(data)).resolved == load_sim_spec(TINY).resolved


def test_load_world_checks_the_top_level_and_leaves_the_runner_sections_alone(tmp_path) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text("name: mine\nmission: {preset: ci_low_altitude}\nvariants: [bogus]\ngates: 7\n")
    assert load_world(str(path), seed=5).seed == 5  # the export needs no estimator: not validated here
    path.write_text("name: mine\nmission: {preset: ci_low_altitude}\nvarients: [ekf]\n")
    with pytest.raises(ConfigError, match=r"^varients: unknown key"):
        load_world(str(path))


def test_the_old_export_command_says_where_it_went() -> None:
    root = Path(__file__).resolve().parents[2]
    p = subprocess.run(
        [sys.executable, "-m", "sim_world.export", "ci_outage"], cwd=root, capture_output=True, text=True
    )
    assert p.returncode == 2 and "use python -m scenarios.export" in p.stderr and not p.stdout
