"""The ``vo_only`` variant: chain the VO's consecutive relative poses into a trajectory.

The prior handed to the VO is the caller's choice: ``None`` (pure vision; the VO predicts with a
constant-velocity model that guides matching only), or ``gyro_prior`` (rotation from integrating the
gyro, translation unconstrained), which is what the ``vo_only`` variant uses: no accelerometer, GPS or
barometer information enters the trajectory.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from estimator.odometry import FrameOdometry
from measurements import ImuSample, RelativePose, StereoFrame, so3

UNKNOWN_TRANSLATION_VAR_M2 = 1e6  # "no information" on translation in a gyro-only prior


@dataclass(frozen=True, slots=True)
class VoTrajectory:
    """Chained VO output, one row per frame; poses of the left camera in the caller's world frame."""

    t_s: np.ndarray  # (N,)
    T_wc: np.ndarray  # (N, 4, 4)
    valid: np.ndarray  # (N,) False where the VO returned None (pose extrapolated at constant velocity)
    relative: list[RelativePose | None]

    def body_poses(self, T_bc: np.ndarray) -> np.ndarray:
        """(N, 4, 4) body (IMU) poses T_wb = T_wc T_bc^-1."""
        return self.T_wc @ np.linalg.inv(T_bc)


def run_vo_only(
    frames: Iterable[StereoFrame],
    odometry: FrameOdometry,
    T_wc0: np.ndarray,
    priors: Iterable[RelativePose | None] | None = None,
) -> VoTrajectory:
    """Run ``odometry`` over ``frames`` and chain T_wc(k) = T_wc(k-1) T_c0c1(k) from the initial pose ``T_wc0``.

    The odometry must answer frame to frame (``VoConfig(relative_to="previous_frame")``).

    ``priors`` yields one prior per frame (the first is ignored), e.g. from ``gyro_prior``; None: no prior.
    Where the VO loses track, the last relative motion is repeated and the frame is marked invalid.
    """
    prior_iter = iter(priors) if priors is not None else None
    t, poses, valid, rel = [], [], [], []
    T = np.asarray(T_wc0, dtype=float).copy()
    T_step = np.eye(4)
    for k, frame in enumerate(frames):
        prior = next(prior_iter) if prior_iter is not None else None
        out = odometry.process(frame, prior if k > 0 else None)
        if out is not None and out.t_from_s != t[-1]:
            raise ValueError(
                f"run_vo_only chains frame-to-frame relative poses, got one from {out.t_from_s} to {out.t_to_s}: "
                "use an odometry with relative_to: previous_frame"
            )
        if out is not None:
            T_step = np.eye(4)
            T_step[:3, :3], T_step[:3, 3] = out.R_c0c1, out.p_c0c1_m
        if k > 0:
            T = T @ T_step
            T[:3, :3] = so3.project(T[:3, :3])
        t.append(frame.t_s)
        poses.append(T.copy())
        valid.append(out is not None or k == 0)
        rel.append(out)
    return VoTrajectory(np.array(t), np.array(poses).reshape(-1, 4, 4), np.array(valid, dtype=bool), rel)


def gyro_prior(
    imu: Sequence[ImuSample],
    t0_s: float,
    t1_s: float,
    T_bc: np.ndarray,
    gyroscope_noise_density: float,
    gyro_bias_sigma_rad_s: float,
    gyro_bias_rad_s: np.ndarray | None = None,
) -> RelativePose:
    """Camera rotation from t0 to t1 by integrating the gyro; translation unknown (variance 1e6 m^2).

    Each ImuSample averages over the interval ending at its ``t_s``; the overlap with [t0, t1] is used.
    Rotation variance per axis: noise_density^2 (t1 - t0) + (bias_sigma (t1 - t0))^2.
    """
    if t1_s <= t0_s:
        raise ValueError(f"gyro_prior: t1_s={t1_s} must be after t0_s={t0_s}")
    bias = np.zeros(3) if gyro_bias_rad_s is None else np.asarray(gyro_bias_rad_s, float)
    R_b0b1 = np.eye(3)
    t_prev = None
    for s in imu:
        if t_prev is not None:
            lo, hi = max(t_prev, t0_s), min(s.t_s, t1_s)
            if hi > lo:
                R_b0b1 = R_b0b1 @ so3.exp((s.gyro_b_rad_s - bias) * (hi - lo))
        t_prev = s.t_s
    R_bc, p_bc = T_bc[:3, :3], T_bc[:3, 3]
    dt = t1_s - t0_s
    cov = np.zeros((6, 6))
    cov[:3, :3] = np.eye(3) * UNKNOWN_TRANSLATION_VAR_M2
    cov[3:, 3:] = np.eye(3) * (gyroscope_noise_density**2 * dt + (gyro_bias_sigma_rad_s * dt) ** 2)
    return RelativePose(
        t_from_s=t0_s, t_to_s=t1_s, R_c0c1=R_bc.T @ R_b0b1 @ R_bc, p_c0c1_m=R_bc.T @ (R_b0b1 @ p_bc - p_bc),
        cov=cov, mode="gyro",
    )  # fmt: skip
