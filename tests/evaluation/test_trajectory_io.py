"""TUM and covariance files: round trip, run-folder re-read, clear errors on malformed files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from evaluation.synthetic import estimate_from_truth, random_walk_track
from evaluation.trajectory_io import (
    TrajectoryFileError,
    read_covariance,
    read_estimate,
    read_run,
    read_tum,
    write_covariance,
    write_estimate,
    write_ground_truth,
    write_tum,
)


def test_tum_round_trip(tmp_path: Path) -> None:
    gt = random_walk_track(20.0, 50.0, seed=1)
    write_tum(tmp_path / "a.tum", gt.t_s, gt.p_nb_m, gt.R_nb)
    back = read_tum(tmp_path / "a.tum")
    np.testing.assert_allclose(back.t_s, gt.t_s, atol=1e-6)
    np.testing.assert_allclose(back.p_nb_m, gt.p_nb_m, atol=1e-6)
    np.testing.assert_allclose(back.R_nb, gt.R_nb, atol=1e-8)
    lines = (tmp_path / "a.tum").read_text().splitlines()
    assert lines[0].startswith("#") and len(lines[1].split()) == 8
    q = np.array(lines[1].split()[4:], dtype=float)
    assert q[3] >= 0 and abs(np.linalg.norm(q) - 1) < 1e-8


def test_tum_writes_same_bytes(tmp_path: Path) -> None:
    gt = random_walk_track(5.0, 50.0, seed=2)
    write_tum(tmp_path / "a.tum", gt.t_s, gt.p_nb_m, gt.R_nb)
    write_tum(tmp_path / "b.tum", gt.t_s, gt.p_nb_m, gt.R_nb)
    assert (tmp_path / "a.tum").read_bytes() == (tmp_path / "b.tum").read_bytes()
    assert not list(tmp_path.glob(".*.tmp"))


def test_covariance_round_trip_is_symmetric(tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    A = rng.normal(size=(10, 3, 3))
    P = A @ A.transpose(0, 2, 1)
    t = np.arange(10) * 0.01
    write_covariance(tmp_path / "x.cov.csv", t, P)
    t_back, P_back = read_covariance(tmp_path / "x.cov.csv")
    np.testing.assert_allclose(t_back, t)
    np.testing.assert_allclose(P_back, P, rtol=1e-8)
    assert (tmp_path / "x.cov.csv").read_text().splitlines()[0] == "t,P_xx,P_xy,P_xz,P_yy,P_yz,P_zz"


def test_run_folder_re_read(tmp_path: Path) -> None:
    gt = random_walk_track(10.0, 200.0, seed=4)
    est = estimate_from_truth(gt, 100.0, (1.0, 2.0, 0.5), seed=5)
    write_ground_truth(tmp_path, gt)
    write_estimate(tmp_path, "ekf", est)
    gt_back, ests = read_run(tmp_path)
    assert list(ests) == ["ekf"]
    np.testing.assert_allclose(ests["ekf"].P_p_nb_m2, est.P_p_nb_m2, rtol=1e-8)
    np.testing.assert_allclose(ests["ekf"].p_nb_m, est.p_nb_m, atol=1e-6)
    np.testing.assert_allclose(gt_back.p_nb_m, gt.p_nb_m, atol=1e-6)


def test_estimate_without_covariance_file_has_zero_covariance(tmp_path: Path) -> None:
    gt = random_walk_track(2.0, 100.0, seed=6)
    write_tum(tmp_path / "vo_only.tum", gt.t_s, gt.p_nb_m, gt.R_nb)
    assert not np.any(read_estimate(tmp_path, "vo_only").P_p_nb_m2)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("1 2 3\n", "expected 8 columns"),
        ("0 0 0 0 0 0 0 1\n0 0 0 0 0 0 x 1\n", ":2: not a number"),
        ("1 0 0 0 0 0 0 1\n0 0 0 0 0 0 0 1\n", "not strictly increasing"),
        ("# only a comment\n", "no data rows"),
    ],
)
def test_malformed_tum_is_named(tmp_path: Path, text: str, match: str) -> None:
    (tmp_path / "bad.tum").write_text(text)
    with pytest.raises(TrajectoryFileError, match=match):
        read_tum(tmp_path / "bad.tum")


def test_missing_ground_truth_is_named(tmp_path: Path) -> None:
    with pytest.raises(TrajectoryFileError, match="no ground truth"):
        read_run(tmp_path)
