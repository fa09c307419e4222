"""run.rrd: written, non-trivial, and read back with rerun's own RRD reader (entities and row counts)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from rerun.chunk import RrdReader

from evaluation.visualization import write_rrd
from measurements import RelativePose, StereoCalibration, StereoFrame


def _rows(summary: str) -> dict[str, int]:
    out: dict[str, int] = {}
    for m in re.finditer(r"^(\S+) rows=(\d+) static=False", summary, flags=re.M):
        out[m.group(1)] = out.get(m.group(1), 0) + int(m.group(2))
    return out


def test_rrd_written_and_loads(scored, tmp_path: Path) -> None:
    run = scored.run
    calib = StereoCalibration(64, 48, 50.0, 50.0, 32.0, 24.0, 0.5, np.eye(4))
    img = np.zeros((48, 64), dtype=np.uint8)
    frames = [StereoFrame(t, img, img, calib) for t in (1.0, 2.0)]
    vo = [
        RelativePose(1.0, 2.0, np.eye(3), np.zeros(3), np.eye(6), mode="long_range", counts={"inliers": 80}),
        RelativePose(2.0, 3.0, np.eye(3), np.zeros(3), np.eye(6), mode="stereo", counts={"inliers": 60}),
    ]
    gps = (np.array([0.0, 0.2, 0.4]), np.zeros((3, 3)))
    path = write_rrd(
        tmp_path / "run.rrd",
        run.gt,
        run.estimates,
        gps,
        run.updates,
        scored.windows,
        frames=frames,
        vo_info=vo,
        features_px={1.0: np.array([[10.0, 20.0], [30.0, 40.0]])},
    )
    assert path.stat().st_size > 100_000
    store = RrdReader(path).store()
    entities = set(store.schema().entity_paths())
    expected = {"/nav/ground_truth", "/nav/ekf", "/nav/ekf_no_vo", "/nav/gps", "/errors/ekf/x", "/sigma3/ekf/z"}
    expected |= {"/nis/ekf/gps", "/events", "/camera/left", "/camera/right", "/camera/left/features", "/vo/mode"}
    assert expected | {"/vo/inliers"} <= entities
    rows = _rows(store.summary())
    assert rows["/nav/ground_truth"] == run.gt.t_s.size
    assert rows["/nav/ekf"] == run.estimates["ekf"].t_s.size
    assert rows["/errors/ekf/x"] == run.estimates["ekf"].t_s.size
    assert rows["/nav/gps"] == 3 and rows["/vo/mode"] == 2
    assert rows["/events"] >= 2  # outage start and end at least
