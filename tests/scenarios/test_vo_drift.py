"""scenarios.vo_drift: the window arithmetic, its errors, and one short span of rendered frames."""

import numpy as np
import pytest

from scenarios import vo_drift


def test_scale_windows_gives_the_along_track_error_in_percent_of_distance() -> None:
    t = np.arange(1, 41) * 0.5  # 0.5 .. 20 s
    step = np.full(40, 2.0)
    along = step * np.where(t <= 10.0, 1.03, 0.99)  # 3 % too long, then 1 % too short
    rows = vo_drift.scale_windows(t, step, along, 10.0, 0.0)
    assert [r[0] for r in rows] == [0.0, 10.0]
    assert rows[0][1] == pytest.approx(40.0) and rows[0][2] == pytest.approx(3.0)
    assert rows[1][2] == pytest.approx(-1.0)


def test_mode_rows_give_the_long_range_frames_depth_per_height_by_band() -> None:
    """Only long-range frames with a depth count; a band without them is left out; heights of 0 do not divide."""
    r = {
        "frame_height_m": np.array([0.0, 0.0, 20.0, 20.0, 20.0, 100.0]),
        "frame_long_range": np.array([True, False, True, True, False, True]),
        "frame_depth_q_m": np.array([300.0, 10.0, 40.0, 60.0, 5.0, np.inf]),
    }
    rows = vo_drift.mode_rows(r, (-1.0, 5.0, 30.0, 200.0))
    assert [row[:4] for row in rows] == [(-1.0, 5.0, 2, 1), (5.0, 30.0, 3, 2)]
    assert rows[0][5] == pytest.approx(3000.0)  # 300 m over the 0.1 m floor
    assert rows[1][5] == pytest.approx(2.5) and rows[1][7] == pytest.approx(50.0)


def test_an_unknown_vo_key_is_a_clear_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert vo_drift.main(["ci_outage", "--from", "20", "--to", "21", "--set", "no_such_key=1"]) == 2
    assert "no_such_key" in capsys.readouterr().err


def test_an_empty_span_is_a_clear_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert vo_drift.main(["ci_outage", "--from", "30", "--to", "20"]) == 2
    assert "--to > --from" in capsys.readouterr().err


def test_the_vo_alone_on_rendered_frames_follows_the_true_translation(capsys: pytest.CaptureFixture[str]) -> None:
    """Three seconds of ci_outage's rendered flight at low altitude: the VO's translation along the true one is
    within a few percent and every frame after the first is a measurement."""
    r = vo_drift.run("ci_outage", None, 20.0, 23.0)
    assert len(r["t_s"]) >= 25
    assert np.all(np.isfinite(r["along_m"])) and np.all(r["sigma_along_m"] > 0)
    total = r["step_m"].sum()
    assert total > 5.0
    assert abs(r["along_m"].sum() - total) / total < 0.05
    n = len(r["frame_t_s"])  # every frame, with its height, mode and depth quantile
    assert n >= 30 and np.all(np.diff(r["frame_t_s"]) > 0)
    assert np.all((r["frame_height_m"] > 5.0) & (r["frame_height_m"] < 25.0))
    assert np.all(np.isfinite(r["frame_depth_q_m"][1:])) and not r["frame_long_range"].any()  # level, 10 m: stereo


def test_the_vo_gets_the_cameras_true_height_above_the_take_off(monkeypatch: pytest.MonkeyPatch) -> None:
    """The prior carries the height that picks the matcher model (``VoConfig.long_range_min_height_m``), as the
    EKF's prior does: ci_outage flies 8-15 m above the ground at 20 s."""
    heights = []
    process = vo_drift.LongRangeStereoVO.process

    def spy(self, frame, prior):
        heights.append(None if prior is None else prior.height_m)
        return process(self, frame, prior)

    monkeypatch.setattr(vo_drift.LongRangeStereoVO, "process", spy)
    vo_drift.run("ci_outage", None, 20.0, 21.0)
    assert heights[0] is None and len(heights) >= 10
    assert all(5.0 < h < 25.0 for h in heights[1:])


def test_modes_prints_the_long_range_frames_by_height_band(capsys: pytest.CaptureFixture[str]) -> None:
    """``--modes`` adds the table's header (a level second of ci_outage at 10 m has no long-range frame)."""
    assert vo_drift.main(["ci_outage", "--from", "20", "--to", "21", "--modes"]) == 0
    out = capsys.readouterr().out
    assert "height band" in out and "depth quantile / height" in out
