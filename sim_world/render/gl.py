"""Headless OpenGL for the renderer: EGL by default (Mesa llvmpipe on CPU, the NVIDIA driver on a GPU),
OSMesa as the fallback, and one clear error when neither can be had.

``configure_backend()`` must run before ``mujoco`` is first imported (this package's ``__init__`` calls it):
MuJoCo picks its GL platform at import time from ``MUJOCO_GL``.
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


class GLUnavailableError(RuntimeError):
    """No headless OpenGL context can be created; the message names the packages to install."""


def configure_backend() -> str:
    """Choose ``MUJOCO_GL`` if unset: egl when libEGL is found, else osmesa when libOSMesa is, else egl."""
    chosen = os.environ.get("MUJOCO_GL", "").strip().lower()
    if not chosen:
        found = [name for name, lib in _LIBS.items() if ctypes.util.find_library(lib)]
        chosen = found[0] if found else "egl"
        if "mujoco" not in sys.modules:
            os.environ["MUJOCO_GL"] = chosen
    return chosen


def create_context(width_px: int, height_px: int):
    """A current offscreen GL context of the chosen backend, or ``GLUnavailableError``."""
    backend = configure_backend()
    if backend not in _LIBS:
        raise GLUnavailableError(f"MUJOCO_GL={backend!r} is not a headless backend (use egl or osmesa); {INSTALL_HINT}")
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
