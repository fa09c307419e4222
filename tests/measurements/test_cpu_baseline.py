"""The numeric kernels pinned before numpy loads: in every entry point's process, over the machine's own setting,
with an opt-out, and a warning where numpy came first."""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys

import pytest

from measurements.cpu_baseline import NATIVE, PINNED

pytestmark = pytest.mark.skipif(
    platform.machine().lower() not in ("x86_64", "amd64"), reason="the kernels are pinned on x86-64 only"
)
REPORT = "from scenarios.software import software_versions as v; import json; print(json.dumps(v()))"


def _python(code: str, **env: str) -> subprocess.CompletedProcess:
    base = {k: v for k, v in os.environ.items() if k not in (*PINNED, NATIVE)}
    return subprocess.run([sys.executable, "-c", code], env={**base, **env}, capture_output=True, text=True, check=True)


def test_a_process_gets_the_pinned_kernels_over_the_machines_own() -> None:
    # some machines set OPENBLAS_CORETYPE for their CPU: the pin goes over it, so every machine runs the same kernels
    versions = json.loads(_python(REPORT, OPENBLAS_CORETYPE="Haswell").stdout)
    assert versions["numpy_kernels"] == "X86_V2" and versions["openblas_kernels"] == "Nehalem"
    assert os.environ["NPY_DISABLE_CPU_FEATURES"] == PINNED["NPY_DISABLE_CPU_FEATURES"]  # this process, too


def test_native_kernels_on_request() -> None:
    versions = json.loads(_python(REPORT, OPENBLAS_CORETYPE="Haswell", **{NATIVE: "1"}).stdout)
    assert versions["openblas_kernels"] == "Haswell" and versions["numpy_kernels"].startswith("X86_V2")


def test_numpy_loaded_first_is_warned_about() -> None:
    assert "numpy was imported before mavfusion" in _python("import numpy; import measurements").stderr
    assert _python("import measurements; import numpy").stderr == ""
