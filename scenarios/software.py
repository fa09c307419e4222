"""The versions of the libraries that fly, draw, track and estimate, as one record (``metrics.json`` ``versions``).

MuJoCo's release moves the flight's last digits, and the VO's figures move with them (docs/tuning.md, "re-set
for the MuJoCo pin"); OpenCV's, NumPy's and SciPy's can do the same to the images, features and filters. A run
says what made it, and a campaign's finished run is reused only under the same versions.
"""

from __future__ import annotations

import functools
import platform

import cv2
import mujoco
import numpy as np
import scipy


@functools.cache
def software_versions() -> dict[str, str]:
    """``{"python", "mujoco", "opencv", "numpy", "scipy"}`` of this process."""
    return {
        "python": platform.python_version(),
        "mujoco": mujoco.__version__,
        "opencv": cv2.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
    }


def version_mismatch(expected: dict[str, str]) -> str | None:
    """A one-line account of where this process's versions differ from ``expected``; None when they agree."""
    here = software_versions()
    diffs = [f"{k} {here.get(k)} (the campaign's: {v})" for k, v in sorted(expected.items()) if here.get(k) != v]
    return ", ".join(diffs) or None
