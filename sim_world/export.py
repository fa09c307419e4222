"""``python -m sim_world.export NAME_OR_FILE --out DIR [--images] [--seed N]``: a scenario's dataset folder.

The EuRoC-layout folder of DESIGN.md §3 (``measurements.euroc.dataset``); ``--frames N`` keeps the first N stereo frames
only, ``--format rosbag1|rosbag2`` writes the same streams as a ROS bag instead (``measurements.euroc.rosbag``).
Datasets are cached by a hash of everything that made them (resolved scenario, seed, simulator source):
:func:`ensure_dataset` returns the cached folder when its stamp matches and its files match their manifest
(``sim_world.manifest``), else simulates and writes it (into a temporary folder, renamed). Exit codes as
``scenarios.run`` (no 1).
"""

from __future__ import annotations

if __name__ == "__main__":  # a Ctrl-C while the simulator's modules load: the one line and 130, no traceback
    from measurements.cli import exit_quietly_on_interrupt

    exit_quietly_on_interrupt("python -m sim_world.export")

import argparse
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
from measurements.cli import EXIT_OK, EXIT_USAGE, exit_with, guarded
from measurements.config import ConfigError, to_dict
from measurements.euroc import dataset
from measurements.io import atomic_write_text
from measurements.paths import folder_mode, inside
from sim_world.manifest import manifest_problem, write_manifest
from sim_world.render.calibration import calibration_yaml
from sim_world.render.poses import poses_at
from sim_world.simulate import Simulation, simulate
from sim_world.spec import SimSpec, find_scenario, load_sim_spec, read_scenario_file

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
    dataset.write_relative_poses(
        root,
        "ideal_vo0",
        sim.ideal_vo,
        {"sensor_type": "relative_pose", "frame": "left camera", **to_dict(cfg.ideal_vo)},
    )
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


PROG = "python -m sim_world.export"


def main(argv: list[str] | None = None) -> int:
    return guarded(lambda: _main(argv), PROG)


def _main(argv: list[str] | None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("scenario", help="scenario name (scenarios/<name>.yaml) or path to a scenario file")
    p.add_argument("--out", type=Path, required=True, help="dataset folder to write")
    p.add_argument("--images", action="store_true", help="also render and write cam0/cam1 PNG images")
    p.add_argument("--seed", type=int, help="override the scenario's seed")
    p.add_argument(
        "--format",
        default="euroc",
        choices=("euroc", "rosbag1", "rosbag2"),
        help="EuRoC folder (default), or a ROS 1 bag DIR/<name>.bag, or a ROS 2 bag folder DIR/<name>",
    )
    p.add_argument("--frames", type=int, help="with --images: only the first N stereo frames")
    p.add_argument("--no-progress", action="store_true")
    args = p.parse_args(argv)
    try:
        spec = load_sim_spec(read_scenario_file(find_scenario(args.scenario)), seed=args.seed)
        if args.out.exists() and not args.out.is_dir():
            raise ConfigError(f"--out: {args.out} is an existing file; give a folder")
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_USAGE
    if args.frames is not None and args.frames < 1:
        print("error: --frames: expected a positive number", file=sys.stderr)
        return EXIT_USAGE
    sim = simulate(spec, progress=not args.no_progress)
    created = not args.out.exists()
    args.out.mkdir(parents=True, exist_ok=True)
    try:
        if args.format == "euroc":
            write_dataset(sim, args.out, images=args.images, progress=not args.no_progress, max_frames=args.frames)
        elif _write_bag(sim, args.out, args.format, args.images, args.frames, not args.no_progress) is None:
            return EXIT_USAGE
    except BaseException:  # Ctrl-C or an error: no half dataset folder (one that was there is left alone)
        if created:
            shutil.rmtree(args.out, ignore_errors=True)
        raise
    n = sim.sensors
    print(
        f"wrote {args.out}: {len(n.imu.t_s)} IMU, {len(n.gps)} GPS, {len(n.baro)} baro, {len(sim.camera_times_s)}"
        f" camera times{' with images' if args.images else ''};"
        f" tracking RMSE {sim.flight.tracking.position_rmse_m:.3f} m;"
        f" flight {sim.timing_s['flight_s']:.1f} s, sensors {sim.timing_s['sensors_s']:.1f} s"
    )
    return EXIT_OK


def _write_bag(sim: Simulation, out: Path, fmt: str, images: bool, frames: int | None, progress: bool) -> Path | None:
    """The EuRoC folder in a temporary folder beside ``out``, then as a bag (``measurements.euroc.rosbag``)."""
    from measurements.euroc.rosbag import bag_path, write_bag

    path = bag_path(out, sim.spec.name, fmt)  # type: ignore[arg-type]
    if path.exists():
        print(f"error: {path}: exists (a bag is never overwritten)", file=sys.stderr)
        return None
    tmp = Path(tempfile.mkdtemp(prefix=".euroc.", dir=out))
    try:
        write_dataset(sim, tmp, images=images, progress=progress, max_frames=frames)
        counts = write_bag(tmp, path, fmt)  # type: ignore[arg-type]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"wrote {path}: " + ", ".join(f"{t} {n}" for t, n in counts.items()))
    return path


if __name__ == "__main__":
    exit_with(main())
