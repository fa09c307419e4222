"""ISA standard atmosphere (troposphere, below 11 km): pressure <-> geopotential height.

Used by the barometer model (height -> pressure) and by the estimator's barometer update
(pressure -> height, paper Eq. 41). p = p0 (1 - L h / T0)^(g M / (R L)).
"""

from __future__ import annotations

import numpy as np

P0_PA = 101325.0  # sea-level standard pressure
T0_K = 288.15  # sea-level standard temperature
LAPSE_K_M = 0.0065  # temperature lapse rate
G0_M_S2 = 9.80665
M_KG_MOL = 0.0289644  # molar mass of dry air
R_J_MOL_K = 8.3144598
_EXP = G0_M_S2 * M_KG_MOL / (R_J_MOL_K * LAPSE_K_M)  # about 5.2559


def pressure_pa_from_height_m(h_m: np.ndarray | float) -> np.ndarray | float:
    """ISA static pressure [Pa] at geopotential height ``h_m`` [m] above mean sea level."""
    return P0_PA * (1.0 - LAPSE_K_M * np.asarray(h_m) / T0_K) ** _EXP


def height_m_from_pressure_pa(p_pa: np.ndarray | float) -> np.ndarray | float:
    """Inverse of :func:`pressure_pa_from_height_m`."""
    return T0_K / LAPSE_K_M * (1.0 - (np.asarray(p_pa) / P0_PA) ** (1.0 / _EXP))


def temperature_k_from_height_m(h_m: np.ndarray | float) -> np.ndarray | float:
    """ISA temperature [K] at height ``h_m`` [m]."""
    return T0_K - LAPSE_K_M * np.asarray(h_m)


def dpressure_dheight_pa_m(h_m: float) -> float:
    """d p / d h [Pa/m] at ``h_m`` (about -12 Pa/m near sea level)."""
    base = 1.0 - LAPSE_K_M * h_m / T0_K
    return float(-P0_PA * _EXP * LAPSE_K_M / T0_K * base ** (_EXP - 1.0))
