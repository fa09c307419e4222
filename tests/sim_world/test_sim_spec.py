"""The simulation spec's cache keys."""

from __future__ import annotations

from sim_world import spec as sim_spec
from sim_world.spec import load_sim_spec

SPEC = {"name": "keys", "mission": {"preset": "ci_low_altitude"}}


def test_cache_keys_cover_the_mujoco_version(monkeypatch) -> None:
    s = load_sim_spec(SPEC)
    before = (s.content_hash(), s.flight_hash())
    assert (s.content_hash(), s.flight_hash()) == before
    monkeypatch.setattr(sim_spec.mujoco, "__version__", "0.0.0")  # another MuJoCo flies a slightly other flight
    assert s.content_hash() != before[0] and s.flight_hash() != before[1]
