"""The physics trace: what the flight simulation hands to the sensor models and the ground-truth writer.

All arrays are sampled at the physics rate (``dt_s``), in the world frame ``w`` (ENU, take-off origin),
for the IMU site whose frame is body FRD. Sensor models read only this record.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

GRAVITY_M_S2 = 9.80665
G_W_M_S2 = np.array([0.0, 0.0, -GRAVITY_M_S2])  # gravity acceleration in world ENU


@dataclass(frozen=True)
class PhysicsTrace:
    """Kinematics of the IMU site at every physics step, and what the rotors did."""

    dt_s: float  # physics step
    t_s: np.ndarray  # (N,) time since scenario start
    p_w_m: np.ndarray  # (N, 3) IMU site position in world
    R_wb: np.ndarray  # (N, 3, 3) IMU site orientation (FRD) in world
    v_w_m_s: np.ndarray  # (N, 3) IMU site velocity in world
    a_w_m_s2: np.ndarray  # (N, 3) IMU site acceleration in world (kinematic, gravity not included)
    omega_b_rad_s: np.ndarray  # (N, 3) angular rate in body FRD
    rotor_speed_rad_s: np.ndarray  # (N, 4) rotor speeds (0 while the motors are stopped)

    @property
    def f_b_m_s2(self) -> np.ndarray:
        """(N, 3) true specific force in body FRD: R_wb^T (a_w - g_w); about (0, 0, -9.81) at rest."""
        return np.einsum("nji,nj->ni", self.R_wb, self.a_w_m_s2 - G_W_M_S2)

    def __len__(self) -> int:
        return int(self.t_s.shape[0])
