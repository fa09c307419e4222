"""The variants without frames give the same bytes in the child process as in the run's own."""

from __future__ import annotations

import numpy as np
import pytest
from cheap_scenario import CHEAP

from measurements.euroc.dataset import DatasetError, read_dataset
from scenarios.child_variants import ChildVariants
from scenarios.runner import configure_estimator
from scenarios.spec import load_scenario
from scenarios.variants import run_variant
from sim_world.export import ensure_dataset


def test_child_process_gives_the_same_estimates_and_counts_its_cpu(tmp_path) -> None:
    path = tmp_path / "cheap.yaml"
    path.write_text(CHEAP)
    scenario = load_scenario(str(path))
    root, _ = ensure_dataset(scenario.sim, tmp_path / "cache", progress=False)
    ds = read_dataset(root)
    ekf = configure_estimator(scenario, ds)
    names = ("ekf_no_vo", "ekf_ideal_vo")
    with ChildVariants(names, root, ekf, scenario.vo) as child:
        results, cpu_s = child.result()
    assert list(results) == list(names) and cpu_s > 0
    for name in names:
        here = run_variant(name, ds, ekf, scenario.vo, None)
        for field in ("t_s", "p_nb_m", "R_nb", "v_n_m_s", "P_p_nb_m2"):
            assert np.array_equal(getattr(here.track, field), getattr(results[name].track, field)), (name, field)
        assert here.counters == results[name].counters
        assert len(here.updates) == len(results[name].updates)


def test_child_process_error_reaches_the_caller(tmp_path) -> None:
    path = tmp_path / "cheap.yaml"
    path.write_text(CHEAP)
    scenario = load_scenario(str(path))
    root, _ = ensure_dataset(scenario.sim, tmp_path / "cache", progress=False)
    ekf = configure_estimator(scenario, read_dataset(root))
    child = ChildVariants(("ekf_no_vo",), tmp_path / "no_such_dataset", ekf, scenario.vo)
    with child, pytest.raises(DatasetError, match="no_such_dataset"):  # the dataset reader's own error, here
        child.result()
