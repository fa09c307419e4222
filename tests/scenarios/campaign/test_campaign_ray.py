"""The Ray backend gives the local pool's campaign byte for byte (skipped when Ray is not installed)."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("ray")

from test_campaign_run import CHEAP, RUN_FILES, without_timing

from scenarios.campaign import figures, run_campaign
from scenarios.campaign.plan import make_plan


def test_ray_and_local_backends_same_figures_same_bytes(tmp_path) -> None:
    path = tmp_path / "cheap.yaml"
    path.write_text(CHEAP)
    docs = {}
    for backend in ("local", "ray"):
        plan = make_plan(str(path), (1, 2), [], None, tmp_path / backend, tmp_path / "cache")
        docs[backend] = run_campaign(plan, tmp_path / backend, backend, n_jobs=2, log=lambda _: None)
        assert docs[backend]["cost"]["backend"] == backend
    assert figures(docs["local"]) == figures(docs["ray"])
    for seed in (1, 2):
        a, b = (tmp_path / backend / "runs" / "base" / f"seed_{seed}" for backend in ("local", "ray"))
        for f in RUN_FILES:
            assert (a / f).read_bytes() == (b / f).read_bytes(), (seed, f)
        ma, mb = (json.loads((d / "metrics.json").read_text()) for d in (a, b))
        assert without_timing(ma) == without_timing(mb)
