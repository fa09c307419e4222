"""Rectified stereo pinhole projection and its Jacobians (paper Eq. 7, 12, 13).

Residuals follow the paper: eps = m - pi(P), rows (u_l, v_l, u_r); v_r equals v_l in a rectified pair.
Pose perturbation is the paper's Eq. 14 chart on the camera-from-map pose (R, t), P_c = R P + t:
R <- exp([dtheta]x) R, t <- exp([dtheta]x) t + dt, with X = (dtheta, dt).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from measurements import StereoCalibration


@dataclass(frozen=True, slots=True)
class StereoCamera:
    """Intrinsics of the rectified pair; the right camera sits at +baseline_m along the left x axis."""

    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float
    baseline_m: float

    @classmethod
    def from_calibration(cls, calib: StereoCalibration) -> StereoCamera:
        return cls(calib.fx_px, calib.fy_px, calib.cx_px, calib.cy_px, calib.baseline_m)

    def project(self, P_c: np.ndarray) -> np.ndarray:
        """Eq. 12: (N, 3) left-camera points -> (N, 3) pixels (u_l, v_l, u_r)."""
        X, Y, Z = P_c[:, 0], P_c[:, 1], P_c[:, 2]
        inv_z = 1.0 / Z
        u_l = self.fx_px * X * inv_z + self.cx_px
        return np.stack([u_l, self.fy_px * Y * inv_z + self.cy_px, u_l - self.fx_px * self.baseline_m * inv_z], axis=1)

    def d_project_d_point(self, P_c: np.ndarray) -> np.ndarray:
        """(N, 3, 3) derivative of (u_l, v_l, u_r) with respect to the left-camera point."""
        X, Y, Z = P_c[:, 0], P_c[:, 1], P_c[:, 2]
        inv_z = 1.0 / Z
        inv_z2 = inv_z * inv_z
        J = np.zeros((P_c.shape[0], 3, 3))
        J[:, 0, 0] = self.fx_px * inv_z
        J[:, 0, 2] = -self.fx_px * X * inv_z2
        J[:, 1, 1] = self.fy_px * inv_z
        J[:, 1, 2] = -self.fy_px * Y * inv_z2
        J[:, 2, 0] = self.fx_px * inv_z
        J[:, 2, 2] = -self.fx_px * (X - self.baseline_m) * inv_z2
        return J

    def back_project(self, uv: np.ndarray) -> np.ndarray:
        """(N, 2) left pixels -> (N, 3) normalised bearings (x, y, 1)."""
        return np.stack(
            [(uv[:, 0] - self.cx_px) / self.fx_px, (uv[:, 1] - self.cy_px) / self.fy_px, np.ones(len(uv))], axis=1
        )

    def triangulate_disparity(self, uv: np.ndarray, disparity_px: np.ndarray) -> np.ndarray:
        """Static-stereo triangulation z = f_x B / d (Sec. 3.1): (N, 2) left pixels -> (N, 3) points."""
        z = self.fx_px * self.baseline_m / disparity_px
        return self.back_project(uv) * z[:, None]


def residual_jacobian_point(cam: StereoCamera, P_c: np.ndarray, R_cm: np.ndarray) -> np.ndarray:
    """Eq. 7: (N, 3, 3) d eps / d P_m = -d pi / d P_c @ R_cm (map point Jacobian for the local BA).

    ``R_cm`` is one (3, 3) rotation or an (N, 3, 3) stack (one per observation).
    """
    return -(cam.d_project_d_point(P_c) @ R_cm)


def residual_jacobian_pose(cam: StereoCamera, P_c: np.ndarray) -> np.ndarray:
    """Eq. 13: (N, 3, 6) d eps / d X with X = (dtheta, dt) of the Eq. 14 update.

    dP_c = -[P_c]x dtheta + dt, so d eps/d dtheta = (d pi/d P_c) [P_c]x and d eps/d dt = -d pi/d P_c.
    Deviations from the printed Eq. 13, found by the numerical-derivative test: the third entry of the
    u_l row is +f_x Y/Z (printed -f_x Y/Z), and the u_r row is the u_l row with X replaced by X - B
    (the printed B terms lack the factor f_x).
    """
    D = cam.d_project_d_point(P_c)
    X, Y, Z = P_c[:, 0], P_c[:, 1], P_c[:, 2]
    skew_P = np.zeros((P_c.shape[0], 3, 3))
    skew_P[:, 0, 1], skew_P[:, 0, 2], skew_P[:, 1, 2] = -Z, Y, -X
    skew_P[:, 1, 0], skew_P[:, 2, 0], skew_P[:, 2, 1] = Z, -Y, X
    return np.concatenate([D @ skew_P, -D], axis=2)


def disparity_var(sigma_d_px: float, sigma_d_per_px: float, d_px: np.ndarray) -> np.ndarray:
    """The stereo matcher's disparity variance [px^2] at disparities ``d_px``: sigma_d_px^2 + (sigma_d_per_px d)^2,
    growing with the disparity (the matched patch's disparity gradient on sloped, near ground;
    ``scenarios.disparity_bench``)."""
    return sigma_d_px**2 + (sigma_d_per_px * np.asarray(d_px, float)) ** 2


def pixel_noise_cov(
    sigma_px: float, sigma_d_px: float | None = None, sigma_d_per_px: float = 0.0, d_px: np.ndarray | None = None
) -> np.ndarray:
    """(3, 3) covariance of one (u_l, v_l, u_r) observation's pixel noise, or (N, 3, 3) given ``d_px`` (N,).

    ``sigma_d_px`` None: three independent rows of ``sigma_px`` (KLT accuracy), so the disparity u_l - u_r is
    taken as sqrt(2) sigma_px. Otherwise u_r = u_l - d with the stereo matcher's own disparity sigma: the right
    row shares the left row's error and adds the matcher's variance (a disparity far more precise than the track),
    ``disparity_var`` at each of ``d_px``, sigma_d_px^2 alone without ``d_px``.
    """
    S = sigma_px**2 * np.eye(3)
    if sigma_d_px is not None:
        S[0, 2] = S[2, 0] = sigma_px**2
        S[2, 2] += sigma_d_px**2
    if d_px is None:
        return S
    S_n = np.broadcast_to(S, (len(d_px), 3, 3)).copy()
    if sigma_d_px is not None:
        S_n[:, 2, 2] += disparity_var(0.0, sigma_d_per_px, d_px)  # the growth; sigma_d_px^2 is in S already
    return S_n


def residual_whitening(S: np.ndarray, has_right: np.ndarray, floor_var: float) -> np.ndarray:
    """(N, 3, 3) L^-1 with L L^T = S, the (u_l, v_l, u_r) residual covariances; where the right match is
    missing (``has_right`` False) the u_r row is decoupled and zeroed, so it contributes nothing.

    ``floor_var`` is the pixel-noise variance that every S includes: where rounding has left an S
    indefinite (a barely-constrained point with a 1e18 m^2 covariance), its eigenvalues are floored there.
    """
    S = S.copy()
    S[~has_right, 2, :2] = 0.0
    S[~has_right, :2, 2] = 0.0
    S[~has_right, 2, 2] = 1.0
    try:
        L_inv = np.linalg.inv(np.linalg.cholesky(S))
    except np.linalg.LinAlgError:
        ev, V = np.linalg.eigh(0.5 * (S + np.transpose(S, (0, 2, 1))))
        L_inv = np.transpose(V, (0, 2, 1)) / np.sqrt(np.maximum(ev, floor_var))[:, :, None]
    L_inv[~has_right, :, 2] = 0.0  # the whitened residual ignores u_r (the decoupled row is then zero too)
    return L_inv
