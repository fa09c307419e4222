"""The scenario files: where they are, how a name is looked up, how a file is read, and the top level of a
scenario (the world's sections, ``sim_world.spec.SIM_KEYS``, beside the runner's, ``RUNNER_KEYS``).

``load_world`` is what a command that only simulates needs (``scenarios.export``, ``scenarios.bench_simulation``):
the whole file's top level is checked, the runner's sections are left alone and the world's are resolved.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from measurements.config import ConfigError
from sim_world.spec import SIM_KEYS, SimSpec, load_sim_spec

SCENARIO_DIR = Path(__file__).resolve().parent
RUNNER_KEYS = ("estimator", "vo", "variants", "gates")  # read by scenarios.spec


def known_scenarios() -> list[str]:
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def find_scenario(name_or_file: str) -> Path:
    """A scenario file: a path (it has a ``/`` or a ``.yaml``/``.yml`` suffix) is taken as given; anything else
    is a name, looked up among ``known_scenarios()`` (never resolved as a path under ``scenarios/``)."""
    p = Path(name_or_file)
    if "/" in name_or_file or p.suffix in (".yaml", ".yml"):
        try:
            if p.is_file():
                return p
        except OSError as e:  # e.g. a name too long for the file system
            raise ConfigError(f"{_shorten(name_or_file)}: cannot read: {e.strerror}") from None
        raise ConfigError(f"{_shorten(name_or_file)}: no such scenario file")
    if name_or_file in known_scenarios():
        return SCENARIO_DIR / f"{name_or_file}.yaml"
    hint = f" (for the file, give ./{name_or_file})" if _is_file(p) else ""
    known = ", ".join(known_scenarios())
    raise ConfigError(f"unknown scenario {_shorten(name_or_file)!r}{hint}; known scenarios: {known}")


def read_scenario_file(path: Path) -> dict[str, Any]:
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as e:
        raise ConfigError(f"{path}: not a text (UTF-8) file: byte {e.start} is {e.object[e.start]:#04x}") from None
    except OSError as e:
        raise ConfigError(f"{path}: cannot read: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise ConfigError(f"{path}: not valid YAML: {' '.join(str(e).split())}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a scenario file must be a mapping")
    return data


def world_sections(data: Any) -> dict[str, Any]:
    """The world's sections of a scenario mapping, after checking its top level: an unknown key is an error
    naming every allowed key, the world's and the runner's."""
    if not isinstance(data, dict):
        raise ConfigError("<root>: a scenario file must be a mapping")
    allowed = {*SIM_KEYS, *RUNNER_KEYS}
    for key in data:
        if key not in allowed:
            raise ConfigError(f"{key}: unknown key; allowed keys: {', '.join(sorted(allowed))}")
    return {k: v for k, v in data.items() if k in SIM_KEYS}


def load_world(name_or_file: str, *, seed: int | None = None) -> SimSpec:
    """The simulated world of a scenario (by name or path); its runner sections are not validated."""
    return load_sim_spec(world_sections(read_scenario_file(find_scenario(name_or_file))), seed=seed)


def _is_file(p: Path) -> bool:
    try:
        return p.is_file()
    except OSError:
        return False


def _shorten(text: str, limit: int = 80) -> str:
    return text if len(text) <= limit else f"{text[: limit - 3]}..."
