"""Fly a mission: MuJoCo physics at ``physics_rate_hz``, the geometric controller at its own rate (zero-order
hold), and the IMU-site kinematics of every physics step recorded as a ``PhysicsTrace``.

The kinematics come from MuJoCo sensors on the ``imu`` site (FRD): framepos, framequat, framelinvel, gyro and
framelinacc (MuJoCo's ``cacc``, which carries -g; gravity is added back to get the kinematic acceleration).
After ``mj_step`` the sensors hold the state at the start of that step, so row k of the trace is time k*dt.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np
from tqdm import tqdm

from measurements.so3 import R_FRD_FLU, R_from_quat_xyzw
from sim_world.controller import ControllerConfig, GeometricController
from sim_world.mission import MissionConfig
from sim_world.quadrotor import Airframe, build_model, warnings_raised
from sim_world.terrain import Terrain
from sim_world.trajectory import Reference, plan_reference
from sim_world.truth import G_W_M_S2, PhysicsTrace

SETTLE_S = 0.5  # physics run before t = 0 so that the feet rest in their contacts when recording starts


@dataclass(frozen=True)
class TrackingSummary:
    """Centre-of-mass tracking against the reference, over the in-flight samples (not rest/take-off/landing;
    a mission without such samples is scored over its motors-on samples)."""

    position_rmse_m: float
    position_max_m: float
    velocity_rmse_m_s: float
    attitude_rmse_deg: float  # against the flatness attitude of the reference (with isotropic drag)
    attitude_max_deg: float
    max_tilt_deg: float  # what the vehicle actually did, all samples
    max_body_rate_deg_s: float


@dataclass(frozen=True)
class FlightResult:
    trace: PhysicsTrace  # IMU site, every physics step
    reference: Reference  # at the controller rate
    tracking: TrackingSummary
    airframe: Airframe


def simulate_flight(
    mission: MissionConfig,
    terrain: Terrain,
    *,
    physics_rate_hz: float = 500.0,
    controller: ControllerConfig | None = None,
    progress: bool = False,
) -> FlightResult:
    """Plan the mission's reference, fly it with the geometric controller and record the physics trace.

    The controller runs every ``round(physics_rate_hz / controller.rate_hz)`` physics steps (at least one),
    so its actual rate, and the reference's, is ``physics_rate_hz`` divided by that.
    """
    requested = controller or ControllerConfig()
    # The controller ticks every `substeps` physics steps: the whole divisor nearest its configured rate.
    substeps = max(1, round(physics_rate_hz / requested.rate_hz))
    ctl_config = dataclasses.replace(requested, rate_hz=physics_rate_hz / substeps)
    model = build_model(terrain, physics_rate_hz)
    data = mujoco.MjData(model)
    airframe = Airframe.from_model(model)
    ctl = GeometricController(airframe, ctl_config)
    mujoco.mj_step(model, data, round(SETTLE_S * physics_rate_hz))
    data.time = 0.0
    rest_height_m = float(data.qpos[2])  # body origin above the take-off field, feet resting
    ref = plan_reference(mission, terrain, ctl_config.rate_hz, rest_height_m)
    drag_1_s = float(airframe.drag_newton_s_m[:2].mean()) / airframe.mass_kg  # horizontal drag dominates
    R_ref, omega_ref, domega_ref = ref.flat_attitude(airframe.gravity_m_s2, drag_1_s)
    table = np.column_stack([ref.p_w_m, ref.v_w_m_s, ref.a_w_m_s2, ref.yaw_rad, omega_ref, domega_ref])
    log = _fly(model, data, ctl, table, ref.motors_on, substeps, progress)
    if warnings := warnings_raised(data):
        raise RuntimeError(f"MuJoCo warnings during {mission.name}: {warnings}")
    trace = _trace(model, airframe, log)
    return FlightResult(trace, ref, _tracking(trace, ref, R_ref, airframe, substeps), airframe)


def _fly(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    ctl: GeometricController,
    table: np.ndarray,
    motors_on: np.ndarray,
    substeps: int,
    progress: bool,
) -> np.ndarray:
    """The hot loop: one controller tick, then ``substeps`` physics steps each logging the sensors."""
    n = table.shape[0]
    log = np.empty((n * substeps, model.nsensordata))
    qpos, qvel, ctrl, sensors = data.qpos, data.qvel, data.ctrl, data.sensordata
    chunk = max(1, round(ctl.config.rate_hz))  # progress bar updates once per simulated second
    with tqdm(total=n, desc="flight", unit="tick", disable=not progress, mininterval=0.5) as bar:
        for i in range(n):
            if motors_on[i]:
                q, w = qpos.tolist(), qvel.tolist()
                ctrl[:4] = ctl.thrusts_N(q[:3] + w[:3] + q[3:] + w[3:], table[i].tolist())
            else:
                ctrl[:4] = 0.0
            k = i * substeps
            for j in range(k, k + substeps):
                mujoco.mj_step(model, data)
                log[j] = sensors
            if i % chunk == chunk - 1:
                bar.update(chunk)
        bar.update(n - bar.n)
    return log


def _sensor(model: mujoco.MjModel, log: np.ndarray, name: str) -> np.ndarray:
    s = model.sensor(name)
    return log[:, s.adr[0] : s.adr[0] + s.dim[0]]


def _trace(model: mujoco.MjModel, airframe: Airframe, log: np.ndarray) -> PhysicsTrace:
    dt = float(model.opt.timestep)
    q_wxyz = _sensor(model, log, "imu_quat")
    thrust = np.column_stack([_sensor(model, log, f"thrust{i}") for i in range(4)])
    return PhysicsTrace(
        dt_s=dt,
        t_s=np.arange(log.shape[0]) * dt,
        p_w_m=_sensor(model, log, "imu_pos").copy(),
        R_wb=R_from_quat_xyzw(q_wxyz[:, [1, 2, 3, 0]]),
        v_w_m_s=_sensor(model, log, "imu_linvel").copy(),
        a_w_m_s2=_sensor(model, log, "imu_linacc") + G_W_M_S2,
        omega_b_rad_s=_sensor(model, log, "imu_gyro").copy(),
        rotor_speed_rad_s=airframe.rotor_speed_rad_s(thrust),
    )


def _tracking(
    trace: PhysicsTrace, ref: Reference, R_ref: np.ndarray, airframe: Airframe, substeps: int
) -> TrackingSummary:
    idx = np.arange(len(ref)) * substeps
    R_wB = trace.R_wb[idx] @ R_FRD_FLU  # FLU body attitude at the controller ticks
    lever_w = R_wB @ airframe.imu_pos_m  # IMU site from the centre of mass, world
    omega_w = np.einsum("nij,nj->ni", trace.R_wb[idx], trace.omega_b_rad_s[idx])
    p_com = trace.p_w_m[idx] - lever_w
    v_com = trace.v_w_m_s[idx] - np.cross(omega_w, lever_w)
    fly = ref.in_flight if ref.in_flight.any() else ref.motors_on  # a mission may be only a hop
    if not fly.any():
        fly = np.ones(len(ref), dtype=bool)
    e_p = np.linalg.norm(p_com - ref.p_w_m, axis=1)[fly]
    e_v = np.linalg.norm(v_com - ref.v_w_m_s, axis=1)[fly]
    cos_att = (np.einsum("nij,nij->n", R_ref, R_wB)[fly] - 1.0) / 2.0
    e_att = np.degrees(np.arccos(np.clip(cos_att, -1.0, 1.0)))
    tilt = np.degrees(np.arccos(np.clip(-trace.R_wb[:, 2, 2], -1.0, 1.0)))
    return TrackingSummary(
        position_rmse_m=float(np.sqrt(np.mean(e_p**2))),
        position_max_m=float(e_p.max()),
        velocity_rmse_m_s=float(np.sqrt(np.mean(e_v**2))),
        attitude_rmse_deg=float(np.sqrt(np.mean(e_att**2))),
        attitude_max_deg=float(e_att.max()),
        max_tilt_deg=float(tilt.max()),
        max_body_rate_deg_s=float(np.degrees(np.linalg.norm(trace.omega_b_rad_s, axis=1)).max()),
    )
