"""Stereo camera renderer of the simulated world (issue 3): textured terrain, objects, sky, sensor noise.

Importing this package selects the headless GL backend (``MUJOCO_GL``, EGL by default) before MuJoCo loads.
"""

from sim_world.render.gl import GLUnavailableError, configure_backend

configure_backend()

from sim_world.render.calibration import calibration_yaml, make_calibration  # noqa: E402
from sim_world.render.config import CameraConfig, RenderWorldConfig  # noqa: E402
from sim_world.render.renderer import StereoRenderer  # noqa: E402

__all__ = [
    "CameraConfig",
    "GLUnavailableError",
    "RenderWorldConfig",
    "StereoRenderer",
    "calibration_yaml",
    "make_calibration",
]
