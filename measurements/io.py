"""Atomic file writes: write to a temporary name beside the target, then rename (nothing written half)."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO

import numpy as np


@contextmanager
def atomic_open(path: str | Path, mode: str = "w") -> Iterator[IO]:
    """Open a temporary file next to ``path``; on success it replaces ``path`` atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.chmod(tmp, 0o644)  # mkstemp makes 0600; results are for everyone to read, as open() would make them
    try:
        with os.fdopen(fd, mode) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_text(path: str | Path, text: str) -> None:
    with atomic_open(path, "w") as f:
        f.write(text)


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    with atomic_open(path, "wb") as f:
        f.write(data)


def format_rows(data: np.ndarray, fmt: str) -> str:
    """The text ``np.savetxt(f, data, fmt=fmt)`` writes for a 2-D float array (one ``fmt`` per row, same bytes),
    formatted in one ``%`` operation instead of one per row: several times faster on long trajectories."""
    data = np.asarray(data, dtype=float)
    if data.size == 0:
        return ""
    return ((fmt + "\n") * data.shape[0]) % tuple(data.ravel().tolist())
