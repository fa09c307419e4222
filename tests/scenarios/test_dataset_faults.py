"""The fault catalogue on a dataset folder, through the reader a user's dataset goes through
(``measurements.euroc.dataset.read_dataset``) and the EKF: NaN, duplicate and out-of-order rows, an IMU gap, a file
cut short, a missing sensor folder. Bad rows are rejected and counted, never a crash; broken files are a
one-line ``DatasetError`` naming file and line."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from evaluation.frames import evaluation_origin, ground_truth_in_nav
from measurements.euroc.dataset import DatasetError, read_dataset
from scenarios.runner import configure_estimator
from scenarios.spec import scenario_from_dict
from scenarios.variants import run_ekf_variant
from sim_world.export import ensure_dataset

SEGMENTS = [
    {"type": "rest", "duration_s": 3.0},
    {"type": "takeoff", "height_agl_m": 8.0, "climb_rate_m_s": 2.0, "hold_s": 1.0},
    {"type": "straight", "duration_s": 10.0, "speed_m_s": 8.0, "height_agl_m": 10.0},
    {"type": "circle", "turns": 0.5, "tilt_deg": 30.0, "direction": "right", "speed_m_s": 8.0},
    {"type": "straight", "duration_s": 8.0, "speed_m_s": 8.0},
]
T_FAULT_S = 20.0  # the roll-in to the circle, GPS available (the flight lasts ~33 s)


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    """(scenario, dataset folder) of a ~40 s flight, simulated once into a private cache."""
    sc = scenario_from_dict(
        {
            "name": "faults",
            "seed": 5,
            "mission": {"preset": "ci_low_altitude", "segments": SEGMENTS},
            "variants": ["ekf_no_vo"],
        }
    )
    root, _ = ensure_dataset(sc.sim, tmp_path_factory.mktemp("cache"))
    return sc, root


@pytest.fixture()
def folder(clean, tmp_path) -> Path:
    """A private copy of the clean dataset folder to corrupt."""
    return Path(shutil.copytree(clean[1], tmp_path / "ds"))


def _rows(path: Path) -> tuple[list[str], list[str]]:
    lines = path.read_text().splitlines(keepends=True)
    return [ln for ln in lines if ln.startswith("#")], [ln for ln in lines if not ln.startswith("#")]


def _rewrite(path: Path, edit) -> None:
    head, rows = _rows(path)
    path.write_text("".join(head + edit(rows)))


def _t(row: str) -> float:
    return int(row.split(",", 1)[0]) / 1e9


def _nan_row(row: str) -> str:
    t, rest = row.split(",", 1)
    return t + "," + ",".join("nan" for _ in rest.split(",")) + "\n"


def _run(sc, root: Path):
    ds = read_dataset(root)
    cfg = configure_estimator(sc, ds)
    r = run_ekf_variant("ekf_no_vo", ds, cfg, sc.vo, None)
    origin, _ = evaluation_origin(ds.gps, ds.ground_truth, r.nav_origin, cfg.gps.t_bg_m)
    gt = ground_truth_in_nav(ds.ground_truth, origin)
    i = np.searchsorted(gt.t_s, r.track.t_s).clip(0, gt.t_s.size - 1)
    err = r.track.p_nb_m - gt.p_nb_m[i]
    sigma = np.sqrt(np.einsum("nii->ni", r.track.P_p_nb_m2))
    return r, err, sigma


def _within_3sigma(r, err, sigma, t0: float, t1: float) -> float:
    m = (r.track.t_s >= t0) & (r.track.t_s < t1)
    return float(np.mean(np.all(np.abs(err[m]) <= 3.0 * sigma[m], axis=1)))


@pytest.mark.parametrize("nan_s", [0.05, 0.5, 2.0])
def test_nan_imu_rows_are_rejected_counted_and_the_gap_bridged(clean, folder, nan_s) -> None:
    sc, _ = clean
    win = (T_FAULT_S, T_FAULT_S + nan_s)
    _rewrite(folder / "mav0/imu0/data.csv", lambda rows: [_nan_row(x) if win[0] <= _t(x) < win[1] else x for x in rows])
    r, err, sigma = _run(sc, folder)
    ref = _run(sc, clean[1])
    n_nan = r.counters["imu_nan"]
    assert n_nan == round(nan_s * 100)  # 100 Hz IMU
    assert r.counters.get("imu_gap", 0) + r.counters.get("imu_gap_long", 0) == 1
    assert ("imu_gap_long" in r.counters) == (nan_s > 1.0)  # longer than imu.max_gap_s: counted apart
    if nan_s > 1.0:  # counted and reported only: 2 s of a roll-in held blind is more than the EKF recovers from
        return
    # Right after the gap and a few seconds later, inside the 3-sigma bounds at least as often as the clean run
    # (which is itself outside them in height at times: its NEES is not 3 everywhere).
    for t0, t1 in ((win[1], win[1] + 3.0), (win[1] + 3.0, win[1] + 8.0)):
        assert _within_3sigma(r, err, sigma, t0, t1) >= min(0.95, _within_3sigma(*ref, t0, t1) - 0.05)
    assert np.abs(err[r.track.t_s > win[1]]).max() < 1.5 * np.abs(ref[1]).max()


def test_nan_gps_and_baro_rows_are_rejected_and_counted(clean, folder) -> None:
    sc, _ = clean
    for sensor, n in (("gps0", 3), ("baro0", 5)):
        _rewrite(
            folder / f"mav0/{sensor}/data.csv",
            # the first row too: the nav origin and the scoring origin must skip a NaN first fix
            lambda rows, n=n: [_nan_row(x) if k == 0 or 80 <= k < 79 + n else x for k, x in enumerate(rows)],
        )
    r, err, _ = _run(sc, folder)
    assert r.counters["gps_nan"] == 3 and r.counters["baro_nan"] == 5
    assert np.abs(err).max() < 3.0


def test_duplicate_rows_are_rejected_and_counted(clean, folder) -> None:
    sc, _ = clean
    _rewrite(folder / "mav0/imu0/data.csv", lambda rows: [*rows[:2000], rows[1999], *rows[2000:]])
    _rewrite(folder / "mav0/gps0/data.csv", lambda rows: [*rows[:60], rows[59], *rows[60:]])
    r, _, _ = _run(sc, folder)
    assert r.counters["imu_duplicate"] == 1 and r.counters["gps_duplicate"] == 1


def test_out_of_order_rows_are_put_in_time_order(clean, folder) -> None:
    """Rows are records with their own times: a row out of place in the file is taken in time order (the
    estimator's own out-of-order rejection is for records that arrive late: tests/estimator)."""
    sc, root = clean
    _rewrite(folder / "mav0/imu0/data.csv", lambda rows: rows[:1500] + rows[1501:1600] + [rows[1500]] + rows[1600:])
    r, _, _ = _run(sc, folder)
    ref, _, _ = _run(sc, root)
    assert not any("out_of_order" in k for k in r.counters)
    assert r.track.p_nb_m.tobytes() == ref.track.p_nb_m.tobytes()


def test_missing_imu_rows_are_a_bridged_gap(clean, folder) -> None:
    sc, _ = clean
    _rewrite(folder / "mav0/imu0/data.csv", lambda rows: [x for x in rows if not T_FAULT_S <= _t(x) < T_FAULT_S + 0.5])
    r, err, sigma = _run(sc, folder)
    assert r.counters["imu_gap"] == 1 and "imu_nan" not in r.counters
    assert _within_3sigma(r, err, sigma, T_FAULT_S + 3.5, T_FAULT_S + 8.5) >= 0.95


def test_a_file_cut_short_is_a_one_line_error_naming_file_and_line(folder) -> None:
    path = folder / "mav0/imu0/data.csv"
    text = path.read_text()
    path.write_text(text[: len(text) // 2 + 7])  # mid-row
    with pytest.raises(DatasetError, match=r"imu0/data.csv:\d+: the last row has no line end: the file is cut short\?"):
        read_dataset(folder)
    cut = text.index(",", text.rindex("\n", 0, len(text) // 2)) + 1  # a row's first cell, then a line end
    path.write_text(text[:cut] + "\n")
    with pytest.raises(DatasetError, match=r"imu0/data.csv:\d+: expected 7 columns, found \d \(.*cut short\?\)"):
        read_dataset(folder)


def _blank_cell(row: str, k: int, value: str = "") -> str:
    cells = row.rstrip("\n").split(",")
    cells[k] = value
    return ",".join(cells) + "\n"


def test_a_bad_cell_is_an_error_naming_file_and_line(folder) -> None:
    _rewrite(folder / "mav0/baro0/data.csv", lambda rows: [*rows[:9], _blank_cell(rows[9], 0, "oops"), *rows[10:]])
    with pytest.raises(DatasetError, match=r"baro0/data.csv:11: the timestamp 'oops' is not an integer"):
        read_dataset(folder)
    _rewrite(folder / "mav0/gps0/data.csv", lambda rows: [*rows[:4], _blank_cell(rows[4], 2), *rows[5:]])
    with pytest.raises(DatasetError, match=r"gps0/data.csv:6: '' is not a number"):
        read_dataset(folder)  # read before baro0


def test_a_missing_imu_folder_is_a_one_line_error(folder) -> None:
    shutil.rmtree(folder / "mav0" / "imu0")
    with pytest.raises(DatasetError, match=r"imu0/data.csv: missing$"):
        read_dataset(folder)


def test_missing_optional_sensor_folders_read_as_no_records(folder) -> None:
    """gps0, baro0 and ground truth are optional (a real EuRoC sequence has none of the first two)."""
    for sensor in ("gps0", "baro0", "state_groundtruth_estimate0"):
        shutil.rmtree(folder / "mav0" / sensor)
    ds = read_dataset(folder)
    assert ds.gps == [] and ds.baro == [] and ds.ground_truth is None and len(ds.imu) > 0
