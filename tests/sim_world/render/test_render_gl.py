"""No GL available: a clear GLUnavailableError naming the packages, not a crash (run in subprocesses)."""

import ctypes.util
import os
import subprocess
import sys
import textwrap

import pytest

SCRIPT = textwrap.dedent(
    """
    import sys
    {patch}
    from sim_world.render import GLUnavailableError
    from sim_world.render.gl import create_context
    {after}
    try:
        create_context(64, 48)
    except GLUnavailableError as e:
        print("GLUnavailableError:", e)
        sys.exit(3)
    print("context created")
    """
)


def _run(patch: str, mujoco_gl: str, after: str = "") -> subprocess.CompletedProcess:
    env = dict(os.environ, MUJOCO_GL=mujoco_gl)
    env.pop("PYOPENGL_PLATFORM", None)
    env.pop("MAVFUSION_GL", None)
    code = SCRIPT.format(patch=patch, after=after)
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(
    ("patch", "mujoco_gl"),
    [
        ("sys.modules['mujoco.egl'] = None  # the EGL loader cannot be imported", "egl"),
        ("sys.modules['mujoco.osmesa'] = None  # nor the OSMesa one", "osmesa"),
        ("", "glfw"),  # a windowed backend on a headless machine
        ("", "nonsense"),  # not a backend at all (MuJoCo's own import would raise on it)
    ],
)
def test_missing_gl_gives_the_clear_error(patch, mujoco_gl):
    out = _run(patch, mujoco_gl)
    assert out.returncode == 3, out.stdout + out.stderr
    assert "Traceback" not in out.stderr
    for pkg in ("libegl1", "libegl-mesa0", "libgl1-mesa-dri", "libosmesa6"):
        assert pkg in out.stdout


def test_configure_backend_respects_an_explicit_choice(monkeypatch):
    from sim_world.render.gl import configure_backend

    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    assert configure_backend() == "osmesa"


@pytest.mark.skipif(ctypes.util.find_library("OSMesa") is not None, reason="libOSMesa is installed here")
def test_requesting_an_uninstalled_library_gives_the_clear_error_and_mujoco_still_imports():
    out = _run("", "osmesa", after="import mujoco  # physics users are not broken by the request")
    assert out.returncode == 3, out.stdout + out.stderr
    assert "libOSMesa is not installed" in out.stdout and "libosmesa6" in out.stdout
    assert "Traceback" not in out.stderr
