"""IMU model: accelerometer and gyro at the IMU site, body FRD, 100 Hz (paper Sec. 5.1).

Measurement model (paper Eq. 15, with the sign fixed in DESIGN.md §5: f_b = R_wb^T (a_w - g_w)):

    omega_m = avg( sat( T_g (omega + v_g) + b_g + n_g ) ),   a_m = avg( sat( T_a (f_b + v_a) + b_a + n_a ) )

evaluated at physics rate and averaged over each IMU interval (a real IMU's anti-alias/decimation filter;
the sample is stamped at the end of its interval). ``v`` is motor vibration (:mod:`.vibration`), ``T = I +
diag(s) + M`` holds the scale-factor errors ``s`` and the axis misalignment ``M`` (off-diagonal), ``n`` is
white noise with sigma = noise_density * sqrt(physics_rate) at physics rate (noise_density * sqrt(imu_rate)
after averaging), ``sat`` clips at the measurement range (ADC saturation precedes the digital filter). The
bias is the turn-on bias plus a random walk at IMU rate, b_dot = r (paper Eq. 17), held over each interval.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from measurements import ImuSample
from sim_world.sensors.processes import random_walk
from sim_world.sensors.vibration import VibrationConfig, simulate_vibration
from sim_world.truth import PhysicsTrace

_POS = {"range": (0.0, None)}


@dataclass(frozen=True)
class ImuConfig:
    """IMU error parameters, SI units, Kalibr noise names; the values live in ``presets/imu.yaml``."""

    rate_hz: float = field(metadata={"range": (1.0, 10000.0)})
    gyroscope_noise_density: float = field(metadata=_POS)  # rad/s/sqrt(Hz)
    gyroscope_random_walk: float = field(metadata=_POS)  # rad/s^2/sqrt(Hz)
    accelerometer_noise_density: float = field(metadata=_POS)  # m/s^2/sqrt(Hz)
    accelerometer_random_walk: float = field(metadata=_POS)  # m/s^3/sqrt(Hz)
    gyroscope_turn_on_bias_sigma_rad_s: float = field(metadata=_POS)  # 1-sigma per axis
    accelerometer_turn_on_bias_sigma_m_s2: float = field(metadata=_POS)
    gyroscope_scale_factor_sigma: float = field(metadata=_POS)  # fraction, 1-sigma
    accelerometer_scale_factor_sigma: float = field(metadata=_POS)
    gyroscope_misalignment_sigma_rad: float = field(metadata=_POS)  # per off-diagonal term
    accelerometer_misalignment_sigma_rad: float = field(metadata=_POS)
    gyroscope_range_rad_s: float = field(metadata={"range": (1e-3, None)})  # saturation, +-
    accelerometer_range_m_s2: float = field(metadata={"range": (1e-3, None)})
    vibration: VibrationConfig = field(default_factory=VibrationConfig)


@dataclass(frozen=True)
class ImuErrors:
    """The constant errors drawn for one flight (true values, for tests and diagnostics)."""

    T_gyro: np.ndarray  # (3, 3) I + scale + misalignment
    T_accel: np.ndarray  # (3, 3)
    b_g0_rad_s: np.ndarray  # (3,) turn-on bias
    b_a0_m_s2: np.ndarray  # (3,)


@dataclass(frozen=True)
class ImuStream:
    """IMU output at IMU times, with the true biases at those times."""

    t_s: np.ndarray  # (K,) end of each averaging interval
    gyro_b_rad_s: np.ndarray  # (K, 3)
    accel_b_m_s2: np.ndarray  # (K, 3)
    b_g_rad_s: np.ndarray  # (K, 3) true gyro bias
    b_a_m_s2: np.ndarray  # (K, 3) true accelerometer bias
    errors: ImuErrors

    @cached_property
    def samples(self) -> list[ImuSample]:
        """The measurement records, time-ordered."""
        return [
            ImuSample(float(t), g, a) for t, g, a in zip(self.t_s, self.gyro_b_rad_s, self.accel_b_m_s2, strict=True)
        ]

    def __len__(self) -> int:
        return int(self.t_s.shape[0])


def decimation_factor(dt_s: float, rate_hz: float) -> int:
    """Physics steps per IMU sample; the physics rate must be an integer multiple of the IMU rate."""
    ratio = 1.0 / (dt_s * rate_hz)
    n = round(ratio)
    if n < 1 or abs(ratio - n) > 1e-6 * ratio:
        raise ValueError(f"imu.rate_hz: {rate_hz} Hz does not divide the physics rate {1.0 / dt_s:g} Hz")
    return n


def _axis_error_matrix(scale_sigma: float, misalignment_sigma: float, rng: np.random.Generator) -> np.ndarray:
    M = rng.standard_normal((3, 3)) * misalignment_sigma
    np.fill_diagonal(M, rng.standard_normal(3) * scale_sigma)
    return np.eye(3) + M


class ImuModel:
    """Simulates one IMU at ``config.rate_hz`` from a physics trace; zero latency (hardware-triggered)."""

    latency_s = 0.0

    def __init__(self, config: ImuConfig) -> None:
        self.config = config

    def simulate(self, trace: PhysicsTrace, rng: np.random.Generator) -> ImuStream:
        """IMU samples for the whole trace; the first sample ends one IMU period after ``trace.t_s[0]``.

        ``rng`` is split into independent children for the constant errors, bias walk, white noise and
        vibration, so that turning one error source off leaves the others' values unchanged.
        """
        cfg = self.config
        n = decimation_factor(trace.dt_s, cfg.rate_hz)
        k = (len(trace) - 1) // n
        if k < 1:
            raise ValueError(f"imu: trace of {len(trace)} steps is shorter than one IMU period")
        rng_const, rng_walk, rng_noise, rng_vib = rng.spawn(4)
        errors = ImuErrors(
            T_gyro=_axis_error_matrix(
                cfg.gyroscope_scale_factor_sigma, cfg.gyroscope_misalignment_sigma_rad, rng_const
            ),
            T_accel=_axis_error_matrix(
                cfg.accelerometer_scale_factor_sigma, cfg.accelerometer_misalignment_sigma_rad, rng_const
            ),
            b_g0_rad_s=rng_const.standard_normal(3) * cfg.gyroscope_turn_on_bias_sigma_rad_s,
            b_a0_m_s2=rng_const.standard_normal(3) * cfg.accelerometer_turn_on_bias_sigma_m_s2,
        )
        dt_imu = n * trace.dt_s
        b_g = errors.b_g0_rad_s + random_walk(k, dt_imu, cfg.gyroscope_random_walk, rng_walk)
        b_a = errors.b_a0_m_s2 + random_walk(k, dt_imu, cfg.accelerometer_random_walk, rng_walk)

        used = slice(1, 1 + k * n)  # physics samples (t_k - dt_imu, t_k] for IMU sample k
        vib_g, vib_a = simulate_vibration(trace.rotor_speed_rad_s[used], trace.dt_s, cfg.vibration, rng_vib)
        root_rate = np.sqrt(1.0 / trace.dt_s)
        gyro = self._sense(
            trace.omega_b_rad_s[used] + vib_g,
            errors.T_gyro,
            b_g,
            rng_noise.standard_normal((k * n, 3)) * (cfg.gyroscope_noise_density * root_rate),
            cfg.gyroscope_range_rad_s,
            n,
        )
        accel = self._sense(
            trace.f_b_m_s2[used] + vib_a,
            errors.T_accel,
            b_a,
            rng_noise.standard_normal((k * n, 3)) * (cfg.accelerometer_noise_density * root_rate),
            cfg.accelerometer_range_m_s2,
            n,
        )
        return ImuStream(trace.t_s[n : 1 + k * n : n].copy(), gyro, accel, b_g, b_a, errors)

    @staticmethod
    def _sense(x: np.ndarray, T: np.ndarray, bias: np.ndarray, noise: np.ndarray, limit: float, n: int) -> np.ndarray:
        """Axis errors, held bias and white noise at physics rate, clip, then average blocks of ``n``."""
        raw = x @ T.T + np.repeat(bias, n, axis=0) + noise
        np.clip(raw, -limit, limit, out=raw)
        return raw.reshape(-1, n, 3).mean(axis=1)
