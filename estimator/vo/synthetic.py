"""Synthetic stereo sequences over a textured ground plane: a cheap stand-in for rendered frames.

The ground z = 0 (world ENU) carries a periodic 1/f noise texture; each camera image is its perspective
warp (cv2.warpPerspective, 2x supersampled), with sky above the horizon, exponential haze and pixel noise.
Used by the tests and by ``python -m estimator.vo.bench`` when no dataset folder is given.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from measurements import RelativePose, StereoCalibration, StereoFrame, so3

PITCH_DOWN_RAD = np.deg2rad(15.0)
# Camera (x right, y down, z forward) in a level body FRD: z_c = x_b, x_c = y_b, y_c = z_b.
R_B_C_LEVEL = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def _rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def default_calibration() -> StereoCalibration:
    """640x480, f_x = 327 px, 0.41 m baseline, camera pitched 15 deg down in the body (paper Sec. 5)."""
    T_bc = np.eye(4)
    T_bc[:3, :3] = R_B_C_LEVEL @ _rot_x(-PITCH_DOWN_RAD)
    T_bc[:3, 3] = [0.1, 0.0, 0.05]
    return StereoCalibration(640, 480, 327.0, 327.0, 319.5, 239.5, 0.41, T_bc)


def ground_texture(size_px: int, seed: int) -> np.ndarray:
    """Periodic (tileable) 1/f noise, uint8, contrast-stretched."""
    rng = np.random.default_rng([seed, 0x7E47])
    f = np.fft.fftfreq(size_px)
    radius = np.hypot(f[:, None], f[None, :])
    radius[0, 0] = 1.0
    spectrum = (rng.normal(size=(size_px, size_px)) + 1j * rng.normal(size=(size_px, size_px))) / radius**0.9
    spectrum[0, 0] = 0.0
    img = np.real(np.fft.ifft2(spectrum))
    lo, hi = np.percentile(img, [1, 99])
    return np.clip((img - lo) / (hi - lo) * 235 + 10, 0, 255).astype(np.uint8)


@dataclass(frozen=True, slots=True)
class PlanarScene:
    texture: np.ndarray  # (S, S) uint8, tiled over the ground plane
    m_per_px: float  # texture resolution on the ground
    calib: StereoCalibration
    sky_grey: float = 190.0
    haze_m: float = 2000.0
    noise_grey: float = 1.5  # 1-sigma pixel noise

    def _transmission(self, T_wc: np.ndarray) -> np.ndarray:
        """(H, W) haze transmission exp(-distance / haze_m) of each pixel's ray to the ground (0: sky)."""
        c = self.calib
        u = (np.arange(c.width_px, dtype=np.float32) - c.cx_px) / c.fx_px
        v = (np.arange(c.height_px, dtype=np.float32) - c.cy_px) / c.fy_px
        R = T_wc[:3, :3].astype(np.float32)
        d_z = u[None, :] * R[2, 0] + v[:, None] * R[2, 1] + R[2, 2]
        ray_len = np.sqrt(1.0 + u[None, :] ** 2 + v[:, None] ** 2)
        dist = float(T_wc[2, 3]) * ray_len / np.maximum(-d_z, 1e-6)
        return np.where(d_z < -1e-6, np.exp(-dist / self.haze_m), 0.0).astype(np.float32)

    def render(self, T_wc: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """(H, W) uint8 image of the ground seen from camera pose ``T_wc`` (OpenCV camera in world ENU)."""
        c = self.calib
        ss = 2
        w, h = c.width_px * ss, c.height_px * ss
        K = np.array([[c.fx_px * ss, 0, c.cx_px * ss + 0.5], [0, c.fy_px * ss, c.cy_px * ss + 0.5], [0, 0, 1.0]])
        R_cw = T_wc[:3, :3].T
        t_cw = -R_cw @ T_wc[:3, 3]
        A = np.array([[self.m_per_px, 0, 0], [0, self.m_per_px, 0], [0, 0, 1.0]])
        H_tex_to_img = K @ np.column_stack([R_cw[:, 0], R_cw[:, 1], t_cw]) @ A
        img = cv2.warpPerspective(
            self.texture, np.linalg.inv(H_tex_to_img), (w, h), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
            borderMode=cv2.BORDER_WRAP,
        )  # fmt: skip
        img = cv2.resize(img, (c.width_px, c.height_px), interpolation=cv2.INTER_AREA).astype(np.float32)
        tau = self._transmission(T_wc)
        img = img * tau + self.sky_grey * (1.0 - tau)
        img += rng.normal(0.0, self.noise_grey, img.shape).astype(np.float32)
        return np.clip(img + 0.5, 0, 255).astype(np.uint8)


@dataclass(frozen=True, slots=True)
class SyntheticSequence:
    frames: list[StereoFrame]
    T_wc: np.ndarray  # (N, 4, 4) true left-camera poses in world ENU


def flight_poses(altitude_m: float, speed_m_s: float, n_frames: int, rate_hz: float) -> np.ndarray:
    """(N, 4, 4) camera poses of a forward flight (east) with weaving yaw and small roll/pitch motion."""
    t = np.arange(n_frames) / rate_hz
    T = np.tile(np.eye(4), (n_frames, 1, 1))
    R_wb_level = np.diag([1.0, -1.0, -1.0])  # body FRD facing east in ENU: x_b = east, y_b = south, z_b = down
    R_bc = default_calibration().T_bc[:3, :3]
    for k, tk in enumerate(t):
        yaw = np.deg2rad(12.0) * np.sin(2 * np.pi * tk / 8.0)
        roll = np.deg2rad(3.0) * np.sin(2 * np.pi * tk / 3.1)
        pitch = np.deg2rad(2.5) * np.sin(2 * np.pi * tk / 4.3)
        R_wb = R_wb_level @ so3.R_from_euler_zyx(roll, pitch, -yaw)
        T[k, :3, :3] = R_wb @ R_bc
        T[k, :3, 3] = [speed_m_s * tk, 3.0 * np.sin(2 * np.pi * tk / 8.0), altitude_m + 0.02 * altitude_m * np.sin(tk)]
    return T


def make_sequence(
    altitude_m: float,
    n_frames: int,
    seed: int = 0,
    speed_m_s: float | None = None,
    rate_hz: float = 10.0,
    yaw_jitter_deg: float = 0.0,
) -> SyntheticSequence:
    """Rendered stereo frames at 10 Hz; texture resolution and speed scale with altitude.

    ``yaw_jitter_deg`` adds an independent random yaw (1-sigma) to every frame: aggressive rotation that
    a constant-velocity prediction cannot follow.
    """
    calib = default_calibration()
    m_per_px = 0.04 if altitude_m < 50.0 else 0.5
    scene = PlanarScene(ground_texture(2048, seed), m_per_px, calib)
    speed = speed_m_s if speed_m_s is not None else (3.0 if altitude_m < 50.0 else 10.0)
    T_wc = flight_poses(altitude_m, speed, n_frames, rate_hz)
    jitter = np.random.default_rng([seed, 0x1A3]).normal(0.0, np.deg2rad(yaw_jitter_deg), n_frames)
    for k in range(n_frames):
        T_wc[k, :3, :3] = so3.exp(np.array([0.0, 0.0, jitter[k]])) @ T_wc[k, :3, :3]  # about world up
    T_lr = np.eye(4)
    T_lr[0, 3] = calib.baseline_m
    frames = []
    for k in range(n_frames):
        rng = np.random.default_rng([seed, k])
        left, right = scene.render(T_wc[k], rng), scene.render(T_wc[k] @ T_lr, rng)
        frames.append(StereoFrame(t_s=k / rate_hz, left=left, right=right, calib=calib))
    return SyntheticSequence(frames, T_wc)


def relative_pose(T_wc: np.ndarray, k: int) -> np.ndarray:
    """4x4 T_c0c1 from frame k-1 to frame k."""
    return np.linalg.inv(T_wc[k - 1]) @ T_wc[k]


def noisy_prior(
    T_c0c1: np.ndarray, t0_s: float, t1_s: float, sigma_p_m: float, sigma_rot_rad: float, rng: np.random.Generator
) -> RelativePose:
    """An IMU-integral-like prior: the true relative pose perturbed by its stated noise."""
    dp = rng.normal(0.0, sigma_p_m, 3)
    dth = rng.normal(0.0, sigma_rot_rad, 3)
    cov = np.diag([sigma_p_m**2] * 3 + [sigma_rot_rad**2] * 3)
    return RelativePose(t0_s, t1_s, T_c0c1[:3, :3] @ so3.exp(dth), T_c0c1[:3, 3] + dp, cov, mode="ideal")
