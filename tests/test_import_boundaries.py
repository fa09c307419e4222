"""DESIGN.md §1: the package boundaries, checked by parsing every module's imports."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# package -> top-level modules it must never import
FORBIDDEN = {
    "measurements": {"sim_world", "estimator", "scenarios", "evaluation", "mujoco", "rerun", "scipy"},
    # the dataset boundary (DESIGN.md §3's folder), inside the shared leaf package: read by estimator and
    # evaluation, written by sim_world; it may use yaml, cv2 (images) and rosbags, but no other project package
    "measurements/euroc": {"sim_world", "estimator", "scenarios", "evaluation", "mujoco", "rerun"},
    "estimator": {"sim_world", "mujoco", "rerun", "evaluation", "scenarios"},
    "evaluation": {"sim_world", "estimator", "scenarios", "mujoco"},
    "sim_world": {"estimator", "evaluation", "scenarios", "rerun"},
}
RERUN_ALLOWED = {"evaluation/visualization.py"}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def _modules(package: str) -> list[Path]:
    return sorted((ROOT / package).rglob("*.py"))


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_respects_boundaries(package: str) -> None:
    bad = []
    for path in _modules(package):
        rel = path.relative_to(ROOT).as_posix()
        forbidden = FORBIDDEN[package] - ({"rerun"} if rel in RERUN_ALLOWED else set())
        hit = _imports(path) & forbidden
        if hit:
            bad.append(f"{rel} imports {sorted(hit)}")
    assert not bad, "\n".join(bad)


def test_measurements_imports_only_numpy() -> None:
    """The records, SO(3) and I/O helpers: numpy and the stdlib (the dataset folder's reader, measurements/euroc/, is
    the one part that also reads YAML and images)."""
    allowed = {
        "numpy",
        "measurements",
        "__future__",
        "dataclasses",
        "typing",
        "types",
        "math",
        "os",
        "tempfile",
        "contextlib",
        "collections",
        "pathlib",
        "re",  # measurements/paths.py: the safe-name pattern
        "sys",  # measurements/cli.py: stderr, and the one line instead of a traceback
        "atexit",
        "signal",  # measurements/cli.py: Ctrl-C while a CLI loads
        "threading",
        "time",
        "traceback",
        "platform",  # measurements/cpu_baseline.py: kernels are pinned on x86-64 only
        "warnings",  # measurements/cpu_baseline.py: numpy loaded before the pin
    }
    for path in _modules("measurements"):
        if "euroc" in path.relative_to(ROOT / "measurements").parts:
            continue
        extra = _imports(path) - allowed
        assert not extra, f"{path.name} imports {sorted(extra)}"


def test_rerun_only_in_visualization() -> None:
    for package in ("measurements", "sim_world", "estimator", "scenarios", "evaluation"):
        for path in _modules(package):
            rel = path.relative_to(ROOT).as_posix()
            if rel not in RERUN_ALLOWED:
                assert "rerun" not in _imports(path), f"{rel} imports rerun"


def _scenario_folder_literals(source: str) -> list[str]:
    """String constants that name the scenario folder as a path (``"scenarios"``, ``"../scenarios"``, ...)."""
    return [
        node.value
        for node in ast.walk(ast.parse(source))
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value.strip("./") == "scenarios"
    ]


def test_sim_world_does_not_know_where_the_scenarios_are() -> None:
    """Scenario names, files and their top-level keys are scenarios/'s (scenarios.registry, issue 12); sim_world
    neither imports it (above) nor points at its folder by path."""
    assert _scenario_folder_literals('SCENARIO_DIR = Path(__file__).parents[1] / "scenarios"') == ["scenarios"]
    assert _scenario_folder_literals('p = "../scenarios/"') == ["../scenarios/"]
    bad = [f"{p.relative_to(ROOT)}: {_scenario_folder_literals(p.read_text())}" for p in _modules("sim_world")]
    assert not [b for b in bad if not b.endswith("[]")], bad
