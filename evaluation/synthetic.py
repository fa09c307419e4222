"""Synthetic truth, estimates and update records with known statistics, for tests and the benchmark.

Nothing here simulates a vehicle: the truth is a smooth random walk, and each estimate is the truth plus
a stationary Gauss-Markov error whose covariance is exactly the covariance it reports (scaled by
``overconfidence`` to make it inconsistent), so that the metrics' expected values are known.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from evaluation.frames import NavTrack
from measurements import EstimateTrack, UpdateRecord


@dataclass(frozen=True, slots=True)
class SyntheticRun:
    gt: NavTrack  # truth rate
    estimates: dict[str, EstimateTrack]  # estimate rate
    updates: dict[str, list[UpdateRecord]]
    outages: list[tuple[float, float]]
    duration_s: float


def random_walk_track(duration_s: float, rate_hz: float, seed: int, speed_m_s: float = 5.0) -> NavTrack:
    """A smooth random-walk flight: velocity and attitude are low-pass-filtered white noise."""
    rng = np.random.default_rng(seed)
    n = round(duration_s * rate_hz) + 1
    dt = 1.0 / rate_hz
    t = np.arange(n) * dt
    alpha = dt / 5.0  # 5 s smoothing time constant
    v = np.zeros((n, 3))
    w = rng.normal(0.0, speed_m_s * np.sqrt(2.0 / alpha), (n, 3)) * np.array([1.0, 1.0, 0.2])
    for k in range(1, n):
        v[k] = (1.0 - alpha) * v[k - 1] + alpha * w[k]
    p = np.cumsum(v, axis=0) * dt
    euler = np.cumsum(rng.normal(0.0, 0.02, (n, 3)), axis=0) * np.array([0.05, 0.05, 1.0])
    R = Rotation.from_euler("ZYX", euler[:, ::-1]).as_matrix()
    return NavTrack(t_s=t, p_nb_m=p, R_nb=R, v_n_m_s=v)


def gauss_markov_error(sigma_m: np.ndarray, dt_s: float, tau_s: float, rng: np.random.Generator) -> np.ndarray:
    """(N, 3) first-order Gauss-Markov error with time-varying marginal 1-sigma ``sigma_m`` (N, 3)."""
    phi = np.exp(-dt_s / tau_s)
    z = np.empty_like(sigma_m)
    z[0] = rng.normal(size=3)
    noise = rng.normal(size=sigma_m.shape) * np.sqrt(1.0 - phi**2)
    for k in range(1, z.shape[0]):
        z[k] = phi * z[k - 1] + noise[k]
    return z * sigma_m


def estimate_from_truth(
    gt: NavTrack,
    rate_hz: float,
    sigma_m: np.ndarray | tuple[float, float, float],
    seed: int,
    tau_s: float = 2.0,
    overconfidence: float = 1.0,
) -> EstimateTrack:
    """Truth sampled at ``rate_hz`` plus Gauss-Markov error of 1-sigma ``sigma_m`` ((3,) or (N, 3)).

    The reported covariance is diag(sigma / overconfidence)^2: 1 gives a consistent estimate.
    """
    rng = np.random.default_rng(seed)
    step = round(1.0 / (rate_hz * float(gt.t_s[1] - gt.t_s[0])))
    idx = np.arange(0, gt.t_s.size, step)
    sigma = np.broadcast_to(np.asarray(sigma_m, dtype=float), (idx.size, 3))
    dt = float(gt.t_s[idx[1]] - gt.t_s[idx[0]])
    err = gauss_markov_error(sigma, dt, tau_s, rng)
    P = np.zeros((idx.size, 3, 3))
    P[:, [0, 1, 2], [0, 1, 2]] = (sigma / overconfidence) ** 2
    return EstimateTrack(
        t_s=gt.t_s[idx], p_nb_m=gt.p_nb_m[idx] + err, R_nb=gt.R_nb[idx], v_n_m_s=gt.v_n_m_s[idx], P_p_nb_m2=P
    )


def outage_sigma(t_s: np.ndarray, outages: list[tuple[float, float]], base_m: float, growth_m_s: float) -> np.ndarray:
    """1-sigma per axis that grows linearly from ``base_m`` during each outage (z stays at base)."""
    s = np.full((t_s.size, 3), base_m)
    for t0, t1 in outages:
        inside = (t_s >= t0) & (t_s <= t1)
        s[inside, :2] += growth_m_s * (t_s[inside, None] - t0)
    return s


def gps_updates(t_s: np.ndarray, outages: list[tuple[float, float]], seed: int, rate_hz: float = 5.0) -> list:
    """GPS update records at ``rate_hz`` outside outages: NIS ~ chi^2(6), rejected above the 99.9 % gate."""
    rng = np.random.default_rng(seed)
    gate = 22.46  # chi^2(6) 99.9 %
    out = []
    for t in np.arange(t_s[0], t_s[-1], 1.0 / rate_hz):
        if any(t0 <= t <= t1 for t0, t1 in outages):
            continue
        r = rng.normal(size=6)
        nis = float(r @ r)
        ok = nis <= gate
        out.append(UpdateRecord("gps", float(t), ok, "ok" if ok else "chi2", r, np.eye(6), nis, gate))
    return out


def synthetic_run(
    duration_s: float = 720.0, seed: int = 7, outages: list[tuple[float, float]] | None = None
) -> SyntheticRun:
    """A run shaped like ``gps_outage_500s``: truth at 200 Hz, ``ekf`` and ``ekf_no_vo`` at 100 Hz.

    Default outage: the last 220/720 of the run (500 s to the end for 720 s), GPS never returns.
    """
    outages = [(duration_s * 500.0 / 720.0, duration_s)] if outages is None else outages
    gt = random_walk_track(duration_s, 200.0, seed)
    t_est = gt.t_s[::2]
    ekf = estimate_from_truth(gt, 100.0, outage_sigma(t_est, outages, 0.8, 0.01), seed + 1)
    no_vo = estimate_from_truth(gt, 100.0, outage_sigma(t_est, outages, 0.8, 1.0), seed + 2)
    updates = {"ekf": gps_updates(t_est, outages, seed + 3), "ekf_no_vo": gps_updates(t_est, outages, seed + 4)}
    return SyntheticRun(gt, {"ekf": ekf, "ekf_no_vo": no_vo}, updates, outages, duration_s)
