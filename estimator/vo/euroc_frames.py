"""Read rectified stereo frames from an EuRoC-layout dataset folder (DESIGN.md §3) without sim_world.

``DIR/mav0/cam0/data.csv`` lists timestamps [ns] and file names, images in ``cam0/data`` and ``cam1/data``;
``cam0/sensor.yaml`` holds ``resolution``, ``intrinsics`` (fx, fy, cx, cy), ``T_BS`` (row-major 4x4) and
``baseline_m`` (else the baseline is taken from cam1's ``T_BS``).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np
import yaml

from measurements import StereoCalibration, StereoFrame


def _T_BS(meta: dict, path: Path) -> np.ndarray:
    try:
        return np.asarray(meta["T_BS"]["data"], dtype=float).reshape(4, 4)
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"{path}: T_BS: expected a 4x4 'data' list ({e})") from None


def read_calibration(dataset_dir: Path) -> StereoCalibration:
    """StereoCalibration from ``cam0/sensor.yaml`` (and ``cam1/sensor.yaml`` when it lacks ``baseline_m``)."""
    cam0 = Path(dataset_dir) / "mav0" / "cam0" / "sensor.yaml"
    if not cam0.is_file():
        raise FileNotFoundError(f"{cam0}: missing (expected an EuRoC dataset folder)")
    meta = yaml.safe_load(cam0.read_text()) or {}
    for key in ("resolution", "intrinsics"):
        if key not in meta:
            raise ValueError(f"{cam0}: missing key '{key}'")
    T_bc = _T_BS(meta, cam0)
    if "baseline_m" in meta:
        baseline = float(meta["baseline_m"])
    else:
        cam1 = cam0.parents[1] / "cam1" / "sensor.yaml"
        T_bc1 = _T_BS(yaml.safe_load(cam1.read_text()) or {}, cam1)
        baseline = float((np.linalg.inv(T_bc) @ T_bc1)[0, 3])
    (w, h), (fx, fy, cx, cy) = meta["resolution"], meta["intrinsics"]
    return StereoCalibration(int(w), int(h), float(fx), float(fy), float(cx), float(cy), baseline, T_bc)


def iter_frames(dataset_dir: Path, limit: int | None = None) -> Iterator[StereoFrame]:
    """Stereo frames in time order (at most ``limit``)."""
    root = Path(dataset_dir) / "mav0"
    calib = read_calibration(dataset_dir)
    rows = [ln.split(",") for ln in (root / "cam0" / "data.csv").read_text().splitlines() if ln and ln[0] != "#"]
    for i, (stamp, name) in enumerate(rows):
        if limit is not None and i >= limit:
            return
        left, right = (
            cv2.imread(str(root / cam / "data" / name.strip()), cv2.IMREAD_GRAYSCALE) for cam in ("cam0", "cam1")
        )
        if left is None or right is None:
            raise FileNotFoundError(f"{root}/cam0|cam1/data/{name.strip()}: image missing or unreadable")
        yield StereoFrame(t_s=int(stamp) * 1e-9, left=left, right=right, calib=calib)
