"""Mission loader: presets, overrides, inline segments, and errors that name the bad key."""

from __future__ import annotations

import pytest

from measurements.config import ConfigError, to_dict
from sim_world.mission import CircleSegment, FigureEightSegment, load_mission, preset_names

PRESETS = ("ci_high_altitude", "ci_low_altitude", "ci_outage", "high_altitude", "low_altitude", "paper_flight")


def test_all_presets_load() -> None:
    assert set(PRESETS) <= set(preset_names())
    for name in PRESETS:
        m = load_mission({"preset": name})
        assert m.name == name
        assert m.segments[0].type == "rest" and m.segments[0].duration_s >= 2.0
        assert m.segments[1].type == "takeoff"
        assert m.segment_types[-2:] == ("landing", "rest")


def test_paper_flight_has_aggressive_low_part_and_a_high_part() -> None:
    m = load_mission({"preset": "paper_flight"})
    assert any(isinstance(s, FigureEightSegment) and s.tilt_deg == 35.0 for s in m.segments)
    assert max(getattr(s, "height_agl_m", 0.0) or 0.0 for s in m.segments) >= 100.0


def test_overrides_merge_into_the_preset() -> None:
    m = load_mission({"preset": "ci_outage", "min_clearance_m": 4.0})
    assert m.min_clearance_m == 4.0
    assert m.segments == load_mission({"preset": "ci_outage"}).segments


def test_inline_mission_and_round_trip() -> None:
    data = {
        "name": "inline",
        "segments": [
            {"type": "rest", "duration_s": 2.0},
            {"type": "takeoff", "height_agl_m": 5.0},
            {"type": "circle", "radius_m": 20.0, "speed_m_s": 5.0, "direction": "right"},
            {"type": "landing"},
        ],
    }
    m = load_mission(data)
    assert isinstance(m.segments[2], CircleSegment) and m.segments[2].direction == "right"
    assert load_mission(to_dict(m)) == m


@pytest.mark.parametrize(
    ("data", "match"),
    [
        ({"preset": "ci_outage", "speed": 3}, r"mission\.speed: unknown key"),
        ({"segments": [{"type": "rest", "duraton_s": 1.0}]}, r"mission\.segments\[0\]\.duraton_s: unknown key"),
        (
            {"segments": [{"type": "loop"}]},
            r"mission\.segments\[0\]\.type: 'loop' is not a segment type; allowed: rest",
        ),
        ({"segments": [{"type": "circle", "turns": 1.0}]}, r"segments\[0\]: give exactly one of radius_m and tilt_deg"),
        ({"segments": [{"type": "circle", "radius_m": 1e6}]}, r"segments\[0\]\.radius_m: 1000000.0 is out of range"),
        ({"segments": [{"type": "circle", "tilt_deg": 30, "direction": "up"}]}, r"direction: 'up' is not allowed"),
        ({"segments": [{"type": ["rest"]}]}, r"segments\[0\]\.type: \['rest'\] is not a segment type"),
        ({"preset": "paper_fligth"}, r"mission\.preset: unknown mission preset 'paper_fligth'; available: ci_high"),
        ({"segments": []}, r"mission\.segments: a mission needs at least one segment"),
        ({"segments": "rest"}, r"mission\.segments: expected a list"),
    ],
)
def test_bad_missions_name_the_bad_key(data: dict, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        load_mission(data)
