import numpy as np
import pytest

from measurements import GroundTruthTrack
from measurements.so3 import exp
from sim_world.render.config import CameraConfig
from sim_world.render.poses import frame_times, poses_at


def test_frame_times_are_k_over_rate():
    t = frame_times(CameraConfig(), 720.0)
    assert len(t) == 7201 and t[0] == 0.0 and t[-1] == 720.0
    assert t[3] == 0.3 and np.all(np.round(t * 1e9) % 100_000_000 == 0)
    np.testing.assert_array_equal(frame_times(CameraConfig(), 1.0, 0.25), [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
    with pytest.raises(ValueError, match="before"):
        frame_times(CameraConfig(), 1.0, 2.0)


def _track(rate_hz=200.0, T=2.0):
    t = np.arange(int(T * rate_hz) + 1) / rate_hz
    w = np.array([0.1, -0.2, 0.5])
    n = len(t)
    return GroundTruthTrack(
        t_s=t,
        p_wb_m=np.c_[3.0 * t, np.sin(t), 10.0 + 0 * t],
        R_wb=np.stack([exp(w * ti) for ti in t]),
        v_w_m_s=np.c_[3.0 + 0 * t, np.cos(t), 0 * t],
        omega_b_rad_s=np.tile(w, (n, 1)),
        f_b_m_s2=np.zeros((n, 3)),
        b_g_rad_s=np.zeros((n, 3)),
        b_a_m_s2=np.zeros((n, 3)),
        origin_lat_deg=47.0,
        origin_lon_deg=8.0,
        origin_height_m=400.0,
    )


def test_poses_at_interpolates_position_and_rotation():
    track = _track()
    times = np.array([0.0, 0.1, 0.1234, 1.9999, 2.0])
    p, R, v, om = poses_at(track, times)
    np.testing.assert_allclose(p[:, 0], 3.0 * times, atol=1e-12)
    np.testing.assert_allclose(p[:, 1], np.sin(times), atol=1e-5)
    for ti, Ri in zip(times, R, strict=True):
        np.testing.assert_allclose(Ri, exp(np.array([0.1, -0.2, 0.5]) * ti), atol=1e-12)
    np.testing.assert_allclose(om, np.tile([0.1, -0.2, 0.5], (5, 1)))
    assert v.shape == (5, 3)
    with pytest.raises(ValueError, match="outside the ground truth"):
        poses_at(track, np.array([2.5]))
