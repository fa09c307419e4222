"""``python -m estimator.bench``: EKF cost per IMU sample and per update on a synthetic stream.

Prints the median propagation cost per IMU sample, the amortised cost per IMU sample including updates
and re-integration of delayed measurements (median over 1 s windows, and mean), and the median cost
per update record by sensor (each including its re-integration), in microseconds.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from estimator.config import EkfConfig, load_ekf_config
from estimator.pipeline import run_estimator
from estimator.synthetic import SyntheticConfig, generate


def matching_config(sc: SyntheticConfig) -> EkfConfig:
    """An EkfConfig whose noise, lever arm, extrinsics and heading match the synthetic stream."""
    return load_ekf_config(
        {
            "imu": {
                "gyroscope_noise_density": sc.gyroscope_noise_density,
                "gyroscope_random_walk": sc.gyroscope_random_walk,
                "accelerometer_noise_density": sc.accelerometer_noise_density,
                "accelerometer_random_walk": sc.accelerometer_random_walk,
            },
            "init": {"heading_deg": float(np.degrees(sc.heading_rad))},
            "gps": {"t_bg_m": list(sc.t_bg_m)},
            "vo": {"T_bc": [list(r) for r in sc.T_bc]},
        }
    )


def bench(duration_s: float = 720.0, seed: int = 0) -> dict[str, float]:
    """Run the EKF over a synthetic flight (IMU 200 Hz, GPS 5 Hz + 0.1 s latency, baro 20 Hz, VO 10 Hz)."""
    sc = SyntheticConfig(duration_s=duration_s, seed=seed)
    flight = generate(sc)
    result = run_estimator(flight.records, matching_config(sc))
    out = dict(result.timing)
    out["imu_samples"] = float(result.track.t_s.size)
    out["reintegrated_steps"] = float(result.counters.get("reintegrated_steps", 0))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m estimator.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=720.0, help="synthetic flight length [s] (default 720)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="print the timing dict as JSON")
    args = parser.parse_args(argv)
    if args.duration < 5.0:
        parser.error("--duration must be at least 5 s (alignment and a few updates)")
    out = bench(args.duration, args.seed)
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(f"EKF on {out['imu_samples']:.0f} IMU samples ({args.duration:.0f} s synthetic flight, seed {args.seed})")
    print(f"  propagation per IMU sample, median       {out['imu_us_median']:8.1f} us")
    print(f"  per IMU sample incl. updates, median/1 s {out['us_per_imu_median']:8.1f} us")
    print(f"  per IMU sample incl. updates, mean       {out['us_per_imu_mean']:8.1f} us")
    print(f"  per IMU sample incl. updates, CPU time   {out['cpu_us_per_imu_mean']:8.1f} us (thread CPU, mean)")
    for sensor in ("gps", "baro", "vo"):
        key = f"{sensor}_update_us_median"
        if key in out:
            print(f"  {sensor:4s} update (incl. re-integration), median {out[key]:8.1f} us")
    print(f"  re-integrated IMU steps                  {out['reintegrated_steps']:8.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
