"""Fixtures shared across packages: a small EuRoC MAV sequence in the published format (made once)."""

from __future__ import annotations

# isort: off
import measurements  # noqa: F401  (first: measurements.cpu_baseline pins the numeric kernels before numpy loads)

# isort: on
from pathlib import Path

import pytest
from euroc_sequence import make_euroc_sequence


@pytest.fixture(scope="session")
def euroc_sequence(tmp_path_factory) -> tuple[Path, dict]:
    """(dataset folder, truth): IMU + raw stereo + 17-column truth, no GPS, no barometer (tests/euroc_sequence.py)."""
    root = tmp_path_factory.mktemp("euroc") / "MH_test"
    return root, make_euroc_sequence(root)
