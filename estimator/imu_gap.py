"""The IMU-gap policy: a run of missing (or rejected) IMU samples is bridged by holding the sample after the
gap, with the covariance grown for what the hold does not know.

Over a gap of length T the held rate and specific force differ from the true ones by an unknown, roughly
constant error (the vehicle manoeuvres meanwhile): sigma_w for the rate, sigma_f for the specific force
(``ImuNoiseConfig.gap_gyro_sigma_rad_s`` / ``gap_accel_sigma_m_s2``). A constant error e held for T gives
an attitude (velocity) error e T, variance sigma^2 T^2; white noise of density n gives n^2 T. The gap is
therefore propagated (Eq. 29, the usual sub-steps) with the densities

    n_gap^2 = n^2 + sigma^2 T,

which matches sigma^2 T^2 at the gap's end and adds nothing for T -> 0 (PX4 EKF2 bridges IMU dropouts of up
to about a second in the same spirit). Gaps up to ``max_gap_s`` are counted as ``imu_gap``, longer ones as
``imu_gap_long`` (bridged all the same, and reported by the runner).
"""

from __future__ import annotations

import math
from dataclasses import replace

from estimator.config import ImuNoiseConfig


def gap_noise(imu: ImuNoiseConfig, gap_s: float) -> ImuNoiseConfig:
    """The IMU noise to propagate a gap of ``gap_s`` seconds with (densities grown as in the module doc)."""
    return replace(
        imu,
        gyroscope_noise_density=math.hypot(imu.gyroscope_noise_density, imu.gap_gyro_sigma_rad_s * math.sqrt(gap_s)),
        accelerometer_noise_density=math.hypot(
            imu.accelerometer_noise_density, imu.gap_accel_sigma_m_s2 * math.sqrt(gap_s)
        ),
    )


def gap_counter(imu: ImuNoiseConfig, gap_s: float) -> str:
    """The counter of a bridged gap: ``imu_gap`` up to ``max_gap_s``, ``imu_gap_long`` beyond."""
    return "imu_gap" if gap_s <= imu.max_gap_s else "imu_gap_long"
