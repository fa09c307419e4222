"""A few synthetic stereo frames (rendered once per session)."""

import pytest

from estimator.vo.synthetic import SyntheticSequence, make_sequence


@pytest.fixture(scope="session")
def low_sequence() -> SyntheticSequence:
    """10 m above the ground, 3 m/s."""
    return make_sequence(10.0, 4, seed=1)
