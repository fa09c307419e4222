"""Reading stereo frames from an EuRoC folder, and the bench CLI on one."""

from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from estimator.vo import bench
from estimator.vo.synthetic import SyntheticSequence
from measurements.euroc.frames import iter_frames, read_calibration


def _write(root: Path, seq: SyntheticSequence, n: int, with_baseline: bool = True) -> None:
    c = seq.frames[0].calib
    for i, cam in enumerate(("cam0", "cam1")):
        d = root / "mav0" / cam
        (d / "data").mkdir(parents=True)
        T = c.T_bc.copy()
        T[:3, 3] += c.T_bc[:3, 0] * c.baseline_m * i
        meta = {"T_BS": {"cols": 4, "rows": 4, "data": T.ravel().tolist()}, "resolution": [c.width_px, c.height_px],
                "intrinsics": [c.fx_px, c.fy_px, c.cx_px, c.cy_px]}  # fmt: skip
        if with_baseline:
            meta["baseline_m"] = c.baseline_m
        (d / "sensor.yaml").write_text(yaml.safe_dump(meta))
        rows = ["#timestamp [ns],filename"]
        for f in seq.frames[:n]:
            t_ns = round(f.t_s * 1e9)
            cv2.imwrite(str(d / "data" / f"{t_ns}.png"), f.left if i == 0 else f.right)
            rows.append(f"{t_ns},{t_ns}.png")
        (d / "data.csv").write_text("\n".join(rows) + "\n")


@pytest.mark.parametrize("with_baseline", [True, False])
def test_round_trip(tmp_path: Path, low_sequence: SyntheticSequence, with_baseline: bool) -> None:
    _write(tmp_path, low_sequence, 3, with_baseline)
    calib = read_calibration(tmp_path)
    ref = low_sequence.frames[0].calib
    assert np.isclose(calib.baseline_m, ref.baseline_m) and calib.fx_px == ref.fx_px
    np.testing.assert_allclose(calib.T_bc, ref.T_bc)
    frames = list(iter_frames(tmp_path))
    assert len(frames) == 3 and np.isclose(frames[2].t_s, low_sequence.frames[2].t_s)
    np.testing.assert_array_equal(frames[1].right, low_sequence.frames[1].right)


def test_bench_on_dataset_and_bad_folder(tmp_path: Path, low_sequence: SyntheticSequence, capsys) -> None:
    _write(tmp_path / "ds", low_sequence, 4)
    assert bench.main([str(tmp_path / "ds"), "--frames", "4"]) == 0
    out = capsys.readouterr().out
    assert "ms/frame" in out and "optimisation" in out
    assert bench.main([str(tmp_path / "missing")]) == 2
    assert "sensor.yaml: missing" in capsys.readouterr().err


def test_raw_euroc_pair_is_rectified(euroc_sequence) -> None:
    """A raw pair (radtan, two T_BS, no baseline_m): the rectified calibration keeps the rig's geometry, and the
    rectified images line up (a feature's row is the same in both)."""
    root, truth = euroc_sequence
    calib = read_calibration(root)
    assert calib.baseline_m == pytest.approx(truth["calib"].baseline_m, rel=1e-9)
    np.testing.assert_allclose(calib.T_bc, truth["calib"].T_bc, atol=1e-9)  # parallel cameras: R1 = I
    frame = next(iter_frames(root, limit=1))
    assert frame.left.shape == (calib.height_px, calib.width_px) and frame.calib.fx_px == calib.fx_px
    orb = cv2.ORB_create(500)
    kl, dl = orb.detectAndCompute(frame.left, None)
    kr, dr = orb.detectAndCompute(frame.right, None)
    matches = cv2.BFMatcher(cv2.NORM_HAMMING, crossCheck=True).match(dl, dr)
    dv = np.array([kl[m.queryIdx].pt[1] - kr[m.trainIdx].pt[1] for m in matches])
    assert len(matches) > 50 and np.median(np.abs(dv)) < 0.5  # px: epipolar lines are rows
