"""Stereo camera renderer of the simulated world (issue 3): textured terrain, objects, sky, sensor noise.

Importing this package selects the headless GL backend (``MUJOCO_GL``, EGL by default) before MuJoCo loads.

    renderer = StereoRenderer(RenderWorldConfig(), CameraConfig(), terrain, seed)
    frame = renderer.render(t_s, p_w, R_wb)           # StereoFrame, IMU pose: world ENU, body FRD
    p_w, R_wb, v_w, omega_b = poses_at(truth, frame_times(cam, 720.0))
    for frame in stream_frames(world, cam, terrain.config, seed, times, p_w, R_wb): ...   # worker process
    write_frames(frames, "<dataset>/mav0", cam.rate_hz)  # cam0/, cam1/ EuRoC layout
"""

from sim_world.render.gl import GLUnavailableError, configure_backend

configure_backend()

from sim_world.render.calibration import calibration_yaml, make_calibration  # noqa: E402
from sim_world.render.config import CameraConfig, RenderWorldConfig  # noqa: E402
from sim_world.render.dataset import (  # noqa: E402
    CleanFrameCache,
    read_frame,
    write_frame_index,
    write_frames,
    write_sensor_yaml,
)
from sim_world.render.poses import frame_times, poses_at  # noqa: E402
from sim_world.render.renderer import StereoRenderer  # noqa: E402
from sim_world.render.stream import RenderWorkerError, stream_frames  # noqa: E402

__all__ = [
    "CameraConfig",
    "CleanFrameCache",
    "GLUnavailableError",
    "RenderWorkerError",
    "RenderWorldConfig",
    "StereoRenderer",
    "calibration_yaml",
    "frame_times",
    "make_calibration",
    "poses_at",
    "read_frame",
    "stream_frames",
    "write_frame_index",
    "write_frames",
    "write_sensor_yaml",
]
