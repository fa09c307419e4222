"""Benchmark the flight simulation: ``python -m sim_world.bench_flight [--mission paper_flight] [--repeats 3]``.

Prints the median wall time to simulate the mission (reference planning + physics + control), the
real-time factor and the controller's tracking errors.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from measurements.config import ConfigError
from sim_world.controller import ControllerConfig
from sim_world.flight import FlightResult, simulate_flight
from sim_world.mission import load_mission, preset_names
from sim_world.terrain import Terrain


def bench(
    mission_name: str, repeats: int, physics_rate_hz: float, control_rate_hz: float
) -> tuple[list[float], FlightResult]:
    """Wall times of ``repeats`` runs of the preset (terrain built once, outside the timing) and the last result."""
    mission = load_mission({"preset": mission_name})
    terrain = Terrain()
    _ = terrain.heights_m
    controller = ControllerConfig(rate_hz=control_rate_hz)
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = simulate_flight(mission, terrain, physics_rate_hz=physics_rate_hz, controller=controller)
        walls.append(time.perf_counter() - t0)
    return walls, result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sim_world.bench_flight", description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="paper_flight", choices=preset_names())
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--physics-rate", type=float, default=500.0, help="physics rate [Hz]")
    parser.add_argument("--control-rate", type=float, default=250.0, help="controller rate [Hz]")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    try:
        walls, result = bench(args.mission, args.repeats, args.physics_rate, args.control_rate)
    except (ConfigError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    sim_s = float(result.trace.t_s[-1] + result.trace.dt_s)
    wall = statistics.median(walls)
    t = result.tracking
    print(
        f"mission {args.mission}: {sim_s:.1f} s simulated, {len(result.trace)} physics steps, {args.physics_rate:g} Hz"
    )
    print(
        f"wall time median of {args.repeats}: {wall:.2f} s (runs: {', '.join(f'{w:.2f}' for w in walls)}), "
        f"{sim_s / wall:.0f}x real time"
    )
    print(
        f"tracking (in flight): position RMSE {t.position_rmse_m:.4f} m, max {t.position_max_m:.4f} m; "
        f"velocity RMSE {t.velocity_rmse_m_s:.4f} m/s; attitude RMSE {t.attitude_rmse_deg:.2f} deg, "
        f"max {t.attitude_max_deg:.2f} deg"
    )
    print(f"flown: max tilt {t.max_tilt_deg:.1f} deg, max body rate {t.max_body_rate_deg_s:.0f} deg/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
