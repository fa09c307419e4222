"""``python -m estimator.run``: the paper's estimator on a real-format EuRoC sequence and on our export, the
same estimate as the scenario runner's for the same data, and a clear error for a disagreeing extrinsic."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from cheap_scenario import CHEAP

from estimator.dataset_run import run_on_dataset
from estimator.run import main
from estimator.vo.config import VoConfig
from measurements.euroc.dataset import read_dataset
from measurements.euroc.frames import iter_frames
from scenarios import run as scenario_cli
from scenarios.spec import TUNING_FILE, load_scenario
from scenarios.variants import run_ekf_variant
from sim_world.export import ensure_dataset


def test_real_euroc_format_imu_and_stereo(euroc_sequence, tmp_path, capsys) -> None:
    root, truth = euroc_sequence
    assert main([str(root), "--out", str(tmp_path)]) == 0
    assert "ekf:" in capsys.readouterr().out
    meta = json.loads((tmp_path / "ekf.json").read_text())
    assert meta["nav_origin"] is None and meta["frame"].endswith("first pose")
    assert meta["counters"]["vo_ok"] >= 30  # 50 frames at 10 Hz: nearly every one fused
    data = np.loadtxt(tmp_path / "ekf.tum")
    t, p = data[:, 0], data[:, 1:4]
    assert t[0] > 1.4e9 and np.allclose(p[0], 0.0, atol=1e-3)  # absolute stamps; the nav frame at the first pose
    # the distance flown and the climb (gravity fixes the vertical, the heading is free), against the truth
    p_w = np.column_stack([np.interp(t, truth["t_s"], truth["p_w"][:, k]) for k in range(3)])
    d_true, d_est = p_w[-1] - p_w[0], p[-1] - p[0]
    assert abs(np.linalg.norm(d_est) - np.linalg.norm(d_true)) < 0.03 * np.linalg.norm(d_true)
    assert abs(-d_est[2] - d_true[2]) < 0.2


def test_same_estimate_as_the_runners_variant(euroc_sequence) -> None:
    """estimator.run's path and scenarios.variants' ekf variant on the same folder: the same track."""
    root, _ = euroc_sequence
    ours = run_on_dataset(root, {}, VoConfig())
    runner = run_ekf_variant("ekf", read_dataset(root), ours.config, VoConfig(), iter_frames(root))
    assert np.array_equal(ours.result.track.p_nb_m, runner.track.p_nb_m)
    assert np.array_equal(ours.result.track.P_p_nb_m2, runner.track.P_p_nb_m2)


def test_our_export_gives_the_runners_file(tmp_path) -> None:
    """The runner's ekf_no_vo.tum and estimator.run's on the dataset it ran on, with the same tuning: same bytes."""
    path = tmp_path / "cheap.yaml"
    path.write_text(CHEAP + "variants: [ekf_no_vo]\n")
    assert scenario_cli.main([str(path), "--out", str(tmp_path / "run"), "--no-progress"]) in (0, 1)
    root, _ = ensure_dataset(load_scenario(str(path)).sim)
    assert main([str(root), "--out", str(tmp_path / "est"), "--config", str(TUNING_FILE)]) == 0
    for f in ("ekf_no_vo.tum", "ekf_no_vo.cov.csv"):
        assert (tmp_path / "est" / f).read_bytes() == (tmp_path / "run" / f).read_bytes(), f


def test_disagreeing_extrinsic_and_bad_input_are_clear_errors(euroc_sequence, tmp_path, capsys) -> None:
    root, _ = euroc_sequence
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text("estimator:\n  vo:\n    T_bc: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n")
    assert main([str(root), "--out", str(tmp_path / "o"), "--config", str(cfg)]) == 2
    err = capsys.readouterr().err
    assert "estimator.vo.T_bc" in err and "disagrees with the dataset's cam0/sensor.yaml T_BS" in err
    cfg.write_text("estimator:\n  gps: {enabled: true}\n")
    assert main([str(root), "--out", str(tmp_path / "o"), "--config", str(cfg)]) == 2
    assert "the dataset has no gps0" in capsys.readouterr().err
    cfg.write_text("ekf: {}\n")
    assert main([str(root), "--out", str(tmp_path / "o"), "--config", str(cfg)]) == 2
    assert "ekf: unknown key; allowed keys: estimator, vo" in capsys.readouterr().err
    assert main([str(tmp_path / "nowhere"), "--out", str(tmp_path / "o")]) == 2
    assert "not a dataset folder" in capsys.readouterr().err
    assert not Path(tmp_path / "o").exists()
