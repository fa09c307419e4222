"""Headless OpenGL for the renderer: EGL by default (Mesa llvmpipe on CPU, the NVIDIA driver on a GPU),
OSMesa as the fallback, and one clear error when neither can be had.

``configure_backend()`` must run before ``mujoco`` is first imported (this package's ``__init__`` calls it):
MuJoCo picks its GL platform at import time from ``MUJOCO_GL``, and its import fails outright when that names
a library that is not installed. So a request that cannot be served is remembered in ``MAVFUSION_GL`` (which
worker processes inherit), MuJoCo is told ``MUJOCO_GL=disable`` (physics still works), and
``create_context`` raises ``GLUnavailableError`` naming the packages to install.
"""

from __future__ import annotations

import ctypes.util
import os
import sys

INSTALL_HINT = (
    "install the Debian packages for EGL (apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri) "
    "or for OSMesa (apt-get install libosmesa6), or set MUJOCO_GL=egl|osmesa to one that is installed"
)
_LIBS = {"egl": "EGL", "osmesa": "OSMesa"}
_WINDOWED = ("glfw", "glx", "enable", "enabled", "on", "true", "1")  # valid for MuJoCo, not headless
_REQUEST_VAR = "MAVFUSION_GL"


class GLUnavailableError(RuntimeError):
    """No headless OpenGL context can be created; the message names the packages to install."""


def _installed(backend: str) -> bool:
    return backend in _LIBS and ctypes.util.find_library(_LIBS[backend]) is not None


def configure_backend() -> str:
    """The requested GL backend: ``MUJOCO_GL`` if set, else egl when libEGL is found, else osmesa when
    libOSMesa is, else egl (which ``create_context`` then reports as missing)."""
    requested = os.environ.get(_REQUEST_VAR) or os.environ.get("MUJOCO_GL", "").strip().lower()
    if not requested:
        requested = next((b for b in _LIBS if _installed(b)), "egl")
    if "mujoco" not in sys.modules and not os.environ.get(_REQUEST_VAR):
        if _installed(requested) or requested in _WINDOWED:
            os.environ["MUJOCO_GL"] = requested
        else:
            os.environ[_REQUEST_VAR] = requested
            os.environ["MUJOCO_GL"] = "disable"
    return requested


def create_context(width_px: int, height_px: int):
    """A current offscreen GL context of the chosen backend, or ``GLUnavailableError``."""
    backend = configure_backend()
    if backend not in _LIBS:
        raise GLUnavailableError(f"MUJOCO_GL={backend!r} is not a headless backend (use egl or osmesa); {INSTALL_HINT}")
    if not _installed(backend):
        raise GLUnavailableError(f"MUJOCO_GL={backend!r}: lib{_LIBS[backend]} is not installed; {INSTALL_HINT}")
    try:
        if backend == "egl":
            from mujoco.egl import GLContext
        else:
            from mujoco.osmesa import GLContext
        ctx = GLContext(width_px, height_px)
        ctx.make_current()
    except Exception as e:  # PyOpenGL raises ImportError, RuntimeError, AttributeError or GLError here
        why = f"{type(e).__name__}: {e}"
        raise GLUnavailableError(f"cannot create an {backend} OpenGL context ({why}); {INSTALL_HINT}") from e
    return ctx
