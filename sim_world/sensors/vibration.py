"""Motor vibration seen by a soft-mounted IMU, generated at physics rate (before the IMU's averaging).

Each rotor i contributes sinusoids at integer multiples ``h`` of its rotation frequency (1x: imbalance, 2x:
blade pass of a two-blade propeller), with phase h * integral(|Omega_i| dt) + psi, plus broadband noise. Every
amplitude scales with (Omega_i / Omega_hover)^2 (aerodynamic and imbalance forces go with speed squared), so
there is none while the rotors are stopped. The configured RMS is per axis, all rotors together, at hover;
rotors at exactly equal speeds add coherently (random relative phases), so that RMS is then the expectation.
The paper (Sec. 5.4) names this vibration as the cause of the fast drift without VO. Components above the
physics Nyquist frequency fold at physics rate; keep the physics rate above twice the highest harmonic.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from measurements.config import ConfigError

_POS = {"range": (0.0, None)}


@dataclass(frozen=True)
class VibrationConfig:
    """Vibration at hover speed, per axis RMS, before averaging."""

    accel_rms_m_s2: float = field(default=1.0, metadata=_POS)
    gyro_rms_rad_s: float = field(default=0.02, metadata=_POS)
    # Hover speed of the harness quadrotor (2.5 kg, k_f = 1.3e-5 N s^2: sqrt(m g / (4 k_f)) = 687 rad/s).
    hover_rotor_speed_rad_s: float = field(default=687.0, metadata={"range": (1.0, None)})
    harmonic_orders: tuple[int, ...] = (1, 2)  # multiples of the rotor rotation frequency
    harmonic_power_fractions: tuple[float, ...] = (0.6, 0.4)  # split of the tonal power between the orders
    broadband_power_fraction: float = field(default=0.3, metadata={"range": (0.0, 1.0)})

    def __post_init__(self) -> None:
        if len(self.harmonic_orders) != len(self.harmonic_power_fractions):
            raise ConfigError("vibration.harmonic_power_fractions: needs one entry per harmonic_orders entry")
        if any(f < 0 for f in self.harmonic_power_fractions) or sum(self.harmonic_power_fractions) <= 0:
            raise ConfigError("vibration.harmonic_power_fractions: must be non-negative with a positive sum")
        if any(h < 1 for h in self.harmonic_orders):
            raise ConfigError("vibration.harmonic_orders: orders must be positive integers")


def rotor_phase_rad(rotor_speed_rad_s: np.ndarray, dt_s: float) -> np.ndarray:
    """(N, R) rotor angles: the integral of |Omega| (trapezoidal), starting at 0."""
    speed = np.abs(rotor_speed_rad_s)
    steps = 0.5 * (speed[1:] + speed[:-1]) * dt_s
    return np.vstack([np.zeros((1, speed.shape[1])), np.cumsum(steps, axis=0)])


def simulate_vibration(
    rotor_speed_rad_s: np.ndarray, dt_s: float, config: VibrationConfig, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """(gyro_rad_s, accel_m_s2) vibration arrays of shape (N, 3) at physics rate."""
    n, n_rotors = rotor_speed_rad_s.shape
    gain = (rotor_speed_rad_s / config.hover_rotor_speed_rad_s) ** 2  # (N, R)
    phase = rotor_phase_rad(rotor_speed_rad_s, dt_s)
    tonal = 1.0 - config.broadband_power_fraction
    fractions = np.asarray(config.harmonic_power_fractions, dtype=float)
    fractions = fractions / fractions.sum()
    # Per (order, rotor) unit sinusoid power is 1/2, so amplitude sqrt(2 * P / R) gives power P over R rotors.
    amp_unit = np.sqrt(2.0 * tonal * fractions / n_rotors)  # (H,)
    out = []
    for rms in (config.gyro_rms_rad_s, config.accel_rms_m_s2):
        signal = np.zeros((n, 3))
        for order, amp in zip(config.harmonic_orders, amp_unit, strict=True):
            psi = rng.uniform(0.0, 2.0 * np.pi, size=(n_rotors, 3))
            s, c = np.sin(order * phase), np.cos(order * phase)  # (N, R)
            # sin(h phi + psi) = sin(h phi) cos(psi) + cos(h phi) sin(psi)
            signal += ((gain * s) @ np.cos(psi) + (gain * c) @ np.sin(psi)) * (amp * rms)
        broadband_gain = np.sqrt(np.mean(gain**2, axis=1))[:, None]
        signal += rng.standard_normal((n, 3)) * broadband_gain * (rms * np.sqrt(config.broadband_power_fraction))
        out.append(signal)
    return out[0], out[1]
