"""``run.rrd``: a Rerun recording of a run, logged column-wise (``send_columns``; 72,000 poses per variant).

Entities (timeline ``time``, seconds since scenario start; nav frame NED, ``ViewCoordinates.FRD``):

- ``nav/ground_truth``, ``nav/<variant>``: pose (Transform3D columns) with axes; ``.../path`` static line.
- ``nav/gps``: GPS fixes (points, nav frame).
- ``errors/<variant>/{x,y,z}``: position error; ``sigma3/<variant>/{x,y,z}``: 3σ from the covariance.
- ``nis/<variant>/<sensor>``: NIS of every update; ``events``: outage start/end and rejected updates (TextLog).
- ``camera/left``, ``camera/right`` (+ ``camera/left/features``), ``vo/mode``, ``vo/<count>`` when given.

This is the only module that imports rerun. Nothing is spawned; the recording goes to a file.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np
import rerun as rr

from evaluation.align import Alignment, align, associate
from evaluation.frames import NavTrack
from evaluation.metrics import AXES, FULL_WINDOW
from measurements import EstimateTrack, RelativePose, StereoFrame, UpdateRecord
from measurements.so3 import quat_xyzw_from_R

APP_ID = "mavfusion"
TIMELINE = "time"
PATH_MAX_POINTS = 20_000


def _time(t_s: np.ndarray) -> list[rr.TimeColumn]:
    return [rr.TimeColumn(TIMELINE, duration=np.asarray(t_s, dtype=float))]


def _log_track(rec: rr.RecordingStream, entity: str, t_s: np.ndarray, p_m: np.ndarray, R: np.ndarray) -> None:
    cols = rr.Transform3D.columns(translation=p_m, quaternion=quat_xyzw_from_R(R).reshape(-1, 4))
    rec.send_columns(entity, indexes=_time(t_s), columns=cols)
    rec.log(entity, rr.TransformAxes3D(2.0), static=True)
    step = max(1, -(-p_m.shape[0] // PATH_MAX_POINTS))
    rec.log(f"{entity}/path", rr.LineStrips3D([p_m[::step]]), static=True)


def _log_series(rec: rr.RecordingStream, entity: str, t_s: np.ndarray, values: np.ndarray) -> None:
    rec.send_columns(entity, indexes=_time(t_s), columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=float)))


def _log_text(rec: rr.RecordingStream, entity: str, events: list[tuple[float, str, str]]) -> None:
    if not events:
        return
    events = sorted(events)
    t, text, level = (list(x) for x in zip(*events, strict=True))
    rec.send_columns(entity, indexes=_time(np.array(t)), columns=rr.TextLog.columns(text=text, level=level))


def _log_updates(
    rec: rr.RecordingStream, variant: str, updates: Iterable[UpdateRecord]
) -> list[tuple[float, str, str]]:
    by_sensor: dict[str, list[UpdateRecord]] = {}
    for u in updates:
        by_sensor.setdefault(u.sensor, []).append(u)
    events = []
    for sensor, recs in by_sensor.items():
        finite = [u for u in recs if np.isfinite(u.nis)]
        if finite:
            _log_series(rec, f"nis/{variant}/{sensor}", np.array([u.t_s for u in finite]), [u.nis for u in finite])
        events += [
            (u.t_s, f"{variant}: {sensor} update rejected ({u.reason}, NIS {u.nis:.1f})", "WARN")
            for u in recs
            if not u.accepted
        ]
    return events


def _log_camera(
    rec: rr.RecordingStream, frames: Iterable[StereoFrame], features_px: Mapping[float, np.ndarray] | None
) -> None:
    for f in frames:
        rec.set_time(TIMELINE, duration=float(f.t_s))
        # JPEG: a viewer's copy, ~10x smaller than raw; the lossless frames are the dataset's (--images).
        rec.log("camera/left", rr.Image(f.left).compress(jpeg_quality=85))
        rec.log("camera/right", rr.Image(f.right).compress(jpeg_quality=85))
        if features_px is not None and f.t_s in features_px:
            rec.log("camera/left/features", rr.Points2D(np.asarray(features_px[f.t_s]), radii=2.0))
    rec.reset_time()


def _log_vo(rec: rr.RecordingStream, vo_info: list[RelativePose]) -> None:
    if not vo_info:
        return
    t = np.array([r.t_to_s for r in vo_info])
    rec.send_columns("vo/mode", indexes=_time(t), columns=rr.TextLog.columns(text=[r.mode for r in vo_info]))
    for key in sorted({k for r in vo_info for k in r.counts}):
        _log_series(rec, f"vo/{key}", t, [r.counts.get(key, np.nan) for r in vo_info])


def write_rrd(
    path: str | Path,
    gt: NavTrack,
    estimates: Mapping[str, EstimateTrack],
    gps_fixes_n: tuple[np.ndarray, np.ndarray] | None,
    updates: Mapping[str, Iterable[UpdateRecord]] | None,
    windows: Mapping[str, tuple[float, float]],
    frames: Iterable[StereoFrame] | None = None,
    vo_info: Iterable[RelativePose] | None = None,
    features_px: Mapping[float, np.ndarray] | None = None,
    alignments: Mapping[str, Alignment] | None = None,
    recording_id: str = "run",
) -> Path:
    """Write the recording to ``path`` (``run.rrd``).

    ``gps_fixes_n`` is (t_s (N,), p_n_m (N, 3)) from :func:`evaluation.frames.gps_fixes_in_nav`;
    ``features_px`` maps a stereo frame's ``t_s`` to its tracked features (K, 2) in left-image pixels;
    ``alignments`` as in scoring (e.g. ``origin`` for vo_only). A fixed ``recording_id`` keeps runs comparable.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream(APP_ID, recording_id=recording_id, send_properties=False)
    rec.save(path)
    rec.log("nav", rr.ViewCoordinates.FRD, static=True)  # NED: x north (forward), y east (right), z down
    _log_track(rec, "nav/ground_truth", gt.t_s, gt.p_nb_m, gt.R_nb)
    events: list[tuple[float, str, str]] = []
    for name, (t0, t1) in windows.items():
        if name != FULL_WINDOW:
            events += [(t0, f"{name} starts: GPS off", "WARN"), (t1, f"{name} ends", "INFO")]
    alignments = alignments or {}
    for name, est in estimates.items():
        a = align(associate(est, gt), alignments.get(name, "none"))
        _log_track(rec, f"nav/{name}", a.t_s, a.p_est_m, a.R_est)
        err = a.p_est_m - a.p_gt_m
        sigma3 = 3.0 * np.sqrt(np.clip(np.diagonal(a.P_p_nb_m2, axis1=1, axis2=2), 0.0, None))
        for k, axis in enumerate(AXES):
            _log_series(rec, f"errors/{name}/{axis}", a.t_s, err[:, k])
            _log_series(rec, f"sigma3/{name}/{axis}", a.t_s, sigma3[:, k])
    for name, recs in (updates or {}).items():
        events += _log_updates(rec, name, recs)
    if gps_fixes_n is not None and gps_fixes_n[0].size:
        t_gps, p_gps = gps_fixes_n
        cols = rr.Points3D.columns(positions=p_gps).partition(np.ones(t_gps.size, dtype=int))
        rec.send_columns("nav/gps", indexes=_time(t_gps), columns=cols)
    _log_text(rec, "events", events)
    if frames is not None:
        _log_camera(rec, frames, features_px)
    if vo_info is not None:
        _log_vo(rec, list(vo_info))
    rec.flush()
    rec.disconnect()
    return path
