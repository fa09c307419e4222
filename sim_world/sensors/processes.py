"""Vectorised noise processes shared by the sensor models (each call draws from the generator it is given)."""

from __future__ import annotations

import numpy as np
from scipy.signal import lfilter


def gauss_markov(n: int, dt_s: float, sigma: float, tau_s: float, rng: np.random.Generator, dim: int = 3) -> np.ndarray:
    """(n, dim) stationary first-order Gauss-Markov process, exact discretisation.

    x_k = phi x_(k-1) + sigma sqrt(1 - phi^2) w_k with phi = exp(-dt/tau), x_0 ~ N(0, sigma^2): the
    autocorrelation is sigma^2 exp(-|lag| / tau).
    """
    phi = float(np.exp(-dt_s / tau_s))
    x_prev = rng.standard_normal(dim) * sigma
    drive = rng.standard_normal((n, dim)) * (sigma * np.sqrt(1.0 - phi * phi))
    out, _ = lfilter([1.0], [1.0, -phi], drive, axis=0, zi=(phi * x_prev)[None, :])
    return out


def random_walk(n: int, dt_s: float, density: float, rng: np.random.Generator, dim: int = 3) -> np.ndarray:
    """(n, dim) random walk of a white rate with spectral density ``density`` [unit/s/sqrt(Hz)], starting at 0."""
    return np.cumsum(rng.standard_normal((n, dim)) * (density * np.sqrt(dt_s)), axis=0)
