"""Accuracy and consistency metrics per time window (the paper's Table 2 columns, plus ATE, RPE, NEES).

Errors are ``e = p_est - p_gt`` in the nav frame (x north, y east, z down). A window dict has the keys of
DESIGN.md §3 (``t0, t1, rmse_m{x,y,z}, ate_rmse_m, nees_pos_mean, within_3sigma{x,y,z}``) plus extras
(see :func:`window_metrics`). Numbers that need a covariance are None when the estimate has none.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence

import numpy as np
from scipy.stats import chi2

from evaluation.align import Alignment, Associated, align, associate
from evaluation.frames import NavTrack
from measurements import EstimateTrack, UpdateRecord

AXES = ("x", "y", "z")
TRUTHS = ("true", "paper")  # what a window is scored against: the simulator's truth, or the paper's (GPS + baro)
PAPER_TRUTH_KEYS = ("rmse_m", "ate_rmse_m", "rmse_horizontal_m", "max_error_m", "nees_pos_mean", "within_3sigma")
DEFAULT_SEGMENT_FRACTIONS = (0.1, 0.2, 0.3, 0.4, 0.5)
FULL_WINDOW = "full"
# The numbers of a window dict, by dotted path (what a gate may read; a test keeps this list and
# window_metrics in step), and those of each sensor's ``updates.<sensor>`` (plus ``rejected.<reason>``).
WINDOW_NUMBERS = (
    *("t0", "t1", "ate_rmse_m", "nees_pos_mean", "n_samples", "max_error_m", "rmse_horizontal_m"),
    *("rpe_drift_pct", "nees_n_eff"),
    *(f"{k}.{a}" for k in ("rmse_m", "within_3sigma") for a in AXES),
)
UPDATE_NUMBERS = ("n", "accepted", "acceptance_rate", "nis_mean", "nis_dof")


def make_windows(
    duration_s: float, outages: Sequence[tuple[float, float | None]] = ()
) -> dict[str, tuple[float, float]]:
    """``full`` = [0, duration] and one window per GPS outage (``gps_outage`` or ``gps_outage_1``, ...).

    An outage end of None (GPS never returns) or past the end is clipped to ``duration_s``.
    """
    if not np.isfinite(duration_s) or duration_s <= 0:
        raise ValueError(f"make_windows: duration_s must be a positive number, got {duration_s!r}")
    windows = {FULL_WINDOW: (0.0, float(duration_s))}
    clipped = []
    for i, (t0, t1) in enumerate(outages):
        end = float(duration_s) if t1 is None else min(float(t1), float(duration_s))
        if not (0.0 <= t0 < end):
            raise ValueError(f"make_windows: outages[{i}] = ({t0}, {t1}) is not inside [0, {duration_s}] s")
        clipped.append((float(t0), end))
    clipped.sort()
    for i, w in enumerate(clipped):
        windows["gps_outage" if len(clipped) == 1 else f"gps_outage_{i + 1}"] = w
    return windows


def rmse_per_axis(err_m: np.ndarray) -> dict[str, float]:
    """RMSE of each nav axis (paper Table 2: RMSE x, y, z)."""
    rms = np.sqrt(np.mean(np.asarray(err_m) ** 2, axis=0))
    return {k: float(v) for k, v in zip(AXES, rms, strict=True)}


def ate_rmse(err_m: np.ndarray) -> float:
    """Absolute trajectory error: RMSE of the 3-D position error norm."""
    return float(np.sqrt(np.mean(np.sum(np.asarray(err_m) ** 2, axis=1))))


def accumulated_distance(p_m: np.ndarray) -> np.ndarray:
    """Path length from the first sample to each sample (m), as evo's ``accumulated_distances``."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p_m, axis=0), axis=1))])


def segment_lengths(path_length_m: float, fractions: Iterable[float] = DEFAULT_SEGMENT_FRACTIONS) -> list[float]:
    """Segment lengths as fractions of the path length (rpg_trajectory_evaluation's default 10..50 %)."""
    return [float(f) * path_length_m for f in fractions if path_length_m > 0]


def rpe_pairs(p_ref_m: np.ndarray, delta_m: float, rel_tol: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """Index pairs (i, j>i) whose reference path distance is closest to ``delta_m`` (within rel_tol * delta).

    Every start index i is used: the same definition as evo's ``filter_pairs_by_path(all_pairs=True)`` with
    ``tol = rel_tol * delta`` on the reference trajectory (``pairs_from_reference=True``).
    """
    d = accumulated_distance(p_ref_m)
    n = d.size
    i = np.arange(n - 1)
    target = d[i] + delta_m
    k = np.searchsorted(d, target, side="left")
    above = np.minimum(k, n - 1)
    below = np.maximum(np.searchsorted(d, d[np.maximum(k - 1, 0)], side="left"), i + 1)
    use_below = (np.abs(d[below] - target) <= np.abs(d[above] - target)) | (k >= n)
    j = np.where(use_below, below, np.maximum(above, i + 1))
    ok = np.abs(d[j] - target) <= rel_tol * delta_m
    return i[ok], j[ok]


def rpe_translation_m(a: Associated, delta_m: float, rel_tol: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """Per pair of :func:`rpe_pairs`: translation norm of E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) (TUM RGB-D / evo
    RPE; Q truth, P estimate) and the pair's reference path distance, both in metres."""
    i, j = rpe_pairs(a.p_gt_m, delta_m, rel_tol)
    t_est = np.einsum("nki,nk->ni", a.R_est[i], a.p_est_m[j] - a.p_est_m[i])
    t_gt = np.einsum("nki,nk->ni", a.R_gt[i], a.p_gt_m[j] - a.p_gt_m[i])
    d = accumulated_distance(a.p_gt_m)
    return np.linalg.norm(t_est - t_gt, axis=1), d[j] - d[i]  # R_gt,rel^T in E preserves the norm


def rpe_drift(a: Associated, lengths_m: Iterable[float], rel_tol: float = 0.1) -> list[dict]:
    """Per segment length: pairs, mean drift (error / the pair's path distance, %), error RMSE (m)."""
    out = []
    for length in lengths_m:
        e, dist = rpe_translation_m(a, length, rel_tol)
        out.append(
            {
                "length_m": float(length),
                "n_pairs": int(e.size),
                "drift_pct_mean": float(np.mean(e / dist) * 100.0) if e.size else None,
                "error_rmse_m": float(np.sqrt(np.mean(e**2))) if e.size else None,
            }
        )
    return out


def nees_position(err_m: np.ndarray, P_p_nb_m2: np.ndarray) -> np.ndarray:
    """Position NEES e^T P^-1 e per sample (chi^2(3) for a consistent filter)."""
    return np.einsum("ni,ni->n", err_m, np.linalg.solve(P_p_nb_m2, err_m[..., None])[..., 0])


def effective_sample_size(x: np.ndarray, c: float = 5.0) -> float:
    """N / tau, tau the integrated autocorrelation time with Sokal's automatic window (M >= c tau(M))."""
    x = np.asarray(x, dtype=float)
    n = x.size
    if n < 4 or np.var(x) == 0.0:
        return float(n)
    y = x - x.mean()
    f = np.fft.rfft(y, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n]
    rho = acf / acf[0]
    tau = 2.0 * np.cumsum(rho) - 1.0  # tau(M) = 1 + 2 sum_{k=1..M} rho_k
    m = np.arange(n)
    hit = np.nonzero(m >= c * tau)[0]
    tau_hat = tau[hit[0]] if hit.size else tau[-1]
    return float(np.clip(n / max(tau_hat, 1.0), 1.0, n))


def nees_band_95(n_eff: float, dof: int = 3) -> tuple[float, float]:
    """Two-sided 95 % band of the mean of n_eff independent chi^2(dof) samples: chi^2(dof n_eff) / n_eff."""
    lo, hi = chi2.ppf([0.025, 0.975], dof * n_eff) / n_eff
    return float(lo), float(hi)


def within_3sigma(err_m: np.ndarray, P_p_nb_m2: np.ndarray) -> dict[str, float]:
    """Fraction of samples with |e_k| <= 3 sqrt(P_kk), per nav axis."""
    sigma = np.sqrt(np.diagonal(P_p_nb_m2, axis1=1, axis2=2))
    frac = np.mean(np.abs(err_m) <= 3.0 * sigma, axis=0)
    return {k: float(v) for k, v in zip(AXES, frac, strict=True)}


def update_statistics(updates: Iterable[UpdateRecord], t0: float = -np.inf, t1: float = np.inf) -> dict[str, dict]:
    """Per sensor in [t0, t1]: counts accepted / rejected by reason, acceptance rate, mean NIS, its dof."""
    by_sensor: dict[str, list[UpdateRecord]] = {}
    for u in updates:
        if t0 <= u.t_s <= t1:
            by_sensor.setdefault(u.sensor, []).append(u)
    out = {}
    for sensor, recs in sorted(by_sensor.items()):
        nis = np.array([u.nis for u in recs], dtype=float)
        nis = nis[np.isfinite(nis)]
        accepted = sum(u.accepted for u in recs)
        out[sensor] = {
            "n": len(recs),
            "accepted": accepted,
            "rejected": dict(sorted(Counter(u.reason for u in recs if not u.accepted).items())),
            "acceptance_rate": accepted / len(recs),
            "nis_mean": float(nis.mean()) if nis.size else None,
            "nis_dof": max(int(np.size(u.innovation)) for u in recs),  # rejected-before-model records are empty
        }
    return out


def window_metrics(
    a: Associated,
    t0: float,
    t1: float,
    updates: Iterable[UpdateRecord] | None = None,
    segment_fractions: Iterable[float] = DEFAULT_SEGMENT_FRACTIONS,
    segment_lengths_m: Iterable[float] | None = None,
) -> dict:
    """Metrics of the samples with t0 <= t <= t1.

    Extras beyond DESIGN.md §3: ``n_samples``, ``max_error_m``, ``rmse_horizontal_m`` (north-east),
    ``rpe_drift_pct`` (mean over segment lengths of the mean drift; segments are ``segment_lengths_m``
    when given, else ``segment_fractions`` of the window's ground-truth path length), ``rpe_segments``,
    ``nees_n_eff`` (effective number of independent NEES samples, Sokal's autocorrelation-time estimate),
    ``nees_band_95`` (95 % band of the mean NEES for ``nees_n_eff`` independent chi^2(3) samples),
    ``updates`` (when update records are given).
    """
    w = a.select((a.t_s >= t0) & (a.t_s <= t1))
    if w.t_s.size == 0:
        raise ValueError(f"window [{t0}, {t1}] s holds no estimate sample associated with ground truth")
    err = w.p_est_m - w.p_gt_m
    has_cov = bool(np.all(np.isfinite(w.P_p_nb_m2)) and np.all(np.linalg.eigvalsh(w.P_p_nb_m2)[:, 0] > 0.0))
    if segment_lengths_m is None:
        segment_lengths_m = segment_lengths(float(accumulated_distance(w.p_gt_m)[-1]), segment_fractions)
    segments = rpe_drift(w, segment_lengths_m)
    drifts = [s["drift_pct_mean"] for s in segments if s["drift_pct_mean"] is not None]
    out: dict = {
        "t0": float(t0),
        "t1": float(t1),
        "rmse_m": rmse_per_axis(err),
        "ate_rmse_m": ate_rmse(err),
        "nees_pos_mean": None,
        "within_3sigma": dict.fromkeys(AXES),
        "n_samples": int(w.t_s.size),
        "max_error_m": float(np.max(np.linalg.norm(err, axis=1))),
        "rmse_horizontal_m": ate_rmse(err[:, :2]),
        "rpe_drift_pct": float(np.mean(drifts)) if drifts else None,
        "rpe_segments": segments,
        "nees_n_eff": None,
        "nees_band_95": None,
    }
    if has_cov:
        nees = nees_position(err, w.P_p_nb_m2)
        n_eff = effective_sample_size(nees)
        out.update(
            nees_pos_mean=float(np.mean(nees)),
            within_3sigma=within_3sigma(err, w.P_p_nb_m2),
            nees_n_eff=n_eff,
            nees_band_95=list(nees_band_95(n_eff)),
        )
    if updates is not None:
        out["updates"] = update_statistics(updates, t0, t1)
    return out


def score(
    est: EstimateTrack,
    gt: NavTrack,
    windows: dict[str, tuple[float, float]],
    alignment: Alignment = "none",
    updates: Iterable[UpdateRecord] | None = None,
    segment_lengths_m: Sequence[float] | None = None,
) -> dict[str, dict]:
    """Window dicts of one variant: associate with truth, align once over the whole run, then per window.

    RPE segments: ``segment_lengths_m`` (fixed, m) when given, else 10..50 % of each window's path length.
    """
    a = align(associate(est, gt), alignment)
    updates = None if updates is None else list(updates)
    return {
        name: window_metrics(a, t0, t1, updates, segment_lengths_m=segment_lengths_m)
        for name, (t0, t1) in windows.items()
    }


def score_paper_truth(
    est: EstimateTrack,
    paper_gt: NavTrack,
    windows: dict[str, tuple[float, float]],
    alignment: Alignment = "none",
) -> dict[str, dict]:
    """Per window, the accuracy keys (``PAPER_TRUTH_KEYS``, ``n_samples``) against the paper's truth
    (:func:`evaluation.frames.paper_truth_in_nav`); no RPE (that measures drift, the same under both truths)."""
    scored = score(est, paper_gt, windows, alignment, None, segment_lengths_m=())
    return {name: {k: w[k] for k in (*PAPER_TRUTH_KEYS, "n_samples")} for name, w in scored.items()}


def window_for_truth(window: dict, truth: str) -> dict | None:
    """The metrics of a window dict against ``truth``: the window itself for ``true``, its
    ``truth.paper`` block for ``paper`` (None when the run has no paper truth)."""
    if truth == "true":
        return window
    return window.get("truth", {}).get(truth)
