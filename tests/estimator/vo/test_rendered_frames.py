"""The VO on frames from the simulator's MuJoCo renderer (needs headless GL; a slow, render-marked check).

Measured (60 frames, no prior): 10 m ~1.5 % of the per-frame translation, 150 m ~5-8 % (long-range)
against ~20 % (static baseline only), NEES about 5-7 for the long-range configuration.
"""

import numpy as np
import pytest

from estimator.vo import LongRangeStereoVO, VoConfig
from estimator.vo.synthetic import default_calibration, flight_poses
from measurements import so3

pytestmark = [pytest.mark.render, pytest.mark.slow]
render = pytest.importorskip("sim_world.render")
terrain_mod = pytest.importorskip("sim_world.terrain")


@pytest.fixture(scope="module")
def renderer():
    try:
        r = render.StereoRenderer(render.RenderWorldConfig(), render.CameraConfig(), terrain_mod.Terrain(), seed=3)
    except render.GLUnavailableError as e:
        pytest.skip(str(e))
    yield r
    r.close()


def _sequence(renderer, altitude_m: float, n: int):
    T_wc_path = flight_poses(0.0, 3.0 if altitude_m < 50 else 10.0, n, 10.0)
    R_b_c_synthetic = default_calibration().T_bc[:3, :3]
    T_bc = renderer.calib.T_bc
    frames, T_wc = [], []
    terrain = terrain_mod.Terrain()
    for k in range(n):
        R_wb = T_wc_path[k, :3, :3] @ R_b_c_synthetic.T
        p = T_wc_path[k, :3, 3].copy()
        p[2] = float(terrain.height_m(p[0], p[1])) + altitude_m
        frames.append(renderer.render(0.1 * k, p, R_wb))
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R_wb @ T_bc[:3, :3], p + R_wb @ T_bc[:3, 3]
        T_wc.append(T)
    return frames, np.array(T_wc)


def _errors(frames, T_wc, config: VoConfig):
    vo = LongRangeStereoVO(config)
    t_err, dist, nees = [], [], []
    for k, f in enumerate(frames):
        out = vo.process(f, None)
        if out is None:
            continue
        T = np.linalg.inv(T_wc[k - 1]) @ T_wc[k]
        e = np.concatenate([out.p_c0c1_m - T[:3, 3], so3.log(T[:3, :3].T @ out.R_c0c1)])
        t_err.append(np.linalg.norm(e[:3]))
        dist.append(np.linalg.norm(T[:3, 3]))
        nees.append(e @ np.linalg.solve(out.cov, e))
    return np.sum(t_err) / np.sum(dist), np.mean(nees), vo.tracking_losses


def test_low_altitude_rendered(renderer) -> None:
    frames, T_wc = _sequence(renderer, 10.0, 60)
    rel, nees, losses = _errors(frames, T_wc, VoConfig(relative_to="previous_frame"))
    assert rel < 0.03 and 1.5 < nees < 15.0 and losses == 0


def test_high_altitude_rendered_long_range_beats_static(renderer) -> None:
    frames, T_wc = _sequence(renderer, 150.0, 60)
    rel_lr, nees, losses = _errors(frames, T_wc, VoConfig(relative_to="previous_frame"))
    rel_st, _, _ = _errors(frames, T_wc, VoConfig(long_range=False, relative_to="previous_frame"))
    assert rel_lr < 0.12 and 1.5 < nees < 15.0 and losses == 0
    assert rel_lr < 0.7 * rel_st
