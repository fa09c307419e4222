"""Barometer model at 7 Hz (paper Sec. 5.1): ISA static pressure at the true height, plus errors.

p_m = p_ISA(h0 + z_w) + n + d + events, with white noise n, a slow first-order Gauss-Markov drift d
(weather and temperature drift), and the scripted ``baro_offset`` / ``baro_spike`` events, all in pascals
(about -12 Pa per metre near sea level). The estimator inverts it to a height (paper Eq. 41).
``origin_height_m`` is the height of the world origin in the ISA's sense (above mean sea level).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from measurements import BaroSample
from measurements.atmosphere import pressure_pa_from_height_m, temperature_k_from_height_m
from sim_world.sensors.events import BaroOffset, BaroSpike, Event, of_type
from sim_world.sensors.processes import gauss_markov
from sim_world.sensors.sampling import clock_times
from sim_world.truth import PhysicsTrace

_POS = {"range": (0.0, None)}


@dataclass(frozen=True)
class BaroConfig:
    """Barometer error parameters (1-sigma, pascals and kelvin); values in ``presets/baro.yaml``."""

    rate_hz: float = field(metadata={"range": (0.1, 1000.0)})
    latency_s: float = field(metadata={"range": (0.0, 5.0)})
    white_sigma_pa: float = field(metadata=_POS)
    drift_sigma_pa: float = field(metadata=_POS)
    drift_tau_s: float = field(metadata={"range": (1e-3, None)})
    temperature_sigma_k: float = field(metadata=_POS)


class BaroModel:
    """Simulates the barometer at ``config.rate_hz``."""

    def __init__(self, config: BaroConfig) -> None:
        self.config = config
        self.latency_s = config.latency_s

    def simulate(
        self, trace: PhysicsTrace, events: Sequence[Event], rng: np.random.Generator, origin_height_m: float
    ) -> list[BaroSample]:
        """Samples at times k / rate_hz inside the trace."""
        cfg = self.config
        t = clock_times(trace, cfg.rate_hz)
        h_m = origin_height_m + np.interp(t, trace.t_s, trace.p_w_m[:, 2])
        m = t.shape[0]
        drift = gauss_markov(m, 1.0 / cfg.rate_hz, cfg.drift_sigma_pa, cfg.drift_tau_s, rng, dim=1)[:, 0]
        white = rng.standard_normal(m) * cfg.white_sigma_pa
        temp_noise = rng.standard_normal(m) * cfg.temperature_sigma_k
        spike_draw = rng.uniform(size=m)
        spike_sign = rng.choice([-1.0, 1.0], size=m)

        p_pa = pressure_pa_from_height_m(h_m) + drift + white
        for ev in of_type(events, BaroOffset):
            p_pa = p_pa + np.where(ev.active(t), ev.offset_pa, 0.0)
        for ev in of_type(events, BaroSpike):
            hit = ev.active(t) & (spike_draw < ev.probability)
            p_pa = p_pa + np.where(hit, spike_sign * ev.amplitude_pa, 0.0)
        temp_k = temperature_k_from_height_m(h_m) + temp_noise
        return [
            BaroSample(float(t[i]), float(t[i] + cfg.latency_s), float(p_pa[i]), float(temp_k[i])) for i in range(m)
        ]
