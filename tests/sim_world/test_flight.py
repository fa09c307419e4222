"""Flight simulation: tracking accuracy, a physically consistent IMU-site trace, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from measurements.so3 import log
from sim_world.controller import ControllerConfig
from sim_world.flight import FlightResult, simulate_flight
from sim_world.mission import MissionConfig, load_mission
from sim_world.terrain import Terrain
from sim_world.truth import GRAVITY_M_S2


@pytest.fixture(scope="module")
def mission() -> MissionConfig:
    return load_mission({"preset": "ci_low_altitude"})


@pytest.fixture(scope="module")
def flight(mission: MissionConfig) -> FlightResult:
    return simulate_flight(mission, Terrain())


def test_tracks_the_aggressive_reference(flight: FlightResult) -> None:
    """Bounds: the controller knows the airframe and gets flatness feedforward, so what is left comes from
    the 40 ms motor lag and the isotropic-drag approximation (measured about 5 mm RMSE, 2 cm max, 0.2 deg).
    Without the feedforward the errors are tens of centimetres: these bounds catch that."""
    t = flight.tracking
    assert t.position_rmse_m < 0.1
    assert t.position_max_m < 0.3
    assert t.velocity_rmse_m_s < 0.1
    assert t.attitude_rmse_deg < 2.0
    assert t.max_tilt_deg > 32.0  # the vehicle itself flew the ~35 deg bank reversals ...
    assert t.max_body_rate_deg_s > 110.0  # ... at ~120 deg/s


def test_trace_layout_and_rest_at_start(flight: FlightResult, mission: MissionConfig) -> None:
    tr = flight.trace
    n = len(tr)
    assert tr.dt_s == pytest.approx(0.002)
    assert n == 2 * len(flight.reference)
    np.testing.assert_allclose(tr.t_s, np.arange(n) * tr.dt_s)
    for a, shape in [(tr.p_w_m, (n, 3)), (tr.R_wb, (n, 3, 3)), (tr.rotor_speed_rad_s, (n, 4))]:
        assert a.shape == shape and np.isfinite(a).all()
    rest = tr.t_s < mission.segments[0].duration_s
    assert rest.sum() >= 1000  # at least 2 s still on the ground
    assert np.all(tr.rotor_speed_rad_s[rest] == 0.0)
    np.testing.assert_allclose(tr.f_b_m_s2[rest], [[0.0, 0.0, -GRAVITY_M_S2]] * rest.sum(), atol=1e-6)
    np.testing.assert_allclose(tr.R_wb[0], np.diag([1.0, -1.0, -1.0]), atol=1e-9)  # FRD, facing east
    assert np.abs(tr.omega_b_rad_s[rest]).max() < 1e-6
    hover_speed = np.sqrt(flight.airframe.mass_kg * GRAVITY_M_S2 / 4.0 / flight.airframe.thrust_coeff_newton_s2)
    airborne = np.median(tr.rotor_speed_rad_s[flight.reference.in_flight.repeat(2)], axis=0)
    np.testing.assert_allclose(airborne, hover_speed, rtol=0.25)


def test_lands_near_the_start_and_stops_the_motors(flight: FlightResult) -> None:
    tr = flight.trace
    assert np.linalg.norm(tr.p_w_m[-1, :2]) < 1.0
    assert np.all(tr.rotor_speed_rad_s[-200:] == 0.0)
    assert np.abs(tr.v_w_m_s[-200:]).max() < 1e-3


def test_acceleration_and_rate_are_consistent_with_the_motion(flight: FlightResult) -> None:
    """MuJoCo's semi-implicit Euler: v[k+1] = v[k] + dt a[k]; R[k+1] = R[k] exp(dt omega[k+1])."""
    tr = flight.trace
    dv = (tr.v_w_m_s[1:] - tr.v_w_m_s[:-1]) / tr.dt_s
    assert np.abs(dv - tr.a_w_m_s2[:-1]).max() < 0.02  # the IMU site is off the centre of mass
    idx = np.linspace(1, len(tr) - 2, 400).astype(int)
    for k in idx:
        w = log(tr.R_wb[k].T @ tr.R_wb[k + 1]) / tr.dt_s
        np.testing.assert_allclose(w, tr.omega_b_rad_s[k + 1], atol=1e-6)


def test_same_mission_same_bytes(flight: FlightResult, mission: MissionConfig) -> None:
    again = simulate_flight(mission, Terrain())
    for name in ("p_w_m", "R_wb", "v_w_m_s", "a_w_m_s2", "omega_b_rad_s", "rotor_speed_rad_s"):
        assert getattr(again.trace, name).tobytes() == getattr(flight.trace, name).tobytes()


def test_progress_bar_and_rates(capsys: pytest.CaptureFixture[str]) -> None:
    hop = load_mission({"segments": [{"type": "rest", "duration_s": 1.0}, {"type": "takeoff", "height_agl_m": 4.0}]})
    result = simulate_flight(hop, Terrain(), physics_rate_hz=1000.0, progress=True)
    assert "flight" in capsys.readouterr().err
    assert result.trace.dt_s == pytest.approx(0.001)
    assert result.reference.dt_s == pytest.approx(0.004)
    odd = simulate_flight(hop, Terrain(), physics_rate_hz=600.0, controller=ControllerConfig(rate_hz=250.0))
    assert odd.reference.dt_s == pytest.approx(1.0 / 300.0)  # every 2nd physics step
    assert len(odd.trace) == 2 * len(odd.reference)
    with pytest.raises(ValueError, match="physics_rate_hz"):
        simulate_flight(hop, Terrain(), physics_rate_hz=100.0)


@pytest.mark.slow
def test_paper_flight_tracking() -> None:
    result = simulate_flight(load_mission({"preset": "paper_flight"}), Terrain())
    assert result.trace.t_s[-1] >= 719.0
    assert result.tracking.position_rmse_m < 0.1 and result.tracking.position_max_m < 0.3
