"""A campaign's plan: the seeds, the grid of sweep settings, and one job per (setting, seed).

A setting is a set of overrides of scenario keys by dotted path (``vo.reprojection_weight``,
``estimator.baro.bias_state``, ``timeline.0.t0_s``); the grid is the product of every ``--sweep``. Each
job's scenario is validated here, by the scenario loader, so that a bad key or value is a usage error
before anything runs.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from measurements.config import ConfigError
from measurements.variants import NAMES
from scenarios.registry import find_scenario, read_scenario_file
from scenarios.software import software_versions
from scenarios.spec import Scenario, scenario_from_dict

BASE_SETTING = "base"
MAX_ID_CHARS = 150  # a setting's id names its run folder and its NEES plot ("nees_<id>.png", written via a temp name)
_NOT_SWEPT = ("name", "seed")  # the name keeps runs of one scenario together; seeds come from --seeds


@dataclass(frozen=True)
class Setting:
    overrides: tuple[tuple[str, Any], ...] = ()

    @property
    def id(self) -> str:
        """Folder-safe name: ``base``, or ``key=value`` pairs joined by ``,``; past ``MAX_ID_CHARS`` its head and
        a hash of the whole, so that the folders and plots named after it stay within a file name's 255 bytes."""
        if not self.overrides:
            return BASE_SETTING
        text = ",".join(f"{k}={json.dumps(v, separators=(',', ':'))}" for k, v in self.overrides)
        name = re.sub(r"[^A-Za-z0-9._,=+-]", "_", text)
        if len(name) <= MAX_ID_CHARS:
            return name
        return f"{name[: MAX_ID_CHARS - 13]}+{hashlib.blake2b(text.encode(), digest_size=6).hexdigest()}"


@dataclass(frozen=True)
class Job:
    """One run: a scenario (the file's data with the setting applied) at one seed, into ``run_dir``."""

    setting: Setting
    seed: int
    data: dict[str, Any]
    source: str
    variants: tuple[str, ...] | None
    run_dir: Path
    cache_root: Path
    cwd: str
    versions: tuple[tuple[str, str], ...] = ()  # the driver's software_versions(): a Ray node must match them

    @property
    def key(self) -> str:
        """What makes the run: a finished run folder with another key is run again. The libraries' versions are
        part of it (another MuJoCo flies another flight). Gates are not (they judge a run, they do not make it: a
        campaign resumed with new gates re-judges its medians without running again); nor are the presets and the
        code, so after a change of either, start a new campaign folder."""
        data = {k: v for k, v in self.data.items() if k != "gates"}
        blob = json.dumps([data, self.seed, self.variants, self.versions], sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    def scenario(self) -> Scenario:
        return scenario_from_dict(self.data, seed=self.seed, source=self.source)


@dataclass(frozen=True)
class Plan:
    name: str
    seeds: tuple[int, ...]
    settings: tuple[Setting, ...]
    variants: tuple[str, ...]
    jobs: tuple[Job, ...]
    scenarios: dict[str, Scenario]  # per setting id, at the first seed (gates, windows, variants)


def parse_seeds(text: str) -> tuple[int, ...]:
    """``10`` (seeds 1..10), ``3,7,11``, ``1-20``, or a mix (``1-3,7``); sorted, without repeats."""
    text = text.strip()
    if re.fullmatch(r"\d+", text):
        n = int(text)
        if n < 1:
            raise ConfigError("--seeds: a count must be at least 1")
        return tuple(range(1, n + 1))
    seeds: set[int] = set()
    for part in text.split(","):
        m = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if not m or (m.group(2) and int(m.group(2)) < int(m.group(1))):
            raise ConfigError(f"--seeds: {part.strip()!r} is not a seed or a range lo-hi (e.g. 10, 3,7,11, 1-20)")
        lo = int(m.group(1))
        seeds.update(range(lo, int(m.group(2) or lo) + 1))
    return tuple(sorted(seeds))


def parse_sweep(text: str) -> tuple[str, list[Any]]:
    """``KEY=V1,V2,...`` -> (dotted key, YAML-parsed values)."""
    key, sep, values = text.partition("=")
    key = key.strip()
    if not sep or not key or not values.strip():
        raise ConfigError(f"--sweep: {text!r} is not KEY=V1,V2,... (e.g. vo.reprojection_weight=0.9,0.99)")
    if key.split(".")[0] in _NOT_SWEPT:
        raise ConfigError(f"--sweep: {key!r} cannot be swept (use --seeds for seeds)")
    try:
        parsed = [_number_or(yaml.safe_load(v)) for v in values.split(",")]
    except yaml.YAMLError as e:
        raise ConfigError(f"--sweep {key}: a value is not YAML: {e}") from None
    return key, parsed


def _number_or(value: Any) -> Any:
    """YAML 1.1 reads ``3e-5`` (no dot) as a string; on a command line it means the number."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


def set_dotted(data: dict[str, Any], key: str, value: Any) -> dict[str, Any]:
    """A deep copy of ``data`` with ``key`` (dots between mapping keys or list indices) set to ``value``."""
    out = copy.deepcopy(data)
    node: Any = out
    parts = key.split(".")
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ConfigError(f"--sweep {key}: {'.'.join(parts[:i]) or key} has no item {part!r}")
            idx: Any = int(part)
        elif isinstance(node, dict):
            idx = part
            if not last and not isinstance(node.get(part), dict | list):
                node[part] = {}
        else:
            raise ConfigError(f"--sweep {key}: {'.'.join(parts[:i])} is not a mapping or a list")
        if last:
            node[idx] = value
        else:
            node = node[idx]
    return out


def settings_grid(sweeps: list[tuple[str, list[Any]]]) -> tuple[Setting, ...]:
    """Every combination of the sweeps' values (one ``base`` setting when there is no sweep)."""
    keys = [k for k, _ in sweeps]
    if len(set(keys)) != len(keys):
        raise ConfigError("--sweep: a key is swept twice; give its values in one --sweep")
    return tuple(Setting(tuple(zip(keys, combo, strict=True))) for combo in itertools.product(*(v for _, v in sweeps)))


def make_plan(
    name_or_file: str,
    seeds: tuple[int, ...],
    sweeps: list[tuple[str, list[Any]]],
    variants: tuple[str, ...] | None,
    out_dir: Path,
    cache_root: Path,
) -> Plan:
    """Validate every setting's scenario and lay out the jobs (setting-major, seeds ascending)."""
    path = find_scenario(name_or_file)
    base = read_scenario_file(path)
    if variants is not None:
        bad = [v for v in variants if v not in NAMES]
        if bad or not variants:
            raise ConfigError(f"--variants: {bad or variants!r} not allowed; allowed: {', '.join(NAMES)}")
    settings = settings_grid(sweeps)
    versions = tuple(sorted(software_versions().items()))
    cache = Path(cache_root).absolute()
    jobs, scenarios = [], {}
    for setting in settings:
        data = base
        for key, value in setting.overrides:
            data = set_dotted(data, key, value)
        try:
            scenario = scenario_from_dict(data, seed=seeds[0], source=str(path))
        except ConfigError as e:
            raise ConfigError(f"setting {setting.id}: {e}") from None
        if scenario.sim.camera.blur_exposure_s == 0.0:  # seeds share the clean renders (noise added on reading)
            data = {**data, "images": "cache"}
        scenarios[setting.id] = scenario
        for seed in seeds:
            run_dir = (Path(out_dir) / "runs" / setting.id / f"seed_{seed}").absolute()
            jobs.append(Job(setting, seed, data, str(path), variants, run_dir, cache, os.getcwd(), versions))
    chosen = variants or next(iter(scenarios.values())).variants
    return Plan(next(iter(scenarios.values())).name, seeds, settings, tuple(chosen), tuple(jobs), scenarios)
