"""Camera frames on disk: the EuRoC dataset layout, and a cache of clean renders reused across seeds.

Dataset: ``<mav0>/cam0/data/<t_ns>.png`` (left), ``cam1/...`` (right), lossless 8-bit PNG, with
``data.csv`` (``#timestamp [ns],filename``) written last and atomically: it lists only complete frames.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Iterable
from pathlib import Path

import cv2
import mujoco
import numpy as np
import yaml

from measurements import StereoCalibration, StereoFrame
from measurements.config import to_dict
from measurements.io import atomic_write_text
from sim_world.render.calibration import calibration_yaml
from sim_world.render.renderer import StereoRenderer

PNG_PARAMS = [cv2.IMWRITE_PNG_COMPRESSION, 1]  # fast: noisy images barely compress further at higher levels


def t_ns(t_s: float) -> int:
    return round(t_s * 1e9)


def write_sensor_yaml(mav0: str | Path, calib: StereoCalibration, rate_hz: float) -> None:
    """``cam0/sensor.yaml`` and ``cam1/sensor.yaml`` (EuRoC style)."""
    for index in (0, 1):
        text = yaml.safe_dump(calibration_yaml(calib, index, rate_hz), sort_keys=False)
        atomic_write_text(Path(mav0) / f"cam{index}" / "sensor.yaml", text)


def write_frames(frames: Iterable[StereoFrame], mav0: str | Path, rate_hz: float) -> int:
    """Write stereo frames under ``mav0`` (cam0 = left, cam1 = right); returns the number written."""
    mav0 = Path(mav0)
    dirs = [mav0 / f"cam{i}" / "data" for i in (0, 1)]
    for d in dirs:
        d.mkdir(parents=True, exist_ok=True)
    times: list[float] = []
    calib = None
    for f in frames:
        name = f"{t_ns(f.t_s)}.png"
        for d, img in zip(dirs, (f.left, f.right), strict=True):
            if not cv2.imwrite(str(d / name), img, PNG_PARAMS):
                raise OSError(f"cannot write {d / name}")
        times.append(f.t_s)
        calib = f.calib
    write_frame_index(mav0, times)
    if calib is not None:
        write_sensor_yaml(mav0, calib, rate_hz)
    return len(times)


def write_frame_index(mav0: str | Path, times_s: Iterable[float]) -> None:
    """``cam0/data.csv`` and ``cam1/data.csv`` (``#timestamp [ns],filename``) for frames at ``times_s``."""
    rows = "".join(f"{t_ns(t)},{t_ns(t)}.png\n" for t in times_s)
    for i in (0, 1):
        atomic_write_text(Path(mav0) / f"cam{i}" / "data.csv", "#timestamp [ns],filename\n" + rows)


def read_frame(mav0: str | Path, t_s: float, calib: StereoCalibration) -> StereoFrame:
    """One frame back from a dataset folder."""
    name = f"{t_ns(t_s)}.png"
    left, right = (cv2.imread(str(Path(mav0) / f"cam{i}" / "data" / name), cv2.IMREAD_UNCHANGED) for i in (0, 1))
    if left is None or right is None:
        raise FileNotFoundError(f"{mav0}: no frame {name} in cam0/data and cam1/data")
    return StereoFrame(t_s=t_s, left=left, right=right, calib=calib)


_RENDER_DIR = Path(__file__).parent
# Modules of sim_world/render/ that do not shape a clean image: the noise added on reading (sensor.py), moving
# frames between processes (stream.py), and the command-line tools. A change to them keeps the cache.
_NOT_CLEAN_IMAGE = frozenset({"sensor.py", "stream.py", "bench.py", "snapshot.py"})


def clean_image_sources() -> list[Path]:
    """The source files whose code a clean image depends on, in a fixed order: every module of
    sim_world/render/ but ``_NOT_CLEAN_IMAGE``, and the terrain and random streams it draws."""
    render = [p for p in sorted(_RENDER_DIR.glob("*.py")) if p.name not in _NOT_CLEAN_IMAGE]
    return [*render, _RENDER_DIR.parent / "terrain.py", _RENDER_DIR.parent / "rng.py"]


class CleanFrameCache:
    """Noise-free renders on disk, keyed by the world, the camera geometry, the terrain, the code that draws
    them (:func:`clean_image_sources`), MuJoCo's version and the pose, so that runs that differ only in seed or
    estimator settings render each pose once; noise is added on reading.

    A pair is stored as one uncompressed ``.npy`` (H, 2W) uint8 array: twice the disk of a level-1 PNG, but
    about 15x cheaper to read and 6x or more cheaper to write, which every seed of a campaign pays for each
    of its frames (``python -m sim_world.render.bench`` measures both formats).
    """

    def __init__(self, renderer: StereoRenderer, root: str | Path = ".cache/render/frames") -> None:
        self.renderer = renderer
        cam = to_dict(renderer.cam_cfg)
        geometry = {k: cam[k] for k in ("width_px", "height_px", "fx_px", "pitch_deg", "baseline_m", "position_b_m")}
        world = to_dict(renderer.world_cfg)
        world.pop("cache_dir")
        terrain = to_dict(renderer.terrain_cfg)
        # MuJoCo's version too: another MuJoCo may draw other pixels from the same code and poses
        h = hashlib.sha256(json.dumps([world, geometry, terrain, mujoco.__version__], sort_keys=True).encode())
        for src in clean_image_sources():  # a change to how clean images are made renders anew
            h.update(src.read_bytes())
        self.dir = Path(root) / h.hexdigest()[:16]
        self._shape = (renderer.cam_cfg.height_px, 2 * renderer.cam_cfg.width_px)

    def frame(self, t_s: float, p_w: np.ndarray, R_wb: np.ndarray) -> StereoFrame:
        """The noisy frame at ``t_s``: clean images from the cache (rendered and stored on a miss)."""
        pose = np.concatenate([np.asarray(p_w, float).ravel(), np.asarray(R_wb, float).ravel()])
        path = self.dir / f"{hashlib.sha256(np.round(pose, 9).tobytes()).hexdigest()[:20]}.npy"
        pair = self._read(path)
        if pair is None:
            left, right = self.renderer.render_clean(p_w, R_wb)
            pair = np.hstack([left, right])
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".tmp{os.getpid()}.npy")  # concurrent runs may render the same pose
            np.save(tmp, pair, allow_pickle=False)
            tmp.replace(path)
        W = self.renderer.cam_cfg.width_px
        return self.renderer.expose(t_s, pair[:, :W], pair[:, W:])

    def _read(self, path: Path) -> np.ndarray | None:
        """The stored pair, or None if absent or unreadable (a damaged file is rendered and stored again)."""
        try:
            pair = np.load(path, allow_pickle=False)
        except (OSError, ValueError, EOFError):
            return None
        return pair if pair.shape == self._shape and pair.dtype == np.uint8 else None
