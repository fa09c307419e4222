"""The software record of a run: the libraries' versions, and how a difference is named."""

from __future__ import annotations

import cv2
import mujoco

from scenarios.software import software_versions, version_mismatch


def test_versions_are_this_process_libraries() -> None:
    v = software_versions()
    assert set(v) == {"python", "mujoco", "opencv", "numpy", "scipy"}
    assert v["mujoco"] == mujoco.__version__ and v["opencv"] == cv2.__version__


def test_a_mismatch_names_the_library_and_both_versions() -> None:
    assert version_mismatch(software_versions()) is None
    other = {**software_versions(), "mujoco": "0.0.1"}
    assert version_mismatch(other) == f"mujoco {mujoco.__version__} (the campaign's: 0.0.1)"
