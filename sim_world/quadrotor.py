"""The MuJoCo quadrotor over the terrain heightfield: model building and the airframe it describes.

The MJCF (``assets/quadrotor.xml``) is the one source of the airframe parameters; ``Airframe.from_model``
reads them back from the compiled model for the controller and mixer. Body ``quad`` is FLU with its origin
at the centre of mass; site ``imu`` is FRD (``measurements.so3.R_FRD_FLU``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from sim_world.terrain import Terrain

MJCF_PATH = Path(__file__).parent / "assets" / "quadrotor.xml"
ROTOR_NAMES = ("rotor0", "rotor1", "rotor2", "rotor3")
HFIELD_BASE_M = 20.0  # solid thickness below the lowest terrain point
STOPPED_BELOW_RAD_S = 50.0  # an ESC cannot hold a rotor slower than this: reported as stopped (0)


@dataclass(frozen=True)
class Airframe:
    """What the controller needs to know about the vehicle (FLU body frame, SI units)."""

    mass_kg: float
    inertia_kg_m2: np.ndarray  # (3,) principal moments about body x, y, z
    rotor_pos_m: np.ndarray  # (4, 3) rotor sites in body FLU
    rotor_spin: np.ndarray  # (4,) +1 counter-clockwise seen from above, -1 clockwise
    torque_per_thrust_m: float  # k_q / k_f: rotor drag torque per newton of thrust
    motor_time_constant_s: float
    max_thrust_newton: float  # per rotor
    thrust_coeff_newton_s2: float  # T = k_f * w^2
    drag_newton_s_m: np.ndarray  # (3,) linear drag along body x, y, z
    imu_pos_m: np.ndarray  # (3,) IMU site in body FLU
    gravity_m_s2: float

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> Airframe:
        body = model.body("quad").id
        rotor_ids = [model.actuator(n).id for n in ROTOR_NAMES]
        gears = model.actuator_gear[rotor_ids]
        kappa = np.abs(gears[:, 5])
        if not np.allclose(kappa, kappa[0]) or not np.allclose(gears[:, 2], 1.0):
            raise ValueError(f"{MJCF_PATH.name}: rotor gears must be (0 0 1 0 0 ±k) with one k, got {gears}")
        taus = model.actuator_dynprm[rotor_ids, 0]
        tmax = model.actuator_ctrlrange[rotor_ids, 1]
        drag_ids = [model.actuator(f"drag_{a}").id for a in "xyz"]
        return cls(
            mass_kg=float(model.body_subtreemass[body]),
            inertia_kg_m2=model.body_inertia[body].copy(),
            rotor_pos_m=np.array([model.site(n).pos for n in ROTOR_NAMES]),
            rotor_spin=-np.sign(gears[:, 5]),
            torque_per_thrust_m=float(kappa[0]),
            motor_time_constant_s=float(taus[0]),
            max_thrust_newton=float(tmax.min()),
            thrust_coeff_newton_s2=float(model.numeric("thrust_coefficient_N_s2").data[0]),
            drag_newton_s_m=-model.actuator_biasprm[drag_ids, 2],
            imu_pos_m=model.site("imu").pos.copy(),
            gravity_m_s2=float(-model.opt.gravity[2]),
        )

    def rotor_speed_rad_s(self, thrust_N: np.ndarray) -> np.ndarray:
        """Rotor speeds from thrusts (T = k_f w^2); below STOPPED_BELOW_RAD_S the rotor counts as stopped (0)."""
        w = np.sqrt(np.clip(thrust_N, 0.0, None) / self.thrust_coeff_newton_s2)
        return np.where(w < STOPPED_BELOW_RAD_S, 0.0, w)


def build_model(terrain: Terrain, physics_rate_hz: float = 500.0) -> mujoco.MjModel:
    """Compile the quadrotor with the terrain heightfield filled from ``terrain.heights_m``.

    The quad starts (qpos0) resting on its feet at the take-off point; keyframe ``hover`` holds it 10 m up.
    """
    if not 200.0 <= physics_rate_hz <= 5000.0:
        raise ValueError(f"physics_rate_hz: {physics_rate_hz} is out of range [200, 5000]")
    spec = mujoco.MjSpec.from_file(str(MJCF_PATH))
    H = terrain.heights_m
    lo, hi = float(H.min()), float(H.max())
    relief = max(hi - lo, 1e-3)
    half = terrain.config.size_m / 2.0
    hfield = spec.hfield("terrain")
    hfield.nrow, hfield.ncol = H.shape
    hfield.size = [half, half, relief, HFIELD_BASE_M]
    # Row index = y (north) from -half, column = x (east) from -half: MuJoCo's order too (checked by a ray test).
    hfield.userdata = ((H - lo) / relief).ravel().tolist()
    spec.geom("terrain").pos = [0.0, 0.0, lo]
    spec.option.timestep = 1.0 / physics_rate_hz
    return spec.compile()


def warnings_raised(data: mujoco.MjData) -> dict[str, int]:
    """MuJoCo warnings counted so far in ``data`` (name -> count); empty when none."""
    return {mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number > 0}
