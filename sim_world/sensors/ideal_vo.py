"""Ideal visual odometry for the ``ekf_ideal_vo`` variants: true relative camera poses plus modelled errors.

Between consecutive camera frames (times k / rate_hz on the IMU clock) the true relative pose of the left
camera, T_c0c1 = T_wc0^-1 T_wc1 with T_wc = T_wb T_bc, is corrupted as

    p = (1 + s(t1)) p_true + n_p,    R = R_true exp([b(t1) (t1 - t0) + n_theta]x)

(right-multiplied, the RelativePose convention that paper Eq. 35 compares against), with the per-frame noise
n_p ~ N(0, sigma_t^2 I), sigma_t = hypot(fraction * |p_true|, floor + per_height * h), h the camera's height
above the take-off point at t1 (a stereo VO's translation error grows with the range to the ground), and
n_theta ~ N(0, sigma_r^2 I). The record's covariance is exactly that per-frame part. The drift terms are what
a real VO does not state: a scale error s(t) = sigma_s(h) z(t), sigma_s(h) = scale_sigma + per_height * h,
z a unit first-order Gauss-Markov process (correlation time scale_tau_s), and a rotation drift rate b(t), a
3-axis Gauss-Markov process in the camera frame (rotation_drift_sigma_rad_s, rotation_drift_tau_s), both
sampled at every clock tick of the camera on their own draws. With the drift zero and per_height zero (preset
``long_range_stereo``) it is the ceiling of what a VO with this stated noise can give; preset
``long_range_stereo_measured`` takes every parameter from the real VO (``python -m scenarios.vo_statistics``).
Frames inside a ``camera_blackout`` are skipped and each frame in a ``camera_drop`` window is dropped with
its probability; a relative pose then spans the gap, as a tracking VO would.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from measurements import RelativePose
from sim_world.sensors.events import CameraBlackout, CameraDrop, Event, of_type
from sim_world.sensors.processes import gauss_markov
from sim_world.sensors.sampling import clock_times, kinematics_at
from sim_world.truth import PhysicsTrace

_POS = {"range": (0.0, None)}


@dataclass(frozen=True)
class IdealVoConfig:
    """Noise of the ideal VO (1-sigma); values in ``presets/ideal_vo.yaml``."""

    rate_hz: float = field(metadata={"range": (0.1, 1000.0)})
    latency_s: float = field(metadata={"range": (0.0, 5.0)})
    translation_sigma_fraction: float = field(metadata=_POS)  # of the distance travelled between frames
    translation_sigma_floor_m: float = field(metadata=_POS)
    rotation_sigma_rad: float = field(metadata=_POS)
    # drift and height dependence (what the white-noise ceiling leaves out; 0: off)
    translation_sigma_per_height: float = field(default=0.0, metadata=_POS)  # m of sigma per m above take-off
    scale_sigma: float = field(default=0.0, metadata=_POS)  # 1-sigma scale error s, at the take-off height
    scale_sigma_per_height: float = field(default=0.0, metadata=_POS)  # per m above take-off
    scale_tau_s: float = field(default=60.0, metadata={"range": (0.01, 1e6)})
    rotation_drift_sigma_rad_s: float = field(default=0.0, metadata=_POS)  # 1-sigma per axis, camera frame
    rotation_drift_tau_s: float = field(default=60.0, metadata={"range": (0.01, 1e6)})

    @property
    def drifts(self) -> bool:
        """True when the scale or rotation drift is on (else no draws are made for them)."""
        return self.scale_sigma > 0 or self.scale_sigma_per_height > 0 or self.rotation_drift_sigma_rad_s > 0


class IdealVoModel:
    """Generates ``RelativePose`` records with mode "ideal"."""

    def __init__(self, config: IdealVoConfig) -> None:
        self.config = config

    def simulate(
        self, trace: PhysicsTrace, T_bc: np.ndarray, rng: np.random.Generator, events: Sequence[Event] = ()
    ) -> list[RelativePose]:
        """Relative poses between consecutive kept frames."""
        cfg = self.config
        t = clock_times(trace, cfg.rate_hz)
        keep = np.ones(t.shape[0], dtype=bool)
        drop_draw = rng.uniform(size=t.shape[0])
        for ev in of_type(events, CameraBlackout):
            keep &= ~ev.active(t)
        for ev in of_type(events, CameraDrop):
            keep &= ~(ev.active(t) & (drop_draw < ev.probability))
        tick = np.flatnonzero(keep)
        t = t[keep]
        kin = kinematics_at(trace, t)
        R_wc = kin.R_wb @ T_bc[:3, :3]
        p_wc = kin.p_w_m + kin.R_wb @ T_bc[:3, 3]
        R_c0c1 = np.einsum("nji,njk->nik", R_wc[:-1], R_wc[1:])
        p_c0c1 = np.einsum("nji,nj->ni", R_wc[:-1], p_wc[1:] - p_wc[:-1])
        m = R_c0c1.shape[0]
        height_m = np.maximum(p_wc[1:, 2], 0.0)
        sigma_t = np.hypot(
            cfg.translation_sigma_fraction * np.linalg.norm(p_c0c1, axis=1),
            cfg.translation_sigma_floor_m + cfg.translation_sigma_per_height * height_m,
        )
        n_p = rng.standard_normal((m, 3)) * sigma_t[:, None]
        n_theta = rng.standard_normal((m, 3)) * cfg.rotation_sigma_rad
        p_meas = p_c0c1 + n_p
        if cfg.drifts:  # drawn after the white noise: a preset without drift keeps its bytes
            scale, rate = self._drift(tick, rng)
            p_meas += (cfg.scale_sigma + cfg.scale_sigma_per_height * height_m)[:, None] * scale[1:, None] * p_c0c1
            n_theta = n_theta + rate[1:] * np.diff(t)[:, None]
        R_noisy = R_c0c1 @ Rotation.from_rotvec(n_theta).as_matrix()
        out = []
        for i in range(m):
            cov = np.diag([sigma_t[i] ** 2] * 3 + [cfg.rotation_sigma_rad**2] * 3)
            out.append(
                RelativePose(
                    t_from_s=float(t[i]),
                    t_to_s=float(t[i + 1]),
                    R_c0c1=R_noisy[i],
                    p_c0c1_m=p_meas[i],
                    cov=cov,
                    t_arrival_s=float(t[i + 1] + cfg.latency_s),
                    mode="ideal",
                )
            )
        return out

    def _drift(self, tick: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """Unit scale process z (n,) and rotation drift rate b (n, 3) [rad/s] at the kept clock ticks ``tick``,
        run over every tick of the camera clock (Gauss-Markov, exact discretisation)."""
        cfg, n, dt = self.config, int(tick[-1]) + 1 if tick.size else 0, 1.0 / self.config.rate_hz
        z = gauss_markov(n, dt, 1.0, cfg.scale_tau_s, rng, dim=1)[:, 0]
        b = gauss_markov(n, dt, cfg.rotation_drift_sigma_rad_s, cfg.rotation_drift_tau_s, rng)
        return z[tick], b[tick]
