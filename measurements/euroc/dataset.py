"""EuRoC/ASL-layout dataset folder (DESIGN.md §3): write measurement records, read them back as records.

Layout under ``<root>/mav0/``: ``imu0``, ``gps0``, ``baro0``, ``state_groundtruth_estimate0`` (each a
``data.csv`` and a ``sensor.yaml``), ``gps0_reference`` (gps0's columns: every fix the receiver made, the
ones withheld from the estimator during scripted outages included; for scoring against the paper's
truth), ``cam0``/``cam1`` (``data.csv`` + ``sensor.yaml``; ``data/*.png`` only when images are written), the ideal
relative poses ``ideal_vo0`` (truth with white noise) and ``ideal_vo1`` (truth with the real VO's drift).
Timestamps are integer nanoseconds on the one scenario clock.
Every file is written to a temporary name and renamed (``measurements.io``).

The reader also takes a real EuRoC MAV sequence as published: no ``gps0``/``baro0`` (empty streams), the
17-column ground truth (angular rate and specific force then NaN) or none at all.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from measurements import BaroSample, GpsFix, GroundTruthTrack, ImuSample, RelativePose, so3
from measurements.io import atomic_write_text, format_rows

IMU_HEADER = (
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
    "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]"
)
GPS_HEADER = (
    "#timestamp [ns],lat [deg],lon [deg],height [m],v_n [m s^-1],v_e [m s^-1],v_d [m s^-1],"
    "h_acc [m],v_acc [m],num_sats,speed_acc [m s^-1]"
)
BARO_HEADER = "#timestamp [ns],pressure [Pa],temperature [K]"
GT_HEADER = (
    "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],"
    "v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],b_w_RS_S_y [rad s^-1],"
    "b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],b_a_RS_S_z [m s^-2],"
    "w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],f_RS_S_x [m s^-2],f_RS_S_y [m s^-2],f_RS_S_z [m s^-2]"
)
IDEAL_VO_FOLDERS = ("ideal_vo0", "ideal_vo1")  # truth with white noise; with the real VO's drift (sim_world)
VO_HEADER = "#t_from [ns],t_to [ns],p_x [m],p_y [m],p_z [m],q_x [],q_y [],q_z [],q_w [],cov_upper_6x6 (21 values)"
CAM_HEADER = "#timestamp [ns],filename"


class DatasetError(ValueError):
    """A dataset folder that is missing files or holds malformed rows."""


def ns(t_s: np.ndarray | float) -> np.ndarray:
    """Seconds -> integer nanoseconds (rounded)."""
    return np.rint(np.asarray(t_s, dtype=float) * 1e9).astype(np.int64)


def _csv(header: str, t_ns: np.ndarray, cols: np.ndarray, fmt: str = "%.9e") -> str:
    """CSV text: integer-ns first column, then ``cols`` formatted with ``fmt`` (exact for ns < 2**53)."""
    data = np.column_stack([np.asarray(t_ns, dtype=float), cols]) if len(t_ns) else np.zeros((0, 1 + cols.shape[1]))
    return header + "\n" + format_rows(data, ",".join(["%d"] + [fmt] * cols.shape[1]))


def _write_yaml(path: Path, data: dict[str, Any]) -> None:
    atomic_write_text(path, yaml.safe_dump(data, sort_keys=False, default_flow_style=None))


def write_imu(root: Path, samples: Sequence[ImuSample], sensor_yaml: dict[str, Any]) -> None:
    t = ns([s.t_s for s in samples])
    cols = np.array([np.concatenate([s.gyro_b_rad_s, s.accel_b_m_s2]) for s in samples]).reshape(-1, 6)
    d = root / "mav0" / "imu0"
    atomic_write_text(d / "data.csv", _csv(IMU_HEADER, t, cols))
    _write_yaml(d / "sensor.yaml", sensor_yaml)


def write_gps(root: Path, fixes: Sequence[GpsFix], sensor_yaml: dict[str, Any], folder: str = "gps0") -> None:
    """``mav0/<folder>/``: ``gps0`` (the fixes the estimator gets) or ``gps0_reference`` (every fix the
    receiver made, those withheld during scripted outages included: the paper's scoring reference)."""
    t = ns([f.t_s for f in fixes])
    cols = np.array(
        [[f.lat_deg, f.lon_deg, f.height_m, *f.v_ned_m_s, f.h_acc_m, f.v_acc_m] for f in fixes], dtype=float
    ).reshape(-1, 8)
    buf = io.StringIO()
    buf.write(GPS_HEADER + "\n")
    for ti, c, f in zip(t, cols, fixes, strict=True):
        buf.write(
            f"{ti},{c[0]:.10f},{c[1]:.10f},{c[2]:.4f},{c[3]:.4f},{c[4]:.4f},{c[5]:.4f},"
            f"{c[6]:.4f},{c[7]:.4f},{int(f.num_sats)},{f.speed_acc_m_s:.4f}\n"
        )
    d = root / "mav0" / folder
    atomic_write_text(d / "data.csv", buf.getvalue())
    _write_yaml(d / "sensor.yaml", sensor_yaml)


def write_baro(root: Path, samples: Sequence[BaroSample], sensor_yaml: dict[str, Any]) -> None:
    t = ns([s.t_s for s in samples])
    cols = np.array([[s.pressure_pa, s.temperature_k] for s in samples], dtype=float).reshape(-1, 2)
    d = root / "mav0" / "baro0"
    atomic_write_text(d / "data.csv", _csv(BARO_HEADER, t, cols, fmt="%.4f"))
    _write_yaml(d / "sensor.yaml", sensor_yaml)


def write_ground_truth(root: Path, gt: GroundTruthTrack, sensor_yaml: dict[str, Any]) -> None:
    q = so3.quat_xyzw_from_R(gt.R_wb).reshape(-1, 4)
    cols = np.column_stack(
        [gt.p_wb_m, q[:, 3], q[:, :3], gt.v_w_m_s, gt.b_g_rad_s, gt.b_a_m_s2, gt.omega_b_rad_s, gt.f_b_m_s2]
    )
    d = root / "mav0" / "state_groundtruth_estimate0"
    atomic_write_text(d / "data.csv", _csv(GT_HEADER, ns(gt.t_s), cols))
    meta = dict(sensor_yaml)
    meta["origin"] = {
        "lat_deg": float(gt.origin_lat_deg),
        "lon_deg": float(gt.origin_lon_deg),
        "height_m": float(gt.origin_height_m),
    }
    _write_yaml(d / "sensor.yaml", meta)


def write_relative_poses(root: Path, folder: str, poses: Sequence[RelativePose], sensor_yaml: dict[str, Any]) -> None:
    """Relative pose measurements (e.g. the ideal VO) as ``mav0/<folder>/data.csv``."""
    iu = np.triu_indices(6)
    rows = [np.concatenate([p.p_c0c1_m, so3.quat_xyzw_from_R(p.R_c0c1), p.cov[iu]]) for p in poses]
    cols = np.array(rows, dtype=float).reshape(-1, 3 + 4 + 21)
    buf = io.StringIO()
    buf.write(VO_HEADER + "\n")
    for p, c in zip(poses, cols, strict=True):
        buf.write(f"{ns(p.t_from_s)},{ns(p.t_to_s)}," + ",".join(f"{v:.9e}" for v in c) + "\n")
    d = root / "mav0" / folder
    atomic_write_text(d / "data.csv", buf.getvalue())
    _write_yaml(d / "sensor.yaml", sensor_yaml)


def write_camera_index(root: Path, cam: str, times_s: np.ndarray, sensor_yaml: dict[str, Any]) -> None:
    """``cam0``/``cam1`` ``data.csv`` (frame times and file names) and ``sensor.yaml``."""
    t = ns(times_s)
    text = CAM_HEADER + "\n" + "".join(f"{ti},{ti}.png\n" for ti in t)
    d = root / "mav0" / cam
    atomic_write_text(d / "data.csv", text)
    _write_yaml(d / "sensor.yaml", sensor_yaml)


# ----------------------------------------------------------------------------------------------- reading


@dataclass(frozen=True)
class Dataset:
    """A dataset folder read back as records."""

    root: Path
    imu: list[ImuSample]
    gps: list[GpsFix]
    baro: list[BaroSample]
    ground_truth: GroundTruthTrack | None  # None: the folder has no state_groundtruth_estimate0
    ideal_vo: list[RelativePose]  # mav0/ideal_vo0: truth with white per-frame noise
    camera_times_s: np.ndarray
    sensor_yaml: dict[str, dict[str, Any]]
    gps_reference: list[GpsFix] = field(default_factory=list)  # mav0/gps0_reference; for scoring only
    ideal_vo_drift: list[RelativePose] = field(default_factory=list)  # mav0/ideal_vo1: with the VO's drift

    def relative_poses(self, folder: str) -> list[RelativePose]:
        """The ideal relative-pose stream of ``folder`` (one of ``IDEAL_VO_FOLDERS``)."""
        if folder not in IDEAL_VO_FOLDERS:
            raise DatasetError(f"{folder}: not an ideal-VO folder; allowed: {', '.join(IDEAL_VO_FOLDERS)}")
        return self.ideal_vo if folder == IDEAL_VO_FOLDERS[0] else self.ideal_vo_drift


def read_rows(path: Path, ncols: int, values: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """A sensor CSV's rows: integer-exact timestamps [ns] (first column) and every column as float (N, ncols;
    (N, 0) when not ``values``: a camera index, whose second column is a file name).

    Checks every row before any is used: a missing or non-text file, a row with the wrong number of columns
    (a file cut mid-line) or a cell that is not a number is a ``DatasetError`` naming file and line. NaN cells
    are numbers here: the estimator rejects and counts those records.
    """
    if not path.is_file():
        raise DatasetError(f"{path}: missing")
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise DatasetError(f"{path}: not a text (CSV) file") from None
    numbered = [(i, ln) for i, ln in enumerate(text.splitlines(), 1) if ln.strip() and ln[0] != "#"]
    if text and not text.endswith("\n"):  # every writer ends its rows with a newline; a cut may end mid-number
        raise DatasetError(
            f"{path}:{text.count(chr(10)) + 1}: the last row has no line end: the file is cut short?"
            " (end it with a newline if the row is complete)"
        )
    for i, ln in numbered:
        if ln.count(",") != ncols - 1:
            cut = " (the file ends mid-row: cut short?)" if i == numbered[-1][0] else ""
            raise DatasetError(f"{path}:{i}: expected {ncols} columns, found {ln.count(',') + 1}{cut}")
    lines = [ln for _, ln in numbered]
    try:
        t_ns = np.array([int(ln.split(",", 1)[0]) for ln in lines], dtype=np.int64)
        if not values:
            return t_ns, np.zeros((len(lines), 0))
        data = np.loadtxt(lines, delimiter=",", ndmin=2, dtype=float) if lines else np.zeros((0, ncols))
    except ValueError:
        raise DatasetError(_first_bad_cell(path, numbered)) from None
    return t_ns, data.reshape(-1, ncols)


def _first_bad_cell(path: Path, numbered: list[tuple[int, str]]) -> str:
    """Where a CSV holds a cell that is not a number (the slow search, on error only)."""
    for i, ln in numbered:
        cells = ln.split(",")
        if not _is_number(cells[0], int):
            return f"{path}:{i}: the timestamp {cells[0][:30]!r} is not an integer [ns]"
        if (bad := next((c for c in cells[1:] if not _is_number(c, float)), None)) is not None:
            return f"{path}:{i}: {bad[:30]!r} is not a number"
    return f"{path}: unreadable rows"


def _count(value: float) -> int:
    return int(value) if np.isfinite(value) else 0


def _is_number(text: str, kind: type) -> bool:
    try:
        kind(text)
    except ValueError:
        return False
    return True


def _yaml(path: Path) -> dict[str, Any]:
    if not path.is_file():
        return {}
    return yaml.safe_load(path.read_text()) or {}


def read_dataset(root: str | Path) -> Dataset:
    """Read every stream of a dataset folder written by this module."""
    root = Path(root)
    m = root / "mav0"
    if not m.is_dir():
        raise DatasetError(f"{root}: not a dataset folder (no mav0/)")
    sensors = {d.name: _yaml(d / "sensor.yaml") for d in sorted(m.iterdir()) if d.is_dir()}

    imu_t, imu_d = read_rows(m / "imu0" / "data.csv", 7)
    imu = [ImuSample(t / 1e9, r[1:4].copy(), r[4:7].copy()) for t, r in zip(imu_t.tolist(), imu_d, strict=True)]

    gps: list[GpsFix] = []
    gps_latency = float(sensors.get("gps0", {}).get("latency_s", 0.0))
    if (m / "gps0").is_dir():  # absent from a real EuRoC sequence
        gps = _read_gps(m / "gps0" / "data.csv", gps_latency)
    ref_csv = m / "gps0_reference" / "data.csv"  # every fix the receiver made, outages included (scoring only)
    gps_reference = _read_gps(ref_csv, gps_latency) if ref_csv.is_file() else []

    baro: list[BaroSample] = []
    if (m / "baro0").is_dir():
        baro_latency = float(sensors.get("baro0", {}).get("latency_s", 0.0))
        baro_t, baro_d = read_rows(m / "baro0" / "data.csv", 3)
        baro = [
            BaroSample(t, t + baro_latency, r[1], r[2]) for t, r in zip((baro_t / 1e9).tolist(), baro_d, strict=True)
        ]

    gt = _read_ground_truth(m, sensors)

    ideal_vo, ideal_vo_drift = (read_relative_poses(m / folder, sensors) for folder in IDEAL_VO_FOLDERS)

    cam_csv = m / "cam0" / "data.csv"
    cam_t = read_rows(cam_csv, 2, values=False)[0] / 1e9 if cam_csv.is_file() else np.zeros(0)
    return Dataset(root, imu, gps, baro, gt, ideal_vo, cam_t, sensors, gps_reference, ideal_vo_drift)


def read_relative_poses(folder: Path, sensors: dict[str, dict[str, Any]]) -> list[RelativePose]:
    """A relative-pose folder (``write_relative_poses``'s columns; latency from ``sensors[folder name]``); empty
    where the folder has no data.csv."""
    path = folder / "data.csv"
    if not path.is_file():
        return []
    latency = float(sensors.get(folder.name, {}).get("latency_s", 0.0))
    iu = np.triu_indices(6)
    vo_t, vo_d = read_rows(path, 2 + 3 + 4 + 21)
    out = []
    for t_from_ns, row in zip(vo_t.tolist(), vo_d, strict=True):
        t0, t1, v = t_from_ns / 1e9, int(row[1]) / 1e9, row[2:]  # t_to [ns] < 2**53: exact as a float
        cov = np.zeros((6, 6))
        cov[iu] = v[7:]
        cov = cov + np.triu(cov, 1).T
        out.append(RelativePose(t0, t1, so3.R_from_quat_xyzw(v[3:7]), v[0:3], cov, t1 + latency, mode="ideal"))
    return out


def _read_gps(path: Path, latency_s: float) -> list[GpsFix]:
    """GPS fixes of one file; a non-finite satellite count reads as 0 satellites (the fix is rejected as unhealthy
    or NaN)."""
    gps_t, gps_d = read_rows(path, 11)
    return [
        GpsFix(t, t + latency_s, r[1], r[2], r[3], r[4:7].copy(), r[7], r[8], _count(r[9]), r[10])
        for t, r in zip((gps_t / 1e9).tolist(), gps_d, strict=True)
    ]


def _read_ground_truth(m: Path, sensors: dict[str, dict[str, Any]]) -> GroundTruthTrack | None:
    """Our 23 columns, or EuRoC's 17 (angular rate and specific force unknown: NaN); None without the folder."""
    gt_path = m / "state_groundtruth_estimate0" / "data.csv"
    if not gt_path.is_file():
        return None
    ncols = 17 if _n_columns(gt_path) == 17 else 23
    gt_t, g = read_rows(gt_path, ncols)
    if ncols == 17:
        g = np.column_stack([g, np.full((len(g), 6), np.nan)])
    q_xyzw = np.column_stack([g[:, 5:8], g[:, 4]])
    origin = sensors.get("state_groundtruth_estimate0", {}).get("origin", {})
    return GroundTruthTrack(
        t_s=gt_t / 1e9,
        p_wb_m=g[:, 1:4],
        R_wb=so3.R_from_quat_xyzw(q_xyzw).reshape(-1, 3, 3),
        v_w_m_s=g[:, 8:11],
        omega_b_rad_s=g[:, 17:20],
        f_b_m_s2=g[:, 20:23],
        b_g_rad_s=g[:, 11:14],
        b_a_m_s2=g[:, 14:17],
        origin_lat_deg=float(origin.get("lat_deg", 0.0)),
        origin_lon_deg=float(origin.get("lon_deg", 0.0)),
        origin_height_m=float(origin.get("height_m", 0.0)),
    )


def _n_columns(path: Path) -> int:
    """Columns of the first data row (0 for a file without rows)."""
    with path.open() as f:
        row = next((line for line in f if line.strip() and not line.startswith("#")), "")
    return len(row.split(",")) if row else 0
