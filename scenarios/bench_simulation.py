"""``python -m scenarios.bench_simulation [SCENARIO] [--repeats 3] [--render]``: time to simulate a scenario's
flight with every non-camera sensor (physics, controller, IMU, GPS, barometer, ideal VO, ground truth); median
of repeats. ``--render``: also the scenario's stereo frames alone, as a run gets them (the render worker, the
scenario's ``images`` setting, noise included) and consumed by nothing: the baseline a run's wall time is
compared with (a run renders on one core while it estimates on the other).

The simulator's benchmark; it lives here because it takes a scenario name (``scenarios.registry``)."""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from measurements.config import ConfigError
from measurements.euroc.dataset import read_dataset
from scenarios.cost import cpu_s
from scenarios.registry import load_world
from sim_world.export import ensure_dataset, frame_stream_from_truth
from sim_world.simulate import simulate
from sim_world.spec import SimSpec


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m scenarios.bench_simulation", description=__doc__.split("\n")[0])
    p.add_argument("scenario", nargs="?", default="gps_outage_500s")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--render", action="store_true", help="also time rendering the scenario's frames alone")
    args = p.parse_args(argv)
    try:
        spec = load_world(args.scenario)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    walls, parts = [], []
    for _ in range(max(args.repeats, 1)):
        t0 = time.perf_counter()
        sim = simulate(spec)
        walls.append(time.perf_counter() - t0)
        parts.append(sim.timing_s)
    flight_s = float(sim.flight.trace.t_s[-1])
    wall = statistics.median(walls)
    print(f"{args.scenario}: {flight_s:.0f} s flight at {spec.physics_rate_hz:g} Hz physics")
    print(
        f"  simulate (flight + all non-camera sensors): median {wall:.2f} s of {len(walls)} "
        f"({', '.join(f'{w:.2f}' for w in walls)}), {flight_s / wall:.0f}x real time"
    )
    print(
        f"  of which flight {statistics.median(p['flight_s'] for p in parts):.2f} s, "
        f"sensors {statistics.median(p['sensors_s'] for p in parts):.2f} s"
    )
    t = sim.flight.tracking
    print(
        f"  tracking: position RMSE {t.position_rmse_m:.4f} m (max {t.position_max_m:.4f} m), "
        f"attitude RMSE {t.attitude_rmse_deg:.2f} deg; flown max tilt {t.max_tilt_deg:.1f} deg, "
        f"max body rate {t.max_body_rate_deg_s:.0f} deg/s"
    )
    if args.render:
        render_only(spec)
    return 0


def render_only(spec: SimSpec) -> None:
    """Stream every camera frame of the (cached) dataset through the render worker and drop it; print the wall
    time, pairs/s and the CPU-seconds of this process and the worker."""
    root, _ = ensure_dataset(spec)
    ds = read_dataset(root)
    cpu0 = cpu_s()
    t0 = time.perf_counter()
    n = sum(1 for _ in frame_stream_from_truth(spec, ds.camera_times_s, ds.ground_truth))
    wall = time.perf_counter() - t0
    print(
        f"  render only ({spec.images}): {n} pairs in {wall:.1f} s wall = {n / wall:.1f} pairs/s, "
        f"{cpu_s() - cpu0:.0f} CPU-s (this process and the render worker)"
    )


if __name__ == "__main__":
    sys.exit(main())
