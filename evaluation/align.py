"""Timestamp association and trajectory alignment (Umeyama SE(3), origin alignment for VO alone).

Ground truth (200 Hz) is interpolated at the estimate times (100 Hz): linear in position, geodesic
(slerp) in rotation. Estimates outside the truth's time span, or in a truth gap wider than
``max_gap_s``, are dropped.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Literal

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from evaluation.frames import NavTrack
from measurements import EstimateTrack

Alignment = Literal["none", "se3", "origin"]


@dataclass(frozen=True, slots=True)
class Associated:
    """Estimate and interpolated truth at common times, nav frame; ``P_p_nb_m2`` is the estimate's covariance."""

    t_s: np.ndarray  # (N,)
    p_est_m: np.ndarray  # (N, 3)
    R_est: np.ndarray  # (N, 3, 3)
    P_p_nb_m2: np.ndarray  # (N, 3, 3)
    p_gt_m: np.ndarray  # (N, 3)
    R_gt: np.ndarray  # (N, 3, 3)

    def select(self, mask: np.ndarray) -> Associated:
        """The samples where ``mask`` (bool (N,) or indices) holds."""
        return Associated(**{f.name: getattr(self, f.name)[mask] for f in fields(self)})


def interpolate(track: NavTrack, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions (linear) and rotations (slerp) of ``track`` at ``t_s`` (all inside the track's span)."""
    t_s = np.asarray(t_s, dtype=float)
    if t_s.size and (t_s.min() < track.t_s[0] or t_s.max() > track.t_s[-1]):
        raise ValueError(f"interpolate: times [{t_s.min()}, {t_s.max()}] s leave [{track.t_s[0]}, {track.t_s[-1]}] s")
    p = np.column_stack([np.interp(t_s, track.t_s, track.p_nb_m[:, k]) for k in range(3)])
    if track.t_s.size == 1:
        return p, np.repeat(track.R_nb, t_s.size, axis=0)
    R = Slerp(track.t_s, Rotation.from_matrix(track.R_nb))(t_s).as_matrix()
    return p, R.reshape(-1, 3, 3)


def associate(est: EstimateTrack, gt: NavTrack, max_gap_s: float = 0.05) -> Associated:
    """Pair each estimate sample with the truth interpolated at its time (see module docstring)."""
    if max_gap_s <= 0:
        raise ValueError(f"associate: max_gap_s must be > 0, got {max_gap_s}")
    t = np.asarray(est.t_s, dtype=float)
    inside = (t >= gt.t_s[0]) & (t <= gt.t_s[-1])
    hi = np.clip(np.searchsorted(gt.t_s, t, side="left"), 1, max(gt.t_s.size - 1, 1))
    gap = gt.t_s[hi] - gt.t_s[hi - 1] if gt.t_s.size > 1 else np.zeros_like(t)
    exact = np.isin(t, gt.t_s)
    keep = inside & ((gap <= max_gap_s) | exact)
    if not np.any(keep):
        raise ValueError(
            f"associate: none of the {t.size} estimate times lies inside the ground truth span "
            f"[{gt.t_s[0]}, {gt.t_s[-1]}] s with truth gaps <= {max_gap_s} s"
        )
    p_gt, R_gt = interpolate(gt, t[keep])
    return Associated(
        t_s=t[keep],
        p_est_m=np.asarray(est.p_nb_m)[keep],
        R_est=np.asarray(est.R_nb)[keep],
        P_p_nb_m2=np.asarray(est.P_p_nb_m2)[keep],
        p_gt_m=p_gt,
        R_gt=R_gt,
    )


def umeyama(src: np.ndarray, dst: np.ndarray, with_scale: bool = False) -> tuple[np.ndarray, np.ndarray, float]:
    """Least-squares (R, t, s) with dst ~= s R src + t (Umeyama 1991, Eqs. 40-42)."""
    src, dst = np.asarray(src, dtype=float), np.asarray(dst, dtype=float)
    if src.shape != dst.shape or src.ndim != 2 or src.shape[1] != 3 or src.shape[0] < 3:
        raise ValueError(f"umeyama: need two (N>=3, 3) point sets of equal shape, got {src.shape} and {dst.shape}")
    mu_s, mu_d = src.mean(axis=0), dst.mean(axis=0)
    xs, xd = src - mu_s, dst - mu_d
    cov = xd.T @ xs / src.shape[0]
    U, D, Vt = np.linalg.svd(cov)
    S = np.eye(3)
    if np.linalg.det(U) * np.linalg.det(Vt) < 0:
        S[2, 2] = -1.0
    R = U @ S @ Vt
    s = float(np.trace(np.diag(D) @ S) / np.mean(np.sum(xs**2, axis=1))) if with_scale else 1.0
    return R, mu_d - s * R @ mu_s, s


def align(a: Associated, mode: Alignment) -> Associated:
    """Estimate moved onto the truth: ``none``; ``se3`` (Umeyama, no scale); ``origin`` (first poses coincide).

    Covariances are rotated with the estimate (``P' = R P R^T``).
    """
    if mode == "none":
        return a
    if mode == "se3":
        R, t, _ = umeyama(a.p_est_m, a.p_gt_m)
    elif mode == "origin":
        R = a.R_gt[0] @ a.R_est[0].T
        t = a.p_gt_m[0] - R @ a.p_est_m[0]
    else:
        raise ValueError(f"align: mode {mode!r} is not allowed; allowed values: none, se3, origin")
    return Associated(
        t_s=a.t_s,
        p_est_m=a.p_est_m @ R.T + t,
        R_est=np.einsum("ij,njk->nik", R, a.R_est),
        P_p_nb_m2=np.einsum("ij,njk,lk->nil", R, a.P_p_nb_m2, R),
        p_gt_m=a.p_gt_m,
        R_gt=a.R_gt,
    )
