"""The versions of the libraries that fly, draw, track and estimate, as one record (``metrics.json`` ``versions``).

MuJoCo's release moves the flight's last digits, and the VO's figures move with them (docs/tuning.md, "re-set
for the MuJoCo pin"); OpenCV's, NumPy's and SciPy's can do the same to the images, features and filters, and so
can the kernels NumPy and OpenBLAS choose by the CPU (``measurements.cpu_baseline``) and llvmpipe's vector width.
A run says what made it, and a campaign's finished run is reused only under the same versions and kernels.
"""

from __future__ import annotations

import functools
import os
import platform
from pathlib import Path

import cv2
import mujoco
import numpy as np
import scipy


def numpy_kernels() -> str:
    """NumPy's kernel sets in use: its baseline, then each dispatch target this process runs (``X86_V2``, pinned;
    ``X86_V2 X86_V3 X86_V4 AVX512_ICL`` on an AVX-512 CPU unpinned); ``unknown`` where NumPy does not say."""
    try:
        from numpy._core import _multiarray_umath as umath

        on = [t for t in umath.__cpu_dispatch__ if umath.__cpu_features__.get(t)]
        return " ".join([*umath.__cpu_baseline__, *on])
    except (ImportError, AttributeError):
        return "unknown"


def render_vector_isa(cpuinfo: Path = Path("/proc/cpuinfo")) -> str:
    """``avx`` or ``sse``: the vector width llvmpipe renders with (it renders alike on every CPU with AVX, not on
    one without); ``unknown`` where the CPU's flags cannot be read."""
    try:
        flags = next((line for line in cpuinfo.read_text().splitlines() if line.startswith("flags")), None)
    except OSError:
        flags = None
    if flags is None:
        return "unknown"
    return "avx" if "avx" in flags.split(":", 1)[-1].split() else "sse"


@functools.cache
def software_versions() -> dict[str, str]:
    """The versions of Python, MuJoCo, OpenCV, NumPy and SciPy in this process, NumPy's kernels
    (``numpy_kernels``), OpenBLAS's (its ``OPENBLAS_CORETYPE``; ``auto``: chosen by the CPU) and the render's
    vector ISA (``render_vector_isa``)."""
    return {
        "python": platform.python_version(),
        "mujoco": mujoco.__version__,
        "opencv": cv2.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "numpy_kernels": numpy_kernels(),
        "openblas_kernels": os.environ.get("OPENBLAS_CORETYPE") or "auto",
        "render_vector_isa": render_vector_isa(),
    }


def version_mismatch(expected: dict[str, str]) -> str | None:
    """A one-line account of where this process's versions differ from ``expected``; None when they agree."""
    here = software_versions()
    diffs = [f"{k} {here.get(k)} (the campaign's: {v})" for k, v in sorted(expected.items()) if here.get(k) != v]
    return ", ".join(diffs) or None
