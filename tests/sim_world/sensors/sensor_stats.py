"""Statistics for the sensor tests: overlapping Allan deviation, autocovariance, spectrum peaks."""

from __future__ import annotations

import numpy as np


def allan_deviation(x: np.ndarray, dt_s: float, tau_s: np.ndarray) -> np.ndarray:
    """Overlapping Allan deviation of the rate samples ``x`` (N,) at averaging times ``tau_s``."""
    theta = np.concatenate([[0.0], np.cumsum(x) * dt_s])
    out = []
    for tau in np.atleast_1d(tau_s):
        m = round(tau / dt_s)
        d = theta[2 * m :] - 2.0 * theta[m:-m] + theta[: -2 * m]
        out.append(np.sqrt(np.mean(d * d) / (2.0 * (m * dt_s) ** 2)))
    return np.array(out)


def autocovariance(x: np.ndarray, lag: int) -> float:
    """Sample autocovariance of ``x`` (N,) at ``lag`` samples."""
    x = x - x.mean()
    return float(np.mean(x[lag:] * x[: x.shape[0] - lag]))


def spectrum(x: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum (frequencies [Hz], magnitudes) of ``x`` (N,), Hann window."""
    w = np.hanning(x.shape[0])
    return np.fft.rfftfreq(x.shape[0], dt_s), np.abs(np.fft.rfft((x - x.mean()) * w))


def has_peak_at(freq_hz: np.ndarray, mag: np.ndarray, f0_hz: float, tol_hz: float = 0.5, factor: float = 20.0) -> bool:
    """Whether ``mag`` near ``f0_hz`` stands ``factor`` times above the median floor."""
    near = np.abs(freq_hz - f0_hz) <= tol_hz
    return bool(mag[near].max() > factor * np.median(mag))
