"""The variant table (measurements/variants.py): every variant has its row, and no package compares variant
names as strings any more (DESIGN.md §4, one owner per concept)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
import yaml

from measurements.euroc.dataset import IDEAL_VO_FOLDERS
from measurements.variants import KINDS, NAMES, external_kind, kind_of

ROOT = Path(__file__).resolve().parents[2]
# DESIGN.md §3's variant names
DESIGN_VARIANTS = {"ekf", "ekf_no_vo", "vo_only", "ekf_ideal_vo", "ekf_stereo_vo"}
READERS = ("scenarios", "evaluation", "estimator")  # the packages that read the table


def test_every_documented_variant_has_a_row() -> None:
    assert set(KINDS) >= DESIGN_VARIANTS
    assert tuple(KINDS) == NAMES
    for name, kind in KINDS.items():
        assert kind.name == name
        assert kind.estimator in ("ekf", "vo"), name  # the built-in estimators scenarios.variants runs
        assert kind.description
        assert not kind.vo_overrides or kind.frames, f"{name}: VO settings without frames"


def test_every_variant_a_scenario_names_has_a_row() -> None:
    named = set()
    for path in sorted((ROOT / "scenarios").glob("*.yaml")):
        data = yaml.safe_load(path.read_text())
        named |= {v for v in data.get("variants", []) if isinstance(v, str)}
        named |= {g[k] for g in data.get("gates", []) for k in ("variant", "ratio_to") if k in g}
    assert named and named <= set(KINDS), sorted(named - set(KINDS))


def test_rows_say_what_a_variant_is() -> None:
    assert [n for n, k in KINDS.items() if k.frames] == ["ekf", "vo_only", "ekf_stereo_vo"]
    assert [n for n, k in KINDS.items() if k.rerun_frames] == ["ekf"]  # one variant feeds run.rrd's camera
    # each ideal-VO variant fuses one of the dataset's ideal streams: the white-noise ceiling, the real VO's statistics
    assert {n: k.ideal_vo for n, k in KINDS.items() if k.ideal_vo} == {
        "ekf_ideal_vo": "ideal_vo0", "ekf_ideal_vo_drift": "ideal_vo1"
    }  # fmt: skip
    assert {k.ideal_vo for k in KINDS.values() if k.ideal_vo} == set(IDEAL_VO_FOLDERS)
    assert {n: k.alignment for n, k in KINDS.items() if k.alignment != "none"} == {"vo_only": "origin"}
    assert [n for n, k in KINDS.items() if k.vo_alone] == [n for n, k in KINDS.items() if not k.covariance]


def test_an_external_variant_is_one_more_row() -> None:
    ext = external_kind("my_vio")
    assert (ext.estimator, ext.alignment, ext.frames, ext.covariance) == ("external", "se3", False, True)
    assert external_kind("my_vio", "none").alignment == "none"
    assert "my_vio" not in KINDS
    other = kind_of("my_vio")  # a name scored from outside: as given, with its covariance, in Table 2
    assert (other.alignment, other.vo_alone, other.covariance) == ("none", False, True)
    assert kind_of("vo_only") is KINDS["vo_only"]


def _string_checks(path: Path, root: Path = ROOT) -> list[str]:
    """Comparisons of a value with a variant name literal (``x == "ekf"``, ``"ekf" in d``, ``x in ("ekf", ...)``)."""
    hits = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if not isinstance(node, ast.Compare):
            continue
        for operand in (node.left, *node.comparators):
            items = operand.elts if isinstance(operand, ast.Tuple | ast.List | ast.Set) else [operand]
            names = [e.value for e in items if isinstance(e, ast.Constant) and e.value in KINDS]
            if names:
                hits.append(f"{path.relative_to(root)}:{node.lineno} compares with {names}")
    return hits


@pytest.mark.parametrize("package", READERS)
def test_no_package_compares_variant_names_as_strings(package: str) -> None:
    hits = [h for path in sorted((ROOT / package).rglob("*.py")) for h in _string_checks(path)]
    assert not hits, "\n".join(hits)


def test_the_string_check_finder_finds_them(tmp_path) -> None:
    src = tmp_path / "m.py"
    src.write_text('a = x == "vo_only"\nb = "ekf" in d\nc = y not in ("ekf_no_vo", "other")\nd = z == "ok"\n')
    assert [h.split(" compares with ")[1] for h in _string_checks(src, tmp_path)] == [
        "['vo_only']",
        "['ekf']",
        "['ekf_no_vo']",
    ]
