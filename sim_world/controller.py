"""Geometric SE(3) tracking controller (Lee, Leok, McClamroch, CDC 2010) and the quad-X mixer.

Frames: world ENU (z up), body FLU (thrust along +z_B), so Lee's NED equations appear with gravity
``+m g e3`` in the thrust vector. The controller uses ground truth (it flies the simulated vehicle; it is
not the estimator). Feedforward: reference acceleration, the vehicle's known linear drag, and the
reference body rate and its derivative from differential flatness (``sim_world.trajectory``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sim_world.quadrotor import Airframe


@dataclass(frozen=True)
class ControllerConfig:
    """Gains normalised by mass (position) and inertia (attitude), so they are natural frequencies squared."""

    rate_hz: float = field(default=250.0, metadata={"range": (50.0, 1000.0)})  # zero-order hold between ticks
    k_pos_1_s2: float = field(default=9.0, metadata={"range": (0.0, 400.0)})
    k_vel_1_s: float = field(default=5.4, metadata={"range": (0.0, 100.0)})
    k_att_1_s2: float = field(default=150.0, metadata={"range": (1.0, 5000.0)})
    k_rate_1_s: float = field(default=20.0, metadata={"range": (0.1, 200.0)})
    max_tilt_deg: float = field(default=60.0, metadata={"range": (10.0, 85.0)})  # limit on the thrust direction


class Mixer:
    """Quad-X allocation: thrusts T (4,) <-> wrench (f, tau_x, tau_y, tau_z) in body FLU."""

    def __init__(self, airframe: Airframe) -> None:
        self.airframe = airframe
        x, y = airframe.rotor_pos_m[:, 0], airframe.rotor_pos_m[:, 1]
        self.allocation = np.vstack([np.ones(4), y, -x, -airframe.rotor_spin * airframe.torque_per_thrust_m])
        inv = np.linalg.inv(self.allocation)  # wrench = allocation @ T
        self._inv_fxy = [tuple(float(v) for v in row) for row in inv[:, :3]]
        self._inv_z = [float(v) for v in inv[:, 3]]

    def thrusts_N(self, f_N: float, tau_Nm: list[float]) -> list[float]:
        """Rotor thrusts for a wrench, within [0, thrust_max]: yaw torque is given up first, then clipped."""
        t_max = self.airframe.max_thrust_newton
        tx, ty, tz = tau_Nm
        T0 = [a * f_N + b * tx + c * ty for a, b, c in self._inv_fxy]
        dT = [d * tz for d in self._inv_z]
        alpha = 1.0
        for t0, dt in zip(T0, dT, strict=True):  # largest yaw share that keeps every rotor in range
            if dt > 0.0 and t0 + dt > t_max:
                alpha = min(alpha, max(t_max - t0, 0.0) / dt)
            elif dt < 0.0 and t0 + dt < 0.0:
                alpha = min(alpha, max(t0, 0.0) / -dt)
        return [min(max(t0 + alpha * dt, 0.0), t_max) for t0, dt in zip(T0, dT, strict=True)]


class GeometricController:
    """Lee et al. (2010) thrust f and moment M, with the drag and flatness feedforward of the module docstring.

    Written in scalar Python (no small-array numpy): it runs at every control tick of a 720 s flight.
    """

    def __init__(self, airframe: Airframe, config: ControllerConfig | None = None) -> None:
        self.airframe = airframe
        self.config = config or ControllerConfig()
        self.mixer = Mixer(airframe)
        self._J = [float(v) for v in airframe.inertia_kg_m2]
        self._D = [float(v) for v in airframe.drag_newton_s_m]
        self._sin_max_tilt = math.sin(math.radians(self.config.max_tilt_deg))
        self._cos_max_tilt = math.cos(math.radians(self.config.max_tilt_deg))

    def wrench(self, state: list[float], ref: list[float]) -> tuple[float, list[float]]:
        """Collective thrust [N] and body torque [N m] (FLU).

        ``state``: p_w (3), v_w (3), quaternion q_wB (w, x, y, z; MuJoCo order), omega_B (3) = 13 floats.
        ``ref``: p, v, a (world, 9), yaw [rad], omega_ref_B (3), domega_ref_B (3) = 16 floats.
        """
        c = self.config
        m, g = self.airframe.mass_kg, self.airframe.gravity_m_s2
        Jx, Jy, Jz = self._J
        px, py, pz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz = state
        rpx, rpy, rpz, rvx, rvy, rvz, rax, ray, raz, yaw, odx, ody, odz, adx, ady, adz = ref
        R = _quat_to_R(qw, qx, qy, qz)
        # Desired force (Lee's f b3_d, in ENU): PD + gravity + reference acceleration + drag compensation R D R^T v.
        vbx = R[0] * vx + R[3] * vy + R[6] * vz
        vby = R[1] * vx + R[4] * vy + R[7] * vz
        vbz = R[2] * vx + R[5] * vy + R[8] * vz
        dx, dy, dz = self._D[0] * vbx, self._D[1] * vby, self._D[2] * vbz
        kp, kv = c.k_pos_1_s2, c.k_vel_1_s
        Fx = m * (kp * (rpx - px) + kv * (rvx - vx) + rax) + R[0] * dx + R[1] * dy + R[2] * dz
        Fy = m * (kp * (rpy - py) + kv * (rvy - vy) + ray) + R[3] * dx + R[4] * dy + R[5] * dz
        Fz = m * (kp * (rpz - pz) + kv * (rvz - vz) + raz + g) + R[6] * dx + R[7] * dy + R[8] * dz
        f = max(Fx * R[2] + Fy * R[5] + Fz * R[8], 0.0)
        n = math.sqrt(Fx * Fx + Fy * Fy + Fz * Fz)
        b3x, b3y, b3z = Fx / n, Fy / n, Fz / n
        if b3z < self._cos_max_tilt:  # keep the thrust direction within max_tilt of vertical
            s = self._sin_max_tilt / math.hypot(b3x, b3y)
            b3x, b3y, b3z = b3x * s, b3y * s, self._cos_max_tilt
        # Desired attitude (Lee): b2 = b3 x b1c / |.|, b1 = b2 x b3.
        cy, sy = math.cos(yaw), math.sin(yaw)
        b2x, b2y, b2z = -b3z * sy, b3z * cy, b3x * sy - b3y * cy
        n = math.sqrt(b2x * b2x + b2y * b2y + b2z * b2z)
        b2x, b2y, b2z = b2x / n, b2y / n, b2z / n
        b1x, b1y, b1z = b2y * b3z - b2z * b3y, b2z * b3x - b2x * b3z, b2x * b3y - b2y * b3x
        # E = R_d^T R (row i of R_d^T = column i of R_d).
        E = [
            b1x * R[0] + b1y * R[3] + b1z * R[6],
            b1x * R[1] + b1y * R[4] + b1z * R[7],
            b1x * R[2] + b1y * R[5] + b1z * R[8],
            b2x * R[0] + b2y * R[3] + b2z * R[6],
            b2x * R[1] + b2y * R[4] + b2z * R[7],
            b2x * R[2] + b2y * R[5] + b2z * R[8],
            b3x * R[0] + b3y * R[3] + b3z * R[6],
            b3x * R[1] + b3y * R[4] + b3z * R[7],
            b3x * R[2] + b3y * R[5] + b3z * R[8],
        ]
        # Lee's errors: e_R = 1/2 vee(R_d^T R - R^T R_d), e_w = w - R^T R_d w_d; R^T R_d = E^T.
        eRx, eRy, eRz = 0.5 * (E[7] - E[5]), 0.5 * (E[2] - E[6]), 0.5 * (E[3] - E[1])
        wdx = E[0] * odx + E[3] * ody + E[6] * odz
        wdy = E[1] * odx + E[4] * ody + E[7] * odz
        wdz = E[2] * odx + E[5] * ody + E[8] * odz
        adbx = E[0] * adx + E[3] * ady + E[6] * adz
        adby = E[1] * adx + E[4] * ady + E[7] * adz
        adbz = E[2] * adx + E[5] * ady + E[8] * adz
        kR, kw = c.k_att_1_s2, c.k_rate_1_s
        # Lee's moment: M = -kR e_R - kW e_W + w x Jw - J (w x w_d - R^T R_d dw_d).
        tx = Jx * (-kR * eRx - kw * (wx - wdx) - (wy * wdz - wz * wdy) + adbx) + (Jz - Jy) * wy * wz
        ty = Jy * (-kR * eRy - kw * (wy - wdy) - (wz * wdx - wx * wdz) + adby) + (Jx - Jz) * wz * wx
        tz = Jz * (-kR * eRz - kw * (wz - wdz) - (wx * wdy - wy * wdx) + adbz) + (Jy - Jx) * wx * wy
        return f, [tx, ty, tz]

    def thrusts_N(self, state: list[float], ref: list[float]) -> list[float]:
        """Rotor thrust commands: ``wrench(state, ref)`` through the mixer."""
        f, tau = self.wrench(state, ref)
        return self.mixer.thrusts_N(f, tau)


def _quat_to_R(w: float, x: float, y: float, z: float) -> list[float]:
    """Row-major rotation matrix of a unit quaternion (w, x, y, z)."""
    return [
        1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
    ]  # fmt: skip
