from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import pytest

from measurements.config import ConfigError, load, merge, to_dict


@dataclass(frozen=True)
class Inner:
    sigma_m: float = field(default=1.0, metadata={"range": (0.0, 10.0)})
    kind: Literal["a", "b"] = "a"


@dataclass(frozen=True)
class Outer:
    name: str
    inner: Inner = Inner()
    values: tuple[float, ...] = ()
    count: int = 3
    extra: dict[str, float] = field(default_factory=dict)
    maybe: float | None = None


def test_defaults_and_nested() -> None:
    cfg = load(Outer, {"name": "x", "inner": {"sigma_m": 2}, "values": [1, 2.5]})
    assert cfg.inner.sigma_m == 2.0 and isinstance(cfg.inner.sigma_m, float)
    assert cfg.values == (1.0, 2.5) and cfg.count == 3
    assert to_dict(cfg)["inner"] == {"sigma_m": 2.0, "kind": "a"}


def test_unknown_key_names_path_and_allowed() -> None:
    with pytest.raises(ConfigError, match=r"inner\.sigma: unknown key; allowed keys: kind, sigma_m"):
        load(Outer, {"name": "x", "inner": {"sigma": 2}})


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"name": "x", "inner": {"sigma_m": 20}}, r"inner\.sigma_m: 20.0 is out of range \[0.0, 10.0\]"),
        ({"name": "x", "inner": {"kind": "c"}}, r"inner\.kind: 'c' is not allowed; allowed values: a, b"),
        ({"name": "x", "count": 2.5}, r"count: expected an integer"),
        ({"name": "x", "count": True}, r"count: expected an integer"),
        ({"name": "x", "inner": {"sigma_m": "one"}}, r"inner\.sigma_m: expected a number"),
        ({"name": "x", "inner": {"sigma_m": float("nan")}}, r"expected a finite number"),
        ({"name": "x", "values": 3}, r"values: expected a list"),
        ({}, r"name: required key is missing"),
        ([], r"expected a mapping"),
    ],
)
def test_bad_values(data: object, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        load(Outer, data)


def test_optional_and_dict() -> None:
    cfg = load(Outer, {"name": "x", "maybe": None, "extra": {"a": 1}})
    assert cfg.maybe is None and cfg.extra == {"a": 1.0}


def test_merge_is_recursive() -> None:
    assert merge({"a": {"b": 1, "c": 2}, "d": 3}, {"a": {"b": 5}}) == {"a": {"b": 5, "c": 2}, "d": 3}
