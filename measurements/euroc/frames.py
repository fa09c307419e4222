"""Stereo frames of an EuRoC-layout dataset folder (DESIGN.md §3), rectified where the pair is raw.

``DIR/mav0/cam0/data.csv`` lists timestamps [ns] and file names, images in ``cam0/data`` and ``cam1/data``;
the calibration comes from the cameras' ``sensor.yaml`` (:mod:`measurements.euroc.calibration`). Images of a real EuRoC
pair are undistorted and rectified on reading (``cv2.remap``); ours are already rectified and pass as read.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import cv2

from measurements import StereoCalibration, StereoFrame
from measurements.euroc.calibration import read_stereo


def read_calibration(dataset_dir: Path) -> StereoCalibration:
    """The (rectified) left camera's StereoCalibration from ``cam0``/``cam1/sensor.yaml``."""
    return read_stereo(dataset_dir)[0]


def iter_frames(dataset_dir: Path, limit: int | None = None) -> Iterator[StereoFrame]:
    """Stereo frames in time order (at most ``limit``)."""
    root = Path(dataset_dir) / "mav0"
    calib, rect = read_stereo(dataset_dir)
    csv = root / "cam0" / "data.csv"
    if not csv.is_file():
        raise FileNotFoundError(f"{csv}: missing")
    rows = [ln.split(",") for ln in csv.read_text().splitlines() if ln.strip() and ln[0] != "#"]
    for i, (stamp, name) in enumerate(rows):
        if limit is not None and i >= limit:
            return
        left, right = (
            cv2.imread(str(root / cam / "data" / name.strip()), cv2.IMREAD_GRAYSCALE) for cam in ("cam0", "cam1")
        )
        if left is None or right is None:
            raise FileNotFoundError(f"{root}/cam0|cam1/data/{name.strip()}: image missing or unreadable")
        if rect is not None:
            left = cv2.remap(left, *rect.map_left, cv2.INTER_LINEAR)
            right = cv2.remap(right, *rect.map_right, cv2.INTER_LINEAR)
        yield StereoFrame(t_s=int(stamp) / 1e9, left=left, right=right, calib=calib)  # as dataset.py reads times
