"""Barometer update (Eq. 41-42): the height from ISA pressure, relative to the first reading, measures -p_d
(plus the optional height-bias state b_baro, beyond the paper: z = -p_d + b_baro).

The first reading after initialisation fixes the reference: ``height_ref_m`` is its ISA height and
``z_ref_m`` the filter's -p_d at that time (so z = h - height_ref + z_ref; the lever arm makes z_ref a few
centimetres, not exactly 0).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from estimator.state import IDX, NavState
from estimator.state_helper import MeasurementModel, StateHelper
from measurements import UpdateRecord, atmosphere

_D = 2  # down component of p


class BaroReference(NamedTuple):
    height_ref_m: float  # ISA height of the first reading
    z_ref_m: float  # -p_d of the filter at the first reading


def baro_height_m(pressure_pa: float) -> float:
    """ISA geopotential height [m] of a static pressure [Pa] (Eq. 41's measurement)."""
    return float(atmosphere.height_m_from_pressure_pa(pressure_pa))


def baro_model(x: NavState, height_m: float, ref: BaroReference, sigma_m: float, t_s: float, gate: float):
    """Residual z - (-p_d + b_baro) and H = (0 0 -1 0 ... 0 1) of Eq. 42 (the last entry: the bias slot)."""
    z = height_m - ref.height_ref_m + ref.z_ref_m
    H = np.zeros((1, IDX.dim))
    H[0, IDX.p_nb.start + _D] = -1.0
    H[0, IDX.b_baro.start] = 1.0
    r = np.array([z + x.p_nb[_D] - x.b_baro_m])
    return MeasurementModel("baro", t_s, r, H, np.array([[sigma_m * sigma_m]]), gate)


def update_baro(
    helper: StateHelper,
    x: NavState,
    P: np.ndarray,
    height_m: float,
    ref: BaroReference,
    sigma_m: float,
    t_s: float,
    gate: float,
) -> tuple[NavState, np.ndarray, UpdateRecord]:
    """Gated barometer update (Eq. 41-42)."""
    return helper.update(x, P, baro_model(x, height_m, ref, sigma_m, t_s, gate))
