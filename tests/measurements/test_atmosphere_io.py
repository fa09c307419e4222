from __future__ import annotations

import numpy as np
import pytest

from measurements import atmosphere
from measurements.io import atomic_write_text


def test_isa_round_trip_and_reference_values() -> None:
    h = np.linspace(-100.0, 3000.0, 50)
    assert np.allclose(atmosphere.height_m_from_pressure_pa(atmosphere.pressure_pa_from_height_m(h)), h, atol=1e-6)
    assert atmosphere.pressure_pa_from_height_m(0.0) == pytest.approx(101325.0)
    assert atmosphere.pressure_pa_from_height_m(1000.0) == pytest.approx(89874.6, rel=1e-4)  # ISA table


def test_dpressure_dheight_matches_finite_difference() -> None:
    h, eps = 350.0, 1e-3
    fd = (atmosphere.pressure_pa_from_height_m(h + eps) - atmosphere.pressure_pa_from_height_m(h - eps)) / (2 * eps)
    assert atmosphere.dpressure_dheight_pa_m(h) == pytest.approx(fd, rel=1e-7)


def test_atomic_write_leaves_no_partial_file(tmp_path) -> None:
    target = tmp_path / "out.txt"
    atomic_write_text(target, "first")
    with pytest.raises(RuntimeError):
        from measurements.io import atomic_open

        with atomic_open(target) as f:
            f.write("half")
            raise RuntimeError("boom")
    assert target.read_text() == "first"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_atomic_write_is_readable_like_a_plain_file(tmp_path) -> None:
    target = tmp_path / "metrics.json"
    atomic_write_text(target, "{}")
    assert target.stat().st_mode & 0o777 == 0o644
