"""A simulation's dataset folder: the EuRoC layout of DESIGN.md §3 (``measurements.euroc.dataset``).

:func:`write_dataset` writes every stream of a simulation (and, with images, its first N stereo frames);
datasets are cached by a hash of everything that made them (resolved spec, seed, simulator source):
:func:`ensure_dataset` returns the cached folder when its stamp matches and its files match their manifest
(``sim_world.manifest``), else simulates and writes it (into a temporary folder, renamed). The command that
exports a scenario by name is ``python -m scenarios.export``.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from collections.abc import Iterator
from dataclasses import asdict
from pathlib import Path

import numpy as np
import yaml

from measurements import GroundTruthTrack, StereoFrame
from measurements.cli import EXIT_USAGE
from measurements.config import to_dict
from measurements.euroc import dataset
from measurements.io import atomic_write_text
from measurements.paths import folder_mode, inside
from sim_world.manifest import manifest_problem, write_manifest
from sim_world.render.calibration import calibration_yaml
from sim_world.render.poses import poses_at
from sim_world.simulate import Simulation, simulate
from sim_world.spec import SimSpec

STAMP = ".mavfusion_hash"
DEFAULT_CACHE = Path(".cache") / "datasets"


def write_dataset(
    sim: Simulation, root: Path, *, images: bool = False, progress: bool = False, max_frames: int | None = None
) -> None:
    """Write every stream of ``sim`` under ``root`` (``root/mav0/...`` and ``root/scenario.yaml``); with
    ``images``, the first ``max_frames`` stereo frames (all when None)."""
    spec, cfg = sim.spec, sim.spec.sensors
    identity = {"cols": 4, "rows": 4, "data": [float(v) for v in np.eye(4).ravel()]}
    dataset.write_imu(
        root,
        sim.sensors.imu.samples,
        {"sensor_type": "imu", "T_BS": identity, "frame": "body FRD", **to_dict(cfg.imu)},
    )
    gps_yaml = {"sensor_type": "gps", **to_dict(cfg.gps), "origin": to_dict(cfg.origin)}
    dataset.write_gps(root, sim.sensors.gps, gps_yaml)
    reference_yaml = {**gps_yaml, "sensor_type": "gps_reference", "use": "scoring only, never the estimator"}
    dataset.write_gps(root, sim.sensors.gps_reference, reference_yaml, folder="gps0_reference")
    dataset.write_baro(root, sim.sensors.baro, {"sensor_type": "barometer", **to_dict(cfg.baro)})
    dataset.write_ground_truth(
        root,
        sim.sensors.ground_truth,
        {
            "controller_tracking": {k: round(float(v), 6) for k, v in asdict(sim.flight.tracking).items()},
            "sensor_type": "ground_truth",
            "frame": "world ENU, take-off origin; body FRD",
            "T_BS": identity,
            "rate_hz": cfg.ground_truth_rate_hz,
        },
    )
    for folder, poses, vo_cfg in zip(
        dataset.IDEAL_VO_FOLDERS, (sim.ideal_vo, sim.ideal_vo_drift), (cfg.ideal_vo, cfg.ideal_vo_drift), strict=True
    ):
        meta = {"sensor_type": "relative_pose", "frame": "left camera", **to_dict(vo_cfg)}
        dataset.write_relative_poses(root, folder, poses, meta)
    for i in (0, 1):
        dataset.write_camera_index(
            root, f"cam{i}", sim.camera_times_s, calibration_yaml(sim.calibration, i, spec.camera.rate_hz)
        )
    if images:
        from sim_world.render.dataset import write_frames

        # from the truth as written (the runner renders from the folder it reads: the same frames, bit for bit)
        gt = dataset.read_dataset(root).ground_truth
        frames = frame_stream_from_truth(spec, sim.camera_times_s[:max_frames], gt, progress=progress)
        write_frames(frames, root / "mav0", spec.camera.rate_hz)
    atomic_write_text(root / "scenario.yaml", yaml.safe_dump(spec.resolved, sort_keys=False))


def frame_stream_from_truth(
    spec: SimSpec, times_s: np.ndarray, gt: GroundTruthTrack, *, progress: bool = False
) -> Iterator[StereoFrame]:
    """Stereo frames at ``times_s``, rendered by a worker process from the true IMU poses (interpolated
    from the ground truth by ``sim_world.render.poses.poses_at``)."""
    from tqdm import tqdm

    from sim_world.render.stream import stream_frames

    t = np.asarray(times_s, float)
    p, R, v, w = poses_at(gt, t)
    cache = str(Path(spec.world.render.cache_dir or ".cache/render") / "frames") if spec.images == "cache" else None
    frames = stream_frames(
        spec.world.render, spec.camera, spec.world.terrain, spec.seed, t, p, R, v, w, clean_cache_dir=cache
    )
    return iter(tqdm(frames, total=len(t), desc="render+VO", unit="frame", disable=not progress, mininterval=1.0))


def ensure_dataset(
    spec: SimSpec, cache_root: Path = DEFAULT_CACHE, *, use_cache: bool = True, progress: bool = False
) -> tuple[Path, Simulation | None]:
    """The dataset folder for ``spec`` from the cache, or simulated now (then the Simulation is returned too)."""
    key = spec.content_hash()
    root = Path(cache_root) / f"{spec.name}-{key}"
    inside(cache_root, root)  # the name is a safe slug (sim_world.spec); this is the second lock
    if use_cache and (root / STAMP).is_file() and (root / STAMP).read_text().strip() == key:
        if (problem := manifest_problem(root)) is None:
            return root, None
        print(f"dataset cache: {root}: {problem}; simulating it again", file=sys.stderr)
    sim = simulate(spec, progress=progress, flight_cache=Path(cache_root).parent / "flights")
    root.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{root.name}.", dir=root.parent))
    try:
        os.chmod(tmp, folder_mode())  # mkdtemp makes 0700; readable by the group as a run folder is
        write_dataset(sim, tmp)
        write_manifest(tmp)
        atomic_write_text(tmp / STAMP, key + "\n")
        if root.exists():
            shutil.rmtree(inside(cache_root, root))
        tmp.rename(root)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return root, sim


if __name__ == "__main__":  # the command moved up a layer, to where the scenario names are (issue 12)
    print("python -m sim_world.export: moved; use python -m scenarios.export NAME_OR_FILE --out DIR", file=sys.stderr)
    sys.exit(EXIT_USAGE)
