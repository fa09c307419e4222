"""Safe names and paths kept inside their roots (issue 10)."""

from __future__ import annotations

import os

import pytest

from measurements.config import ConfigError
from measurements.paths import UnsafePathError, check_folder_under, check_name, folder_mode, inside


@pytest.mark.parametrize("name", ["ci_outage", "gps-outage.500s", "A1", "x" * 64, "_x"])
def test_safe_names_pass(name: str) -> None:
    assert check_name(name) == name


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("../../escaped", "not a safe name"),
        ("a/b", "not a safe name"),
        (".hidden", "no leading dot"),
        ("..", "not a safe name"),
        ("x" * 65, "65 characters, at most 64"),
        ("", "non-empty string"),
        (7, "non-empty string"),
        ("tab\there", "not a safe name"),
        ("ü", "not a safe name"),
    ],
)
def test_unsafe_names_are_refused(name, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        check_name(name, "name")


def test_inside_refuses_the_root_itself_dotdot_and_links(tmp_path) -> None:
    root = tmp_path / "cache"
    (root / "a").mkdir(parents=True)
    assert inside(root, root / "a" / "b") == (root / "a" / "b").resolve()
    for bad in (root, root / ".." / "x", tmp_path / "elsewhere"):
        with pytest.raises(UnsafePathError, match="refusing to write or delete outside"):
            inside(root, bad)
    os.symlink(tmp_path, root / "link")
    with pytest.raises(UnsafePathError):
        inside(root, root / "link" / "victim")


@pytest.mark.parametrize("value", ["", ".cache/render", ".cache/render/x"])
def test_folders_under_the_cache_pass(value: str) -> None:
    assert check_folder_under(value, ".cache", "cache_dir") == value


@pytest.mark.parametrize("value", ["/tmp/x", ".cache", ".cache/../etc", "render", "../.cache/x"])
def test_other_folders_are_refused(value: str) -> None:
    with pytest.raises(ConfigError, match=r"cache_dir: .* must be a folder under \.cache/"):
        check_folder_under(value, ".cache", "cache_dir")


def test_folder_mode_follows_the_umask() -> None:
    old = os.umask(0o027)
    try:
        assert folder_mode() == 0o750
    finally:
        os.umask(old)
