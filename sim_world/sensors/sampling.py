"""Physics-trace kinematics at arbitrary times: linear for vectors, slerp for the attitude."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from sim_world.truth import PhysicsTrace


@dataclass(frozen=True)
class Kinematics:
    """IMU-site kinematics at the times ``t_s`` (world ENU, body FRD)."""

    t_s: np.ndarray  # (M,)
    p_w_m: np.ndarray  # (M, 3)
    R_wb: np.ndarray  # (M, 3, 3)
    v_w_m_s: np.ndarray  # (M, 3)
    omega_b_rad_s: np.ndarray  # (M, 3)
    f_b_m_s2: np.ndarray  # (M, 3)


def clock_times(trace: PhysicsTrace, rate_hz: float) -> np.ndarray:
    """The times k / rate_hz (integer k) inside the trace: the sensors share one clock (DESIGN.md §2)."""
    k0 = int(np.ceil(trace.t_s[0] * rate_hz - 1e-9))
    k1 = int(np.floor(trace.t_s[-1] * rate_hz + 1e-9))
    return np.arange(k0, k1 + 1) / rate_hz


def interpolate_vectors(trace: PhysicsTrace, values: np.ndarray, t_s: np.ndarray) -> np.ndarray:
    """(M, d) linear interpolation of (N, d) trace values at ``t_s``."""
    return np.column_stack([np.interp(t_s, trace.t_s, values[:, j]) for j in range(values.shape[1])])


def kinematics_at(trace: PhysicsTrace, t_s: np.ndarray) -> Kinematics:
    """Trace kinematics at ``t_s`` (inside the trace)."""
    t = np.asarray(t_s, dtype=float)
    if t.size and (t.min() < trace.t_s[0] - 1e-9 or t.max() > trace.t_s[-1] + 1e-9):
        raise ValueError(
            f"times [{t.min():g}, {t.max():g}] s outside the trace [{trace.t_s[0]:g}, {trace.t_s[-1]:g}] s"
        )
    t = np.clip(t, trace.t_s[0], trace.t_s[-1])
    slerp = Slerp(trace.t_s, Rotation.from_matrix(trace.R_wb))
    return Kinematics(
        t_s=t,
        p_w_m=interpolate_vectors(trace, trace.p_w_m, t),
        R_wb=slerp(t).as_matrix(),
        v_w_m_s=interpolate_vectors(trace, trace.v_w_m_s, t),
        omega_b_rad_s=interpolate_vectors(trace, trace.omega_b_rad_s, t),
        f_b_m_s2=interpolate_vectors(trace, trace.f_b_m_s2, t),
    )
