"""The software record of a run: the libraries' versions, and how a difference is named."""

from __future__ import annotations

import platform

import cv2
import mujoco
import pytest

from scenarios.software import render_vector_isa, software_versions, version_mismatch

X86 = platform.machine().lower() in ("x86_64", "amd64")


def test_versions_are_this_process_libraries_and_kernels() -> None:
    v = software_versions()
    assert set(v) == {
        "python", "mujoco", "opencv", "numpy", "scipy", "numpy_kernels", "openblas_kernels", "render_vector_isa"
    }  # fmt: skip
    assert v["mujoco"] == mujoco.__version__ and v["opencv"] == cv2.__version__
    if X86:  # the test process has the pinned kernels too (tests/conftest.py imports measurements first)
        assert v["numpy_kernels"] == "X86_V2" and v["openblas_kernels"] == "Nehalem"


@pytest.mark.parametrize(
    ("text", "isa"),
    [
        ("processor\t: 0\nflags\t\t: fpu sse sse2 avx avx2 fma\n", "avx"),
        ("flags\t\t: fpu sse sse2 sse4_1 sse4_2 avxfake\n", "sse"),  # a flag that only starts with avx is not it
        ("processor\t: 0\n", "unknown"),
    ],
)
def test_render_vector_isa_reads_the_cpu_flags(tmp_path, text, isa) -> None:
    (tmp_path / "cpuinfo").write_text(text)
    assert render_vector_isa(tmp_path / "cpuinfo") == isa
    assert render_vector_isa(tmp_path / "missing") == "unknown"


def test_a_mismatch_names_the_library_and_both_versions() -> None:
    assert version_mismatch(software_versions()) is None
    other = {**software_versions(), "mujoco": "0.0.1"}
    assert version_mismatch(other) == f"mujoco {mujoco.__version__} (the campaign's: 0.0.1)"
