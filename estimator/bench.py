"""``python -m estimator.bench``: EKF cost per IMU sample and per update on a synthetic stream.

The headline figure is this thread's CPU time per IMU sample including updates and the re-integration of
delayed measurements (mean over the run and median over 1 s windows): it does not count waiting for a core,
so it is stable on a shared machine. Wall-clock figures follow: propagation of one sample (median), the
amortised cost per sample (median over 1 s windows, mean) and the median cost per update record by sensor
(each including its re-integration), in microseconds.

Rates (``--rates``): ``harness`` is what ``scenarios.run`` feeds the EKF (IMU 100 Hz, GPS 4 Hz with 0.1 s
latency, barometer 7 Hz, VO relative poses 10 Hz on time); ``stress`` is the older, heavier setting (IMU
200 Hz, GPS 5 Hz + 0.1 s, barometer 20 Hz, VO 10 Hz + 0.05 s latency, so every VO pose is a delayed update).
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from estimator.config import EkfConfig, load_ekf_config
from estimator.pipeline import run_estimator
from estimator.synthetic import SyntheticConfig, generate

RATES: dict[str, dict[str, float]] = {
    "harness": dict(
        imu_rate_hz=100.0, gps_rate_hz=4.0, gps_latency_s=0.1, baro_rate_hz=7.0, vo_rate_hz=10.0, vo_latency_s=0.0
    ),
    "stress": dict(
        imu_rate_hz=200.0, gps_rate_hz=5.0, gps_latency_s=0.1, baro_rate_hz=20.0, vo_rate_hz=10.0, vo_latency_s=0.05
    ),
}


def matching_config(sc: SyntheticConfig) -> EkfConfig:
    """An EkfConfig whose noise, lever arm, extrinsics and heading match the synthetic stream; the optional
    states that model errors the default stream does not have (barometer drift, GPS Gauss-Markov error, VO
    scale) off, and the barometer's sigma the one these tests and the bench were set with."""
    return load_ekf_config(
        {
            "imu": {
                "gyroscope_noise_density": sc.gyroscope_noise_density,
                "gyroscope_random_walk": sc.gyroscope_random_walk,
                "accelerometer_noise_density": sc.accelerometer_noise_density,
                "accelerometer_random_walk": sc.accelerometer_random_walk,
            },
            "init": {"heading_deg": float(np.degrees(sc.heading_rad))},
            "gps": {"t_bg_m": list(sc.t_bg_m), "bias_state": False},
            "baro": {"bias_state": False, "sigma_m": 0.5},
            "vo": {"T_bc": [list(r) for r in sc.T_bc], "scale_state": False},
        }
    )


def bench(duration_s: float = 720.0, seed: int = 0, rates: str = "harness") -> dict[str, float]:
    """Run the EKF over a synthetic flight at the named ``RATES``; the timing dict of ``run_estimator`` and counts."""
    if rates not in RATES:
        raise ValueError(f"rates: {rates!r} is not one of {sorted(RATES)}")
    sc = SyntheticConfig(duration_s=duration_s, seed=seed, **RATES[rates])
    flight = generate(sc)
    result = run_estimator(flight.records, matching_config(sc))
    out = dict(result.timing)
    out["imu_samples"] = float(result.track.t_s.size)
    out["reintegrated_steps"] = float(result.counters.get("reintegrated_steps", 0))
    return out


def _print(rates: str, out: dict[str, float], duration_s: float, seed: int) -> None:
    r = RATES[rates]
    print(
        f"EKF, {rates} rates (IMU {r['imu_rate_hz']:g} Hz, GPS {r['gps_rate_hz']:g} Hz + {r['gps_latency_s']:g} s, "
        f"baro {r['baro_rate_hz']:g} Hz, VO {r['vo_rate_hz']:g} Hz + {r['vo_latency_s']:g} s): "
        f"{out['imu_samples']:.0f} IMU samples, {duration_s:.0f} s synthetic flight, seed {seed}"
    )
    print(f"  thread CPU per IMU sample incl. updates, mean        {out['cpu_us_per_imu_mean']:8.1f} us")
    print(f"  thread CPU per IMU sample incl. updates, median/1 s  {out['cpu_us_per_imu_median']:8.1f} us")
    print(f"  wall: propagation per IMU sample, median             {out['imu_us_median']:8.1f} us")
    print(f"  wall: per IMU sample incl. updates, median/1 s       {out['us_per_imu_median']:8.1f} us")
    print(f"  wall: per IMU sample incl. updates, mean             {out['us_per_imu_mean']:8.1f} us")
    for sensor in ("gps", "baro", "vo"):
        key = f"{sensor}_update_us_median"
        if key in out:
            print(f"  wall: {sensor:4s} update (incl. re-integration), median {out[key]:8.1f} us")
    per_sample = out["reintegrated_steps"] / out["imu_samples"]
    print(f"  re-integrated IMU steps per IMU sample               {per_sample:8.2f}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m estimator.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=720.0, help="synthetic flight length [s] (default 720)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--rates", nargs="+", choices=sorted(RATES), default=sorted(RATES), help="sensor rate sets (default: all)"
    )
    parser.add_argument("--json", action="store_true", help="print the timing dicts as JSON, keyed by rate set")
    args = parser.parse_args(argv)
    if args.duration < 5.0:
        parser.error("--duration must be at least 5 s (alignment and a few updates)")
    results = {rates: bench(args.duration, args.seed, rates) for rates in args.rates}
    if args.json:
        print(json.dumps(results, indent=2))
        return 0
    for rates, out in results.items():
        _print(rates, out, args.duration, args.seed)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
