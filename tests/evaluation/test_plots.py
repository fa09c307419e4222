"""Plots: every figure is written, is a non-empty PNG, and no temporary file is left behind."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evaluation.plots import plot_errors, plot_nis, write_plots

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_write_plots(scored, tmp_path: Path) -> None:
    run = scored.run
    paths = write_plots(tmp_path / "plots", run.gt, run.estimates, scored.windows, run.updates)
    names = sorted(p.name for p in paths)
    assert names == sorted(
        ["error_ekf.png", "error_ekf_no_vo.png", "paths_ne.png", "altitude.png", "nis_ekf.png", "nis_ekf_no_vo.png"]
    )
    for p in paths:
        data = p.read_bytes()
        assert data.startswith(PNG_MAGIC) and len(data) > 10_000
    assert not list((tmp_path / "plots").glob(".*"))


def test_error_plot_without_covariance_and_nis_without_updates(tmp_path: Path) -> None:
    t = np.linspace(0.0, 10.0, 50)
    err = np.column_stack([np.sin(t), np.cos(t), t])
    p = plot_errors(tmp_path / "e.png", "vo_only", t, err, None, {"full": (0.0, 10.0)})
    assert p.read_bytes().startswith(PNG_MAGIC)
    q = plot_nis(tmp_path / "n.png", "vo_only", [], {"full": (0.0, 10.0), "gps_outage": (5.0, 10.0)})
    assert q.read_bytes().startswith(PNG_MAGIC)
