"""The paper's estimator on a dataset folder (EuRoC layout, :mod:`euroc`): records in, TUM files out.

:func:`run_on_dataset` configures the EKF from the config mapping and the dataset (``estimator.configure``),
feeds it the folder's IMU, GPS and barometer records in arrival order and, where the folder holds stereo
images, the long-range VO's relative poses (the full system, variant ``ekf``; without images ``ekf_no_vo``).
The scenario runner builds its variants from the same functions, so both give the same estimate.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from estimator.arrival import merge_streams, sort_by_arrival
from estimator.config import EkfConfig
from estimator.configure import configure
from estimator.odometry import FrameOdometry
from estimator.pipeline import EstimatorResult, run_estimator
from estimator.vo.config import VoConfig
from estimator.vo.odometry import LongRangeStereoVO
from measurements import Measurement, StereoFrame
from measurements.euroc.calibration import read_calibration
from measurements.euroc.dataset import Dataset, read_dataset
from measurements.io import atomic_write_text
from measurements.trajectory_files import write_covariance, write_tum


@dataclass(frozen=True)
class DatasetRun:
    name: str  # "ekf" (with the VO) or "ekf_no_vo"
    result: EstimatorResult
    config: EkfConfig


def dataset_records(ds: Dataset, ideal_vo: bool = False) -> list[Measurement]:
    """The folder's non-image records in arrival order (``ideal_vo``: with its ideal relative poses)."""
    return sort_by_arrival([*ds.imu, *ds.gps, *ds.baro, *(ds.ideal_vo if ideal_vo else [])])


def has_images(root: str | Path) -> bool:
    """True when ``cam0/data`` holds at least one file (a camera index alone is not enough)."""
    d = Path(root) / "mav0" / "cam0" / "data"
    return d.is_dir() and any(d.iterdir())


def estimate(
    ds: Dataset,
    config: EkfConfig,
    frames: Iterable[StereoFrame] | None = None,
    odometry: FrameOdometry | None = None,
    ideal_vo: bool = False,
) -> EstimatorResult:
    """Run the EKF over the dataset's records, merged with ``frames`` through ``odometry`` where given."""
    records: Iterable[Measurement] = dataset_records(ds, ideal_vo)
    if frames is not None:
        records = merge_streams(records, frames)
    return run_estimator(records, config, odometry, progress=False)


def run_on_dataset(
    root: str | Path, estimator_data: Mapping[str, Any] | None, vo: VoConfig, *, use_images: bool = True
) -> DatasetRun:
    """Configure and run the estimator on the dataset folder ``root``."""
    from measurements.euroc.frames import iter_frames  # OpenCV only where images are read

    ds = read_dataset(root)
    config = configure(estimator_data, ds, read_calibration(root))
    if use_images and has_images(root):
        return DatasetRun("ekf", estimate(ds, config, iter_frames(Path(root)), LongRangeStereoVO(vo)), config)
    return DatasetRun("ekf_no_vo", estimate(ds, config), config)


def write_run(out_dir: str | Path, run: DatasetRun) -> list[Path]:
    """``<name>.tum``, ``<name>.cov.csv`` (DESIGN.md §3) and ``<name>.json`` (nav origin, counters, timing)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    track, name = run.result.track, run.name
    paths = [out / f"{name}.tum", out / f"{name}.cov.csv", out / f"{name}.json"]
    write_tum(paths[0], track.t_s, track.p_nb_m, track.R_nb)
    write_covariance(paths[1], track.t_s, track.P_p_nb_m2)
    meta = {
        "variant": name,
        "frame": "nav NED, origin the first GPS fix" if run.result.nav_origin else "nav NED, origin the first pose",
        "nav_origin": list(run.result.nav_origin) if run.result.nav_origin else None,  # lat deg, lon deg, h m
        "t_bg_m": None if run.config.gps.t_bg_m is None else list(run.config.gps.t_bg_m),
        "counters": run.result.counters,
        "timing": run.result.timing,
    }
    atomic_write_text(paths[2], json.dumps(meta, indent=2) + "\n")
    return paths
