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
