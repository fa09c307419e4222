"""The dataset cache proves what it holds: a manifest of sizes and digests, checked on use (issue 10)."""

from __future__ import annotations

import stat

import pytest

from sim_world.export import ensure_dataset
from sim_world.manifest import MANIFEST, manifest_problem, write_manifest
from sim_world.spec import load_sim_spec

SPEC = {
    "name": "manifest",
    "mission": {
        "preset": "ci_low_altitude",
        "segments": [{"type": "rest", "duration_s": 3.0}, {"type": "takeoff", "height_agl_m": 5.0, "hold_s": 1.0},
                     {"type": "landing"}, {"type": "rest", "duration_s": 1.0}],
    },
}  # fmt: skip


def _folder(tmp_path):
    root = tmp_path / "ds"
    (root / "mav0" / "imu0").mkdir(parents=True)
    (root / "mav0" / "imu0" / "data.csv").write_text("#t\n1,2\n3,4\n")
    (root / "scenario.yaml").write_text("name: x\n")
    (root / ".mavfusion_hash").write_text("k\n")  # the cache's own bookkeeping is not listed
    write_manifest(root)
    return root


def test_a_matching_folder_passes(tmp_path) -> None:
    assert manifest_problem(_folder(tmp_path)) is None


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda r: (r / "mav0/imu0/data.csv").write_text("#t\n1,2\n3,5\n"), "contents changed"),  # same size
        (lambda r: (r / "mav0/imu0/data.csv").write_text("#t\n1,2\n3,"), "bytes, the manifest says"),
        (lambda r: (r / "mav0/imu0/data.csv").unlink(), "mav0/imu0/data.csv: missing"),
        (lambda r: (r / "mav0/extra.csv").write_text("1\n"), "mav0/extra.csv: not in the manifest"),
        (lambda r: (r / MANIFEST).unlink(), "missing or unreadable"),
        (lambda r: (r / MANIFEST).write_text("[1, 2]"), "malformed"),
    ],
)
def test_every_change_is_found(tmp_path, edit, message: str) -> None:
    root = _folder(tmp_path)
    edit(root)
    assert message in (manifest_problem(root) or "")


def test_a_corrupted_cache_entry_is_reported_and_simulated_again(tmp_path, capsys) -> None:
    spec = load_sim_spec(SPEC)
    root, sim = ensure_dataset(spec, tmp_path / "cache")
    assert sim is not None and manifest_problem(root) is None
    assert stat.S_IMODE(root.stat().st_mode) & 0o050 == 0o050  # group-readable like a run folder, not 0700
    imu = root / "mav0" / "imu0" / "data.csv"
    clean = imu.read_bytes()
    lines = clean.decode().splitlines(keepends=True)
    lines[200] = lines[200].split(",", 1)[0] + ",nan" * 6 + "\n"
    imu.write_text("".join(lines))
    again, sim2 = ensure_dataset(spec, tmp_path / "cache")
    assert again == root and sim2 is not None  # simulated again, into the same place
    assert "mav0/imu0/data.csv" in capsys.readouterr().err
    assert imu.read_bytes() == clean  # same seed, same bytes
    assert ensure_dataset(spec, tmp_path / "cache")[1] is None  # and trusted again
