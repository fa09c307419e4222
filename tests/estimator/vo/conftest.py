"""Shared synthetic sequences (rendered once per test session)."""

import pytest

from estimator.vo.synthetic import SyntheticSequence, make_sequence


@pytest.fixture(scope="session")
def low_sequence() -> SyntheticSequence:
    """10 m above the ground, 3 m/s: stereo mode."""
    return make_sequence(10.0, 30, seed=1)


@pytest.fixture(scope="session")
def high_sequence() -> SyntheticSequence:
    """150 m above the ground, 10 m/s: true disparity below 0.7 px everywhere (long-range mode)."""
    return make_sequence(150.0, 40, seed=2)
