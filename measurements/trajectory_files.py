"""TUM trajectory files and their covariance side files (DESIGN.md §3), numpy only: the estimator writes
them, the evaluation reads them.

- ``<name>.tum``: ``t x y z qx qy qz qw`` per line, nav frame (NED), body pose, Hamilton quaternion xyzw.
- ``<name>.cov.csv``: ``t,P_xx,P_xy,P_xz,P_yy,P_yz,P_zz`` position covariance in nav, m^2.

All writes are atomic (temporary file + rename).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from measurements.io import atomic_open, format_rows
from measurements.so3 import R_from_quat_xyzw, quat_xyzw_from_R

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
        f.write(format_rows(data, _TUM_FMT))


def read_tum_poses(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A TUM file's (t_s (N,), p_m (N, 3), R (N, 3, 3))."""
    data = _load_table(path, 8, delimiter=None)
    return data[:, 0], data[:, 1:4], R_from_quat_xyzw(data[:, 4:8]).reshape(-1, 3, 3)


def write_covariance(path: str | Path, t_s: np.ndarray, P_p_nb_m2: np.ndarray) -> None:
    """Write the (N, 3, 3) position covariance as its upper triangle per line."""
    data = np.column_stack([t_s, np.asarray(P_p_nb_m2)[:, _UPPER[0], _UPPER[1]]])
    with atomic_open(path, "w") as f:
        f.write(_COV_HEADER + "\n")
        f.write(format_rows(data, _COV_FMT))


def read_covariance(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a covariance side file: (t_s (N,), P_p_nb_m2 (N, 3, 3))."""
    data = _load_table(path, 7, delimiter=",")
    P = np.zeros((data.shape[0], 3, 3))
    P[:, _UPPER[0], _UPPER[1]] = data[:, 1:]
    P[:, _UPPER[1], _UPPER[0]] = data[:, 1:]
    return data[:, 0], P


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
