"""The benchmark runs end to end on a short synthetic run (no timing is asserted)."""

from __future__ import annotations

import pytest

from evaluation.bench import main


def test_bench_smoke(capsys: pytest.CaptureFixture[str]) -> None:
    main(["--duration", "20", "--repeats", "1"])
    out = capsys.readouterr().out
    assert "score (associate + metrics)" in out and "median" in out


def test_bench_rejects_bad_arguments() -> None:
    with pytest.raises(SystemExit):
        main(["--repeats", "0"])
