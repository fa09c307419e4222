import pytest

pytestmark = [pytest.mark.render, pytest.mark.slow]


def test_bench_runs_and_reports_everything(capsys):
    from sim_world.render.bench import main

    main(["--frames", "4", "--repeats", "1", "--no-texture-synthesis"])
    out = capsys.readouterr().out
    for needle in ("world build", "trivial scene", "single process,    10 m", "150 m AGL", "worker process", "RSS"):
        assert needle in out
