"""Trajectory files of a run folder (DESIGN.md §3): TUM poses plus a covariance side file for estimates.

- ``<name>.tum``: ``t x y z qx qy qz qw`` per line, nav frame (NED), body pose, Hamilton quaternion xyzw.
- ``<name>.cov.csv``: ``t,P_xx,P_xy,P_xz,P_yy,P_yz,P_zz`` position covariance in nav, m^2.

All writes are atomic (temporary file + rename). A run folder written here can be re-scored from files.
TUM files hold no velocity: a track read back has ``v_n_m_s`` from central differences of the positions.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evaluation.frames import NavTrack
from measurements import EstimateTrack
from measurements.trajectory_files import (
    TrajectoryFileError,
    read_covariance,
    read_tum_poses,
    write_covariance,
    write_tum,
)

__all__ = ["TrajectoryFileError", "read_covariance", "write_covariance", "write_tum"]  # re-exported

GROUND_TRUTH_NAME = "ground_truth"
PAPER_TRUTH_NAME = "paper_truth"  # the paper's truth (GPS + barometer, evaluation.frames.paper_truth_in_nav)


def read_tum(path: str | Path) -> NavTrack:
    """Read a TUM file into a NavTrack (velocity from central differences when it has >= 2 poses)."""
    t_s, p, R = read_tum_poses(path)
    return NavTrack(t_s=t_s, p_nb_m=p, R_nb=R, v_n_m_s=_velocity(t_s, p))


def write_estimate(run_dir: str | Path, variant: str, est: EstimateTrack) -> tuple[Path, Path]:
    """Write ``<variant>.tum`` and ``<variant>.cov.csv`` into ``run_dir``; returns both paths."""
    run_dir = Path(run_dir)
    tum, cov = run_dir / f"{variant}.tum", run_dir / f"{variant}.cov.csv"
    write_tum(tum, est.t_s, est.p_nb_m, est.R_nb)
    write_covariance(cov, est.t_s, est.P_p_nb_m2)
    return tum, cov


def read_estimate(run_dir: str | Path, variant: str) -> EstimateTrack:
    """Read an estimate back from ``<variant>.tum`` and ``<variant>.cov.csv`` (covariance zero if absent)."""
    run_dir = Path(run_dir)
    track = read_tum(run_dir / f"{variant}.tum")
    cov_path = run_dir / f"{variant}.cov.csv"
    if cov_path.exists():
        t_cov, P = read_covariance(cov_path)
        if t_cov.shape != track.t_s.shape or np.max(np.abs(t_cov - track.t_s), initial=0.0) > 1e-6:
            raise TrajectoryFileError(f"{cov_path}: timestamps do not match {variant}.tum")
    else:
        P = np.zeros((track.t_s.size, 3, 3))
    return EstimateTrack(t_s=track.t_s, p_nb_m=track.p_nb_m, R_nb=track.R_nb, v_n_m_s=track.v_n_m_s, P_p_nb_m2=P)


def write_ground_truth(run_dir: str | Path, gt_nav: NavTrack) -> Path:
    """Write ``ground_truth.tum`` (nav frame) into ``run_dir``."""
    path = Path(run_dir) / f"{GROUND_TRUTH_NAME}.tum"
    write_tum(path, gt_nav.t_s, gt_nav.p_nb_m, gt_nav.R_nb)
    return path


def write_paper_truth(run_dir: str | Path, paper_gt: NavTrack) -> Path:
    """Write ``paper_truth.tum`` (nav frame; positions from GPS and barometer, true attitude) into ``run_dir``."""
    path = Path(run_dir) / f"{PAPER_TRUTH_NAME}.tum"
    write_tum(path, paper_gt.t_s, paper_gt.p_nb_m, paper_gt.R_nb)
    return path


def read_paper_truth(run_dir: str | Path) -> NavTrack | None:
    """``paper_truth.tum`` of a run folder, or None when the run has none."""
    path = Path(run_dir) / f"{PAPER_TRUTH_NAME}.tum"
    return read_tum(path) if path.exists() else None


def read_run(run_dir: str | Path) -> tuple[NavTrack, dict[str, EstimateTrack]]:
    """Ground truth and every ``<variant>.tum`` of a run folder, for re-scoring from files."""
    run_dir = Path(run_dir)
    gt_path = run_dir / f"{GROUND_TRUTH_NAME}.tum"
    if not gt_path.exists():
        raise TrajectoryFileError(f"{gt_path}: no ground truth in this run folder")
    names = sorted(p.stem for p in run_dir.glob("*.tum") if p.stem not in (GROUND_TRUTH_NAME, PAPER_TRUTH_NAME))
    return read_tum(gt_path), {name: read_estimate(run_dir, name) for name in names}


def _velocity(t_s: np.ndarray, p: np.ndarray) -> np.ndarray:
    return np.gradient(p, t_s, axis=0) if t_s.size >= 2 else np.zeros_like(p)
