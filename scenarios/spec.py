"""A whole scenario: the simulated world (``sim_world.spec``) plus what the runner does with it
(``scenarios.registry.RUNNER_KEYS``): estimator and VO settings, the variants to run, and the accuracy gates."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from estimator.config import EkfConfig, load_ekf_config
from estimator.vo.config import VoConfig
from evaluation.gates import Gate, load_gates
from evaluation.metrics import make_windows
from measurements.config import ConfigError, load, merge
from measurements.variants import NAMES
from scenarios.external import ExternalVariant, load_external
from scenarios.registry import find_scenario, read_scenario_file, world_sections
from sim_world.sensors.events import GpsOutage, of_type
from sim_world.spec import SimSpec, load_sim_spec

TUNING_FILE = Path(__file__).parent / "presets" / "tuning.yaml"


@dataclass(frozen=True)
class Scenario:
    sim: SimSpec
    estimator: EkfConfig  # what the scenario flies; its calibration None until the dataset's (estimator.configure)
    vo: VoConfig
    variants: tuple[str, ...]  # built-in variants (rows of measurements.variants.KINDS)
    gates: tuple[Gate, ...] = field(default_factory=tuple)
    source: str = ""
    # the merged ``estimator:`` mapping (tuning.yaml under the scenario's) that ``estimator`` was loaded from:
    # estimator.configure adds the dataset's calibration to it
    estimator_data: dict[str, Any] = field(default_factory=dict)
    external: tuple[ExternalVariant, ...] = ()  # external estimators, scored beside ``variants``

    @property
    def name(self) -> str:
        return self.sim.name


def load_scenario(name_or_file: str, *, seed: int | None = None) -> Scenario:
    """Load, validate and resolve a scenario by name (``scenarios/<name>.yaml``) or path."""
    path = find_scenario(name_or_file)
    data = read_scenario_file(path)
    return scenario_from_dict(data, seed=seed, source=str(path))


def scenario_from_dict(data: dict[str, Any], *, seed: int | None = None, source: str = "") -> Scenario:
    sim = load_sim_spec(world_sections(data), seed=seed)
    tuning = harness_tuning()
    est_data = merge(tuning.get("estimator") or {}, data.get("estimator") or {})
    est = load_ekf_config(est_data, "estimator")
    vo = load(VoConfig, merge(tuning.get("vo") or {}, data.get("vo") or {}), "vo")
    variants_data = data.get("variants", ["ekf_no_vo", "ekf_ideal_vo"])
    if not isinstance(variants_data, list) or not variants_data:
        raise ConfigError(f"variants: expected a non-empty list; allowed values: {', '.join(NAMES)}")
    external: list[ExternalVariant] = []
    for i, v in enumerate(variants_data):
        if isinstance(v, dict):  # an external estimator (scenarios.external)
            external.append(load_external(v, f"variants[{i}]", NAMES))
        elif v not in NAMES:
            raise ConfigError(
                f"variants[{i}]: {v!r} is not allowed; allowed values: {', '.join(NAMES)}, or a mapping "
                "{name, command, output} for an external estimator"
            )
    builtin = [v for v in variants_data if not isinstance(v, dict)]
    variants_data = builtin + [e.name for e in external]
    if len(set(variants_data)) != len(variants_data):
        raise ConfigError(f"variants: a name appears twice in {', '.join(variants_data)}")
    gates = tuple(load_gates(data.get("gates") or [], "gates"))
    windows = window_names(sim)
    for i, g in enumerate(gates):
        for key, value in (("variant", g.variant), ("ratio_to", g.ratio_to)):
            if value is not None and value not in variants_data:
                raise ConfigError(
                    f"gates[{i}].{key}: {value!r} is not a variant of this scenario; variants: "
                    f"{', '.join(variants_data)}"
                )
        if g.window not in windows:
            raise ConfigError(f"gates[{i}].window: {g.window!r} is not allowed; windows: {', '.join(windows)}")
    return Scenario(sim, est, vo, tuple(builtin), gates, source, est_data, tuple(external))


def harness_tuning() -> dict[str, Any]:
    """The harness's tuning (``scenarios/presets/tuning.yaml``: ``estimator`` and ``vo``) that scenarios
    override."""
    return yaml.safe_load(TUNING_FILE.read_text()) or {}


def gps_outages(sim: SimSpec) -> list[tuple[float, float | None]]:
    """The (t0, t1) of every GPS outage of the timeline (t1 None: until the end)."""
    return [(e.t0_s, e.t1_s) for e in of_type(sim.timeline, GpsOutage)]


def window_names(sim: SimSpec) -> list[str]:
    """``full`` and one window per GPS outage (DESIGN.md §3 names)."""
    return list(make_windows(1e9, gps_outages(sim)))
