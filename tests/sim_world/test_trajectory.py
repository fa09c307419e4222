"""Reference trajectory: smooth to jerk, consistent derivatives, terrain clearance, aggressive enough."""

from __future__ import annotations

import numpy as np
import pytest

from measurements.config import ConfigError
from sim_world.mission import MissionConfig, load_mission
from sim_world.terrain import Terrain
from sim_world.trajectory import Reference, plan_reference

REST_HEIGHT_M = 0.15
RATE_HZ = 250.0


@pytest.fixture(scope="module")
def terrain() -> Terrain:
    return Terrain()


@pytest.fixture(scope="module")
def mission() -> MissionConfig:
    return load_mission({"preset": "ci_low_altitude"})


@pytest.fixture(scope="module")
def ref(mission: MissionConfig, terrain: Terrain) -> Reference:
    return plan_reference(mission, terrain, RATE_HZ, REST_HEIGHT_M)


def test_derivatives_are_consistent(ref: Reference) -> None:
    """The analytic (Gaussian-kernel) derivatives against numerical derivatives of the level below."""
    for lower, upper in [(ref.p_w_m, ref.v_w_m_s), (ref.v_w_m_s, ref.a_w_m_s2), (ref.a_w_m_s2, ref.j_w_m_s3)]:
        numeric = np.gradient(lower, ref.dt_s, axis=0)[5:-5]
        assert np.abs(numeric - upper[5:-5]).max() < 1e-3 * max(1.0, np.abs(upper).max())
    yaw_rate = np.gradient(ref.yaw_rad, ref.dt_s)[5:-5]
    assert np.abs(yaw_rate - ref.yaw_rate_rad_s[5:-5]).max() < 1e-3


def test_jerk_is_continuous(ref: Reference) -> None:
    """C3: from sample to sample the jerk changes by a small fraction of its range (no jumps)."""
    step = np.abs(np.diff(ref.j_w_m_s3, axis=0)).max()
    assert step < 0.02 * np.abs(ref.j_w_m_s3).max()
    assert np.abs(np.diff(ref.yaw_rate_rad_s)).max() < 0.02 * np.abs(ref.yaw_rate_rad_s).max()


def test_keeps_min_clearance_above_terrain(ref: Reference, mission: MissionConfig, terrain: Terrain) -> None:
    feet_agl = ref.p_w_m[:, 2] - REST_HEIGHT_M - terrain.height_m(ref.p_w_m[:, 0], ref.p_w_m[:, 1])
    assert ref.in_flight.mean() > 0.7
    assert feet_agl[ref.in_flight].min() >= mission.min_clearance_m - 1e-6
    assert feet_agl.min() > -0.06  # take-off and landing: at most the landing sink below the ground


def test_starts_at_rest_with_motors_stopped(ref: Reference, mission: MissionConfig) -> None:
    n_rest = round(mission.segments[0].duration_s * RATE_HZ)
    assert not ref.motors_on[:n_rest].any() and ref.motors_on[n_rest]
    # within the far Gaussian tail of the take-off climb (the motors are off)
    np.testing.assert_allclose(ref.p_w_m[:n_rest], [[0.0, 0.0, REST_HEIGHT_M]] * n_rest, atol=1e-3)
    assert not ref.motors_on[-1]
    assert np.linalg.norm(ref.p_w_m[-1, :2]) < 1.0  # lands near the start


def test_aggressive_segment_reaches_35_deg_and_120_deg_s(ref: Reference, mission: MissionConfig) -> None:
    R_wB, omega, _ = ref.flat_attitude()
    i = mission.segment_types.index("figure_eight")
    seg = ref.segment_index == i
    tilt = np.degrees(np.arccos(R_wB[seg, 2, 2]))
    rate = np.degrees(np.linalg.norm(omega[seg], axis=1))
    assert 33.0 <= tilt.max() <= 40.0
    assert 110.0 <= rate.max() <= 160.0


def test_flatness_body_rate_matches_attitude_derivative(ref: Reference) -> None:
    """omega_B = vee(R^T dR/dt), with dR/dt by central differences of the flatness attitude."""
    R, omega, domega = ref.flat_attitude(drag_1_s=0.12)
    dR = (R[2:] - R[:-2]) / (2.0 * ref.dt_s)
    W = np.einsum("nji,njk->nik", R[1:-1], dR)
    numeric = 0.5 * np.stack([W[:, 2, 1] - W[:, 1, 2], W[:, 0, 2] - W[:, 2, 0], W[:, 1, 0] - W[:, 0, 1]], axis=1)
    assert np.abs(numeric - omega[1:-1]).max() < 2e-3
    assert np.abs(np.gradient(omega, ref.dt_s, axis=0) - domega).max() < 1e-9


def test_deterministic(mission: MissionConfig, terrain: Terrain, ref: Reference) -> None:
    again = plan_reference(mission, terrain, RATE_HZ, REST_HEIGHT_M)
    assert again.p_w_m.tobytes() == ref.p_w_m.tobytes()
    assert again.yaw_rad.tobytes() == ref.yaw_rad.tobytes()


def test_paper_flight_timeline(terrain: Terrain) -> None:
    m = load_mission({"preset": "paper_flight"})
    ref = plan_reference(m, terrain, 50.0, REST_HEIGHT_M)
    assert 719.0 <= ref.t_s[-1] <= 730.0
    climb = ref.segment_index == m.segment_types.index("climb")
    assert ref.t_s[climb][0] >= 380.0 and ref.t_s[climb][-1] <= 420.0  # the sharp climb at about 400 s
    high = ref.t_s > ref.t_s[climb][-1] + 10.0
    high &= ref.segment_index < m.segment_types.index("descent")
    assert ref.clearance_m[high].min() >= 100.0 and ref.clearance_m[high].max() <= 150.0
    low = ref.in_flight & (ref.t_s < ref.t_s[climb][0])
    assert ref.clearance_m[low].min() >= 5.0 and ref.clearance_m[low].max() <= 25.0


@pytest.mark.parametrize(("name", "t_min", "t_max"), [("ci_outage", 80, 100), ("ci_high_altitude", 90, 120)])
def test_ci_missions_are_short(name: str, t_min: float, t_max: float, terrain: Terrain) -> None:
    m = load_mission({"preset": name})
    ref = plan_reference(m, terrain, 50.0, REST_HEIGHT_M)
    assert t_min <= ref.t_s[-1] <= t_max
    if name == "ci_high_altitude":
        assert ref.clearance_m[ref.t_s < 40.0].max() >= 100.0


def test_rejects_paths_off_the_terrain_and_bad_order(terrain: Terrain) -> None:
    far = load_mission(
        {"segments": [{"type": "rest"}, {"type": "takeoff"}, {"type": "straight", "duration_s": 200, "speed_m_s": 12}]}
    )
    with pytest.raises(ConfigError, match="path reaches"):
        plan_reference(far, terrain, 50.0, REST_HEIGHT_M)
    bad = load_mission({"segments": [{"type": "rest"}, {"type": "takeoff"}, {"type": "rest"}]})
    with pytest.raises(ConfigError, match=r"segments\[2\] \(rest\): not allowed while flying"):
        plan_reference(bad, terrain, 50.0, REST_HEIGHT_M)
    low = load_mission({"segments": [{"type": "rest"}, {"type": "takeoff"}, {"type": "hover", "height_agl_m": 2.0}]})
    with pytest.raises(ConfigError, match=r"segments\[2\] \(hover\)\.height_agl_m: 2.0 is below min_clearance_m"):
        plan_reference(low, terrain, 50.0, REST_HEIGHT_M)
