"""A cached dataset's manifest: every file's size and BLAKE2b-128 digest, so that a cache entry proves what
it holds before it is used (a file edited, cut short, added or removed since it was written is found).

Cost, measured by ``python -m sim_world.manifest DATASET_DIR`` (prints MB, seconds and MB/s of one check).
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from pathlib import Path

from measurements.io import atomic_write_text

MANIFEST = ".mavfusion_manifest.json"
_CHUNK = 1 << 20


def _digest(path: Path) -> str:
    h = hashlib.blake2b(digest_size=16)
    with path.open("rb") as f:
        while chunk := f.read(_CHUNK):
            h.update(chunk)
    return h.hexdigest()


def _files(root: Path) -> list[Path]:
    """Every regular file under ``root`` except the cache's own bookkeeping (dot-files at the top)."""
    return sorted(p for p in root.rglob("*") if p.is_file() and not (p.parent == root and p.name.startswith(".")))


def write_manifest(root: Path) -> None:
    """``root/.mavfusion_manifest.json``: {relative path: [size in bytes, blake2b-128 hex]} of every file."""
    entries = {p.relative_to(root).as_posix(): [p.stat().st_size, _digest(p)] for p in _files(root)}
    atomic_write_text(root / MANIFEST, json.dumps(entries, indent=0, sort_keys=True) + "\n")


def manifest_problem(root: Path) -> str | None:
    """None when every file under ``root`` matches its manifest (sizes first, then digests), else what differs."""
    try:
        entries = json.loads((root / MANIFEST).read_text())
    except (OSError, ValueError):
        return f"{MANIFEST} missing or unreadable"
    if not isinstance(entries, dict):
        return f"{MANIFEST} malformed"
    present = {p.relative_to(root).as_posix(): p for p in _files(root)}
    if extra := sorted(set(present) - set(entries)):
        return f"{extra[0]}: not in the manifest"
    for rel, entry in entries.items():
        if rel not in present:
            return f"{rel}: missing"
        if present[rel].stat().st_size != entry[0]:
            return f"{rel}: {present[rel].stat().st_size} bytes, the manifest says {entry[0]}"
    for rel, entry in entries.items():
        if _digest(present[rel]) != entry[1]:
            return f"{rel}: contents changed (digest differs)"
    return None


def main(argv: list[str] | None = None) -> int:
    """Time one manifest check of a dataset folder (the cost that every cached run pays)."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1 or not (Path(args[0]) / MANIFEST).is_file():
        print("usage: python -m sim_world.manifest CACHED_DATASET_DIR (a folder with a manifest)", file=sys.stderr)
        return 2
    root = Path(args[0])
    mb = sum(p.stat().st_size for p in _files(root)) / 1e6
    t = time.perf_counter()
    problem = manifest_problem(root)
    dt = time.perf_counter() - t
    print(f"{root}: {mb:.1f} MB checked in {dt:.3f} s ({mb / dt:.0f} MB/s): {problem or 'ok'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
