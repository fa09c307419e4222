"""GPS receiver model: antenna fixes at 4 Hz (paper Sec. 5.1), WGS84 position and NED velocity.

The antenna sits at ``t_bg_m`` in the body frame (the paper's t_ig, Eq. 39): p_g = p_w + R_wb t_bg,
v_g = v_w + R_wb (omega_b x t_bg). Position error per world axis = white + first-order Gauss-Markov
(correlation time of minutes, as the slowly wandering error of a standalone receiver); velocity error white.
The receiver's reported accuracy is the 1-sigma of that error model, so it matches the true spread.
Events: ``gps_outage`` (no fixes delivered; the receiver's fixes of those times are kept apart as the
scoring reference, :meth:`GpsModel.simulate_receiver`), ``gps_degraded`` (all errors and reported
accuracies scaled, fewer satellites), ``gps_multipath`` (a position offset, reported accuracy unchanged).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from measurements import GpsFix
from sim_world.sensors.events import Event, GpsDegraded, GpsMultipath, GpsOutage, of_type
from sim_world.sensors.geodetic import GeodeticOrigin, world_to_geodetic, world_velocity_to_local_ned
from sim_world.sensors.processes import gauss_markov
from sim_world.sensors.sampling import clock_times, kinematics_at
from sim_world.truth import PhysicsTrace

_POS = {"range": (0.0, None)}


@dataclass(frozen=True)
class GpsConfig:
    """GPS error parameters (1-sigma per axis, metres and seconds); values in ``presets/gps.yaml``."""

    rate_hz: float = field(metadata={"range": (0.1, 100.0)})
    latency_s: float = field(metadata={"range": (0.0, 5.0)})
    t_bg_m: tuple[float, float, float]  # antenna in body FRD
    white_sigma_horizontal_m: float = field(metadata=_POS)
    white_sigma_vertical_m: float = field(metadata=_POS)
    markov_sigma_horizontal_m: float = field(metadata=_POS)
    markov_sigma_vertical_m: float = field(metadata=_POS)
    markov_tau_s: float = field(metadata={"range": (1e-3, None)})
    velocity_sigma_m_s: float = field(metadata=_POS)  # per axis, north/east/down
    num_sats: int = field(metadata={"range": (4, 40)})

    @property
    def h_acc_m(self) -> float:
        """Nominal reported horizontal accuracy: the total horizontal 1-sigma per axis."""
        return float(np.hypot(self.white_sigma_horizontal_m, self.markov_sigma_horizontal_m))

    @property
    def v_acc_m(self) -> float:
        return float(np.hypot(self.white_sigma_vertical_m, self.markov_sigma_vertical_m))


class GpsModel:
    """Simulates the receiver at ``config.rate_hz``; fixes arrive ``config.latency_s`` after their time."""

    def __init__(self, config: GpsConfig) -> None:
        self.config = config
        self.latency_s = config.latency_s

    def simulate(
        self, trace: PhysicsTrace, events: Sequence[Event], rng: np.random.Generator, origin: GeodeticOrigin
    ) -> list[GpsFix]:
        """Fixes at times k / rate_hz inside the trace, except inside ``gps_outage`` windows."""
        fixes, withheld = self.simulate_receiver(trace, events, rng, origin)
        return [f for f, w in zip(fixes, withheld, strict=True) if not w]

    def simulate_receiver(
        self, trace: PhysicsTrace, events: Sequence[Event], rng: np.random.Generator, origin: GeodeticOrigin
    ) -> tuple[list[GpsFix], np.ndarray]:
        """Every fix the receiver computes (outages included) and a mask of those a ``gps_outage`` withholds
        from the estimator. The paper scored against such fixes (Fig. 13: GPS minus its value at take-off)."""
        cfg = self.config
        t = clock_times(trace, cfg.rate_hz)
        kin = kinematics_at(trace, t)
        t_bg = np.asarray(cfg.t_bg_m)
        p_g_w = kin.p_w_m + kin.R_wb @ t_bg
        v_g_w = kin.v_w_m_s + np.einsum("nij,nj->ni", kin.R_wb, np.cross(kin.omega_b_rad_s, t_bg))

        # Draw the whole error history first, so that events never shift the noise of other times.
        m, dt = t.shape[0], 1.0 / cfg.rate_hz
        white_sigma = np.array([cfg.white_sigma_horizontal_m] * 2 + [cfg.white_sigma_vertical_m])
        markov = np.column_stack(
            [
                gauss_markov(m, dt, s, cfg.markov_tau_s, rng, dim=1)[:, 0]
                for s in (cfg.markov_sigma_horizontal_m, cfg.markov_sigma_horizontal_m, cfg.markov_sigma_vertical_m)
            ]
        )
        err_p_w = markov + rng.standard_normal((m, 3)) * white_sigma
        err_v_n = rng.standard_normal((m, 3)) * cfg.velocity_sigma_m_s

        scale = np.ones(m)
        sats = np.full(m, cfg.num_sats)
        offset_w = np.zeros((m, 3))
        withheld = np.zeros(m, dtype=bool)
        for ev in of_type(events, GpsDegraded):
            on = ev.active(t)
            scale[on] *= ev.error_scale
            sats[on] = np.minimum(sats[on], ev.num_sats)
        for ev in of_type(events, GpsMultipath):
            offset_w[ev.active(t)] += np.asarray(ev.offset_enu_m)
        for ev in of_type(events, GpsOutage):
            withheld |= ev.active(t)

        lat, lon, h = world_to_geodetic(p_g_w + err_p_w * scale[:, None] + offset_w, origin)
        v_n = world_velocity_to_local_ned(v_g_w, origin, lat, lon) + err_v_n * scale[:, None]
        fixes = [
            GpsFix(
                t_s=float(t[i]),
                t_arrival_s=float(t[i] + cfg.latency_s),
                lat_deg=float(lat[i]),
                lon_deg=float(lon[i]),
                height_m=float(h[i]),
                v_ned_m_s=v_n[i],
                h_acc_m=cfg.h_acc_m * float(scale[i]),
                v_acc_m=cfg.v_acc_m * float(scale[i]),
                num_sats=int(sats[i]),
                speed_acc_m_s=cfg.velocity_sigma_m_s * float(scale[i]),
            )
            for i in range(m)
        ]
        return fixes, withheld
