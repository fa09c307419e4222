"""One set of numeric kernels on every x86-64 machine, so that a seed gives the same bytes on any of them.

NumPy (its AVX-512 kernels) and OpenBLAS (a kernel set per CPU family) choose their code when they load, by the
CPU they find, and kernels of other widths add in another order: the last bits differ. The VO turns a last bit
into another feature track, so a run on another CPU is another draw of the same seed, and a gate on a ten-seed
median passes on one machine and fails on the next (docs/tuning.md, "One set of numeric kernels").

Set before NumPy loads, these variables make NumPy take its x86-64-v2 baseline kernels and OpenBLAS its Nehalem
ones, which every CPU that NumPy runs on has, and Mesa's llvmpipe leave AVX-512 aside (it renders the same bytes
with AVX-512 and without, measured; with SSE4.1 only it renders others, and a CPU without AVX cannot be helped).
``measurements`` imports this module before anything else, and every package of the project imports ``measurements``
first; child processes (the render worker, a campaign's runs) inherit the variables. OpenCV's kernels give the same
bytes at every SIMD level (SSE4.2 against AVX-512, measured), so it is not pinned. The variables are set over any
value the environment had (some machines set ``OPENBLAS_CORETYPE`` for their own CPU); ``MAVFUSION_NATIVE_KERNELS=1``
leaves the environment as it is, for the machine's own kernels (faster, and not comparable with other machines).
"""

from __future__ import annotations

import os
import platform
import sys
import warnings

# NumPy's dispatch targets above its x86-64-v2 baseline (their names since NumPy 2.4, pyproject.toml's floor); a
# target this CPU lacks is skipped. OpenBLAS's Nehalem kernels need SSE4.2 only. Mesa's "avx" clears AVX-512 alone.
PINNED = {
    "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR",
    "OPENBLAS_CORETYPE": "Nehalem",
    "GALLIUM_OVERRIDE_CPU_CAPS": "avx",
}


NATIVE = "MAVFUSION_NATIVE_KERNELS"


def pin() -> None:
    """Set PINNED's variables (x86-64 only, and not where NATIVE is 1); warn where NumPy has loaded already."""
    if platform.machine().lower() not in ("x86_64", "amd64") or os.environ.get(NATIVE) == "1":
        return
    if "numpy" in sys.modules and os.environ.get("NPY_DISABLE_CPU_FEATURES") != PINNED["NPY_DISABLE_CPU_FEATURES"]:
        warnings.warn(
            "numpy was imported before mavfusion: it runs on this machine's own kernels, and a run's bytes may differ "
            "on another machine (import mavfusion's packages first, or set NPY_DISABLE_CPU_FEATURES and "
            "OPENBLAS_CORETYPE as measurements.cpu_baseline does; metrics.json versions.numpy_kernels says which ran)",
            stacklevel=2,
        )
    os.environ.update(PINNED)


pin()
