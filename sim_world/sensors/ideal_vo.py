"""Ideal visual odometry for the ``ekf_ideal_vo`` variant: true relative camera poses plus stated noise.

Between consecutive camera frames (times k / rate_hz on the IMU clock) the true relative pose of the left
camera, T_c0c1 = T_wc0^-1 T_wc1 with T_wc = T_wb T_bc, is corrupted as p = p_true + n_p and
R = R_true exp([n_theta]x) (right-multiplied, the RelativePose convention that paper Eq. 35 compares
against), n_p ~ N(0, sigma_t^2 I) with sigma_t = hypot(fraction * |p_true|, floor), n_theta ~ N(0, sigma_r^2 I),
and the record's covariance is exactly that: the ceiling of what a VO with this stated noise can give.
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
        t = t[keep]
        kin = kinematics_at(trace, t)
        R_wc = kin.R_wb @ T_bc[:3, :3]
        p_wc = kin.p_w_m + kin.R_wb @ T_bc[:3, 3]
        R_c0c1 = np.einsum("nji,njk->nik", R_wc[:-1], R_wc[1:])
        p_c0c1 = np.einsum("nji,nj->ni", R_wc[:-1], p_wc[1:] - p_wc[:-1])
        m = R_c0c1.shape[0]
        sigma_t = np.hypot(
            cfg.translation_sigma_fraction * np.linalg.norm(p_c0c1, axis=1), cfg.translation_sigma_floor_m
        )
        n_p = rng.standard_normal((m, 3)) * sigma_t[:, None]
        n_theta = rng.standard_normal((m, 3)) * cfg.rotation_sigma_rad
        R_noisy = R_c0c1 @ Rotation.from_rotvec(n_theta).as_matrix()
        out = []
        for i in range(m):
            cov = np.diag([sigma_t[i] ** 2] * 3 + [cfg.rotation_sigma_rad**2] * 3)
            out.append(
                RelativePose(
                    t_from_s=float(t[i]),
                    t_to_s=float(t[i + 1]),
                    R_c0c1=R_noisy[i],
                    p_c0c1_m=p_c0c1[i] + n_p[i],
                    cov=cov,
                    t_arrival_s=float(t[i + 1] + cfg.latency_s),
                    mode="ideal",
                )
            )
        return out
