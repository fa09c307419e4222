"""Names that become path components, and paths the tool writes or deletes: both kept inside their roots.

A scenario ``name:`` goes into ``.cache/datasets/<name>-<hash>`` and ``runs/<name>/...``; it must be a safe
slug (:func:`check_name`). Every folder the tool creates, fills or deletes under a root is checked with
:func:`inside` first, so that no name, link or ``..`` can make it act outside that root.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from measurements.config import ConfigError

MAX_NAME_CHARS = 64
_NAME = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9_.-]*")


class UnsafePathError(ValueError):
    """A path that would lie outside the root the tool may write or delete in."""


def check_name(value: object, where: str = "name") -> str:
    """``value`` if it is a safe slug (letters, digits, ``_``, ``-``, ``.``; no leading dot; at most
    ``MAX_NAME_CHARS``), else a ``ConfigError`` naming ``where``."""
    if not isinstance(value, str) or not value:
        raise ConfigError(f"{where}: expected a non-empty string, got {_short(value)}")
    if len(value) > MAX_NAME_CHARS:
        raise ConfigError(f"{where}: {len(value)} characters, at most {MAX_NAME_CHARS} allowed")
    if not _NAME.fullmatch(value):
        raise ConfigError(
            f"{where}: {_short(value)} is not a safe name (letters, digits, '_', '-', '.'; no leading dot)"
        )
    return value


def inside(root: str | Path, path: str | Path) -> Path:
    """``path`` resolved, if it lies strictly inside ``root`` (resolved, links followed), else UnsafePathError."""
    root_r, path_r = Path(root).resolve(), Path(path).resolve()
    if path_r == root_r or not path_r.is_relative_to(root_r):
        raise UnsafePathError(f"{path}: refusing to write or delete outside {root}")
    return path_r


def check_folder_under(value: str, root: str, where: str) -> str:
    """``value`` if it is empty or a relative folder below ``root`` (e.g. ``.cache/render`` under ``.cache``)
    without ``..`` components, else a ``ConfigError`` naming ``where``."""
    if value == "":
        return value
    parts, root_parts = Path(value).parts, Path(root).parts
    below = len(parts) > len(root_parts) and parts[: len(root_parts)] == root_parts
    if Path(value).is_absolute() or ".." in parts or not below:
        raise ConfigError(f"{where}: {_short(value)} must be a folder under {root}/ (relative, no '..'), or ''")
    return value


def folder_mode() -> int:
    """The permission bits ``mkdir`` gives a new folder under the current umask (0o755 under umask 022)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o777 & ~mask


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
