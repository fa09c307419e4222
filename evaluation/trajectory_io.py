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
from measurements.io import atomic_open
from measurements.so3 import R_from_quat_xyzw, quat_xyzw_from_R

GROUND_TRUTH_NAME = "ground_truth"
PAPER_TRUTH_NAME = "paper_truth"  # the paper's truth (GPS + barometer, evaluation.frames.paper_truth_in_nav)
_TUM_FMT = "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f"
_COV_HEADER = "t,P_xx,P_xy,P_xz,P_yy,P_yz,P_zz"
_COV_FMT = "%.6f,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e"
_UPPER = (np.array([0, 0, 0, 1, 1, 2]), np.array([0, 1, 2, 1, 2, 2]))


class TrajectoryFileError(ValueError):
    """A malformed trajectory file: the message names the file and line."""


def write_tum(path: str | Path, t_s: np.ndarray, p_nb_m: np.ndarray, R_nb: np.ndarray) -> None:
    """Write poses as a TUM file (``# t x y z qx qy qz qw`` header comment)."""
    data = np.column_stack([t_s, p_nb_m, quat_xyzw_from_R(np.asarray(R_nb).reshape(-1, 3, 3))])
    with atomic_open(path, "w") as f:
        f.write("# t x y z qx qy qz qw (nav NED, body FRD, Hamilton xyzw)\n")
        np.savetxt(f, data, fmt=_TUM_FMT)


def read_tum(path: str | Path) -> NavTrack:
    """Read a TUM file into a NavTrack (velocity from central differences when it has >= 2 poses)."""
    data = _load_table(path, 8, delimiter=None)
    t_s, p, q = data[:, 0], data[:, 1:4], data[:, 4:8]
    return NavTrack(t_s=t_s, p_nb_m=p, R_nb=R_from_quat_xyzw(q).reshape(-1, 3, 3), v_n_m_s=_velocity(t_s, p))


def write_covariance(path: str | Path, t_s: np.ndarray, P_p_m2: np.ndarray) -> None:
    """Write the (N, 3, 3) position covariance as its upper triangle per line."""
    data = np.column_stack([t_s, np.asarray(P_p_m2)[:, _UPPER[0], _UPPER[1]]])
    with atomic_open(path, "w") as f:
        f.write(_COV_HEADER + "\n")
        np.savetxt(f, data, fmt=_COV_FMT)


def read_covariance(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a covariance side file: (t_s (N,), P_p_m2 (N, 3, 3))."""
    data = _load_table(path, 7, delimiter=",")
    P = np.zeros((data.shape[0], 3, 3))
    P[:, _UPPER[0], _UPPER[1]] = data[:, 1:]
    P[:, _UPPER[1], _UPPER[0]] = data[:, 1:]
    return data[:, 0], P


def write_estimate(run_dir: str | Path, variant: str, est: EstimateTrack) -> tuple[Path, Path]:
    """Write ``<variant>.tum`` and ``<variant>.cov.csv`` into ``run_dir``; returns both paths."""
    run_dir = Path(run_dir)
    tum, cov = run_dir / f"{variant}.tum", run_dir / f"{variant}.cov.csv"
    write_tum(tum, est.t_s, est.p_nb_m, est.R_nb)
    write_covariance(cov, est.t_s, est.P_p_m2)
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
    return EstimateTrack(t_s=track.t_s, p_nb_m=track.p_nb_m, R_nb=track.R_nb, v_n_m_s=track.v_n_m_s, P_p_m2=P)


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


def _load_table(path: str | Path, n_cols: int, delimiter: str | None) -> np.ndarray:
    path = Path(path)
    if not path.exists():
        raise TrajectoryFileError(f"{path}: no such file")
    rows = []
    with path.open() as f:
        for line_no, line in enumerate(f, start=1):
            text = line.strip()
            if not text or text.startswith("#") or text[0].isalpha():
                continue
            fields = text.split(delimiter)
            try:
                values = [float(x) for x in fields]
            except ValueError:
                raise TrajectoryFileError(f"{path}:{line_no}: not a number in {text!r}") from None
            if len(values) != n_cols:
                raise TrajectoryFileError(f"{path}:{line_no}: expected {n_cols} columns, got {len(values)}")
            rows.append(values)
    if not rows:
        raise TrajectoryFileError(f"{path}: no data rows")
    data = np.array(rows)
    if not np.all(np.isfinite(data)):
        raise TrajectoryFileError(f"{path}: contains non-finite values")
    if np.any(np.diff(data[:, 0]) <= 0):
        raise TrajectoryFileError(f"{path}: timestamps are not strictly increasing")
    return data
