"""Camera frame times on the IMU clock and the ground-truth IMU poses at those times."""

from __future__ import annotations

import numpy as np

from measurements import GroundTruthTrack
from measurements.so3 import exp, log, project
from sim_world.render.config import CameraConfig


def frame_times(cam: CameraConfig, t_end_s: float, t_start_s: float = 0.0) -> np.ndarray:
    """Hardware-triggered frame times k / rate_hz (k integer) in [t_start_s, t_end_s]."""
    if t_end_s < t_start_s:
        raise ValueError(f"t_end_s={t_end_s} is before t_start_s={t_start_s}")
    k0, k1 = np.ceil(t_start_s * cam.rate_hz - 1e-9), np.floor(t_end_s * cam.rate_hz + 1e-9)
    return np.arange(k0, k1 + 1) / cam.rate_hz


def poses_at(track: GroundTruthTrack, times_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(p_w (N, 3), R_wb (N, 3, 3), v_w (N, 3), omega_b (N, 3)) at ``times_s``, interpolated in the track:
    linear in position, velocity and rate; geodesic in rotation, R = R_0 exp(s log(R_0^T R_1))."""
    t = np.asarray(times_s, float)
    if t.size and (t.min() < track.t_s[0] or t.max() > track.t_s[-1]):
        raise ValueError(
            f"frame times [{t.min()}, {t.max()}] s fall outside the ground truth [{track.t_s[0]}, {track.t_s[-1]}] s"
        )
    i = np.clip(np.searchsorted(track.t_s, t, side="right") - 1, 0, len(track.t_s) - 2)
    span = track.t_s[i + 1] - track.t_s[i]
    s = ((t - track.t_s[i]) / span)[:, None]

    def lerp(a: np.ndarray) -> np.ndarray:
        return (1.0 - s) * a[i] + s * a[i + 1]

    R = np.stack(
        [
            project(track.R_wb[k] @ exp(sk * log(track.R_wb[k].T @ track.R_wb[k + 1])))
            for k, sk in zip(i, s[:, 0], strict=True)
        ]
    ).reshape(-1, 3, 3)
    return lerp(track.p_wb_m), R, lerp(track.v_w_m_s), lerp(track.omega_b_rad_s)
