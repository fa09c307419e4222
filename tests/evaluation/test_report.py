"""report.md: Table 2 layout with the paper's numbers, gates, updates, timing and plot links."""

from __future__ import annotations

import copy
from pathlib import Path

from evaluation.report import render_report, write_report


def test_report_written_with_tables_and_links(scored, tmp_path: Path) -> None:
    (tmp_path / "plots").mkdir()
    (tmp_path / "plots" / "error_ekf.png").write_bytes(b"png")
    path = write_report(tmp_path / "report.md", scored.doc, [tmp_path / "plots" / "error_ekf.png"])
    text = path.read_text()
    assert text.startswith("# gps_outage_500s: FAILED")
    assert "paper Table 2 layout" in text and "paper Table 1 layout" in text
    assert "ekf_no_vo (80 s to 120 s, gps_outage)" in text
    assert "![error_ekf](plots/error_ekf.png)" in text
    assert "**FAIL**" in text and "FAIL ekf/full nees_pos_mean" in text
    assert "| ekf | gps |" in text  # acceptance statistics
    assert "55.0" in text  # timing


def test_paper_numbers_beside_matching_windows(scored) -> None:
    doc = copy.deepcopy(scored.doc)
    for v in doc["variants"].values():
        v["windows"]["gps_outage"].update(t0=500.0, t1=720.0)
    text = render_report(doc)
    ekf_row = next(line for line in text.splitlines() if line.startswith("| ekf (500 s to 720 s"))
    assert "3.5654 | 3.8767 | 0.5535" in ekf_row
    no_vo_row = next(line for line in text.splitlines() if line.startswith("| ekf_no_vo (500 s to 720 s"))
    assert "595.9539 | 141.5476 | 0.5973" in no_vo_row
    assert "5.8547 | 7.6728 | 4.5409" in text and "5.0012 | 21.1514 | 3.3277" in text


def test_paper_300_360_rows(scored) -> None:
    doc = copy.deepcopy(scored.doc)
    for v in doc["variants"].values():
        v["windows"]["gps_outage"].update(t0=300.0, t1=360.0)
    text = render_report(doc)
    assert "1.3782 | 2.2670 | 0.5859" in text and "19.8595 | 66.4899 | 0.6047" in text


def test_table_2_shows_both_truths(scored) -> None:
    doc = copy.deepcopy(scored.doc)
    w = doc["variants"]["ekf"]["windows"]["gps_outage"]
    w.update(t0=500.0, t1=720.0, truth={"paper": {"rmse_m": {"x": 1.25, "y": 2.5, "z": 0.125}}})
    text = render_report(doc)
    assert "| paper-truth x | paper-truth y | paper-truth z |" in text
    ekf_row = next(line for line in text.splitlines() if line.startswith("| ekf (500 s to 720 s"))
    assert "| 1.2500 | 2.5000 | 0.1250 | 3.5654 | 3.8767 | 0.5535 |" in ekf_row
    no_vo_row = next(line for line in text.splitlines() if line.startswith("| ekf_no_vo ("))
    assert "| — | — | — |" in no_vo_row  # not scored against the paper's truth
