"""``python -m scenarios.export NAME_OR_FILE --out DIR [--images] [--seed N]``: a scenario's dataset folder.

The EuRoC-layout folder of DESIGN.md §3 (``sim_world.export.write_dataset``); ``--frames N`` keeps the first N
stereo frames only, ``--format rosbag1|rosbag2`` writes the same streams as a ROS bag instead
(``measurements.euroc.rosbag``). The scenario is found and its top level checked by ``scenarios.registry``;
only its world sections are used (the runner's are not validated here). Exit codes as ``scenarios.run`` (no 1).
"""

from __future__ import annotations

if __name__ == "__main__":  # a Ctrl-C while the modules load: the one line and 130, no traceback. Stdlib only and
    import os  # first: importing any project module imports numpy, which takes seconds on a loaded machine;
    import signal  # ``guarded`` takes over once main() runs
    import sys

    def _interrupted(signum: int, frame: object) -> None:
        sys.stderr.write("python -m scenarios.export: interrupted\n")
        os._exit(130)  # measurements.cli.EXIT_INTERRUPTED

    signal.signal(signal.SIGINT, _interrupted)

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

from measurements.cli import EXIT_OK, EXIT_USAGE, exit_with, guarded
from measurements.config import ConfigError
from scenarios.registry import load_world
from sim_world.export import write_dataset
from sim_world.simulate import Simulation, simulate

PROG = "python -m scenarios.export"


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
        spec = load_world(args.scenario, seed=args.seed)
        if args.out.exists() and not args.out.is_dir():
            raise ConfigError(f"--out: {args.out} is an existing file; give a folder")
        bag = None if args.format == "euroc" else _bag_path(args.out, spec.name, args.format)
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
        else:
            _write_bag(sim, args.out, bag, args.format, args.images, args.frames, not args.no_progress)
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


def _bag_path(out: Path, name: str, fmt: str) -> Path:
    """Where the bag goes; one that exists is refused before anything is simulated (never overwritten)."""
    from measurements.euroc.rosbag import bag_path

    path = bag_path(out, name, fmt)  # type: ignore[arg-type]
    if path.exists():
        raise ConfigError(f"{path}: exists (a bag is never overwritten)")
    return path


def _write_bag(
    sim: Simulation, out: Path, path: Path, fmt: str, images: bool, frames: int | None, progress: bool
) -> None:
    """The EuRoC folder in a temporary folder beside ``out``, then as the bag ``path`` (measurements.euroc.rosbag)."""
    from measurements.euroc.rosbag import write_bag

    tmp = Path(tempfile.mkdtemp(prefix=".euroc.", dir=out))
    try:
        write_dataset(sim, tmp, images=images, progress=progress, max_frames=frames)
        counts = write_bag(tmp, path, fmt)  # type: ignore[arg-type]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"wrote {path}: " + ", ".join(f"{t} {n}" for t, n in counts.items()))


if __name__ == "__main__":
    exit_with(main())
