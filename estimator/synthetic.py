"""A synthetic measurement stream for the EKF's tests and benchmark (no simulator involved).

An analytic smooth trajectory (sums of sinusoids in a warped time that starts at rest) gives exact
specific force and angular rate in FRD; each sensor adds its own noise from its own seeded stream:
IMU (Kalibr densities, bias random walk), GPS fixes (geodetic via pymap3d about ``origin``, antenna lever
arm, latency, optional outage, optional north/east first-order Gauss-Markov error on top of the white noise,
as a real receiver's), barometer (ISA pressure) and ideal VO relative poses (camera frame).
Truth is in a NED frame whose origin is the antenna at t = 0 (the EKF's nav origin up to the first fix's
noise: see :func:`truth_offset_n`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pymap3d

from measurements import BaroSample, GpsFix, ImuSample, Measurement, RelativePose, atmosphere, so3

Row4 = tuple[float, float, float, float]
_T_BC = ((0.0, 0.0, 1.0, 0.1), (1.0, 0.0, 0.0, 0.05), (0.0, 1.0, 0.0, 0.02), (0.0, 0.0, 0.0, 1.0))

# (amplitude, rate [1/s of warped time], phase) sinusoids, plus a constant, per coordinate.
_PATH = {
    "n": (0.0, ((60.0, 1 / 12, 0.0),)),
    "e": (0.0, ((30.0, 1 / 6, 0.0), (5.0, 1 / 11, 0.0))),
    "d": (-8.0, ((8.0, 1 / 25, np.pi / 2), (-2.0, 1 / 9, 0.0))),
    "roll": (0.02, ((0.12, 1 / 3, 0.0),)),
    "pitch": (-0.03, ((0.08, 1 / 4, 1.0),)),
    "yaw": (0.0, ((1.0, 1 / 15, 0.0), (0.1, 1 / 2.5, 0.0))),
}


@dataclass(frozen=True)
class SyntheticConfig:
    duration_s: float = 60.0
    seed: int = 0
    rest_s: float = 2.0  # at rest before moving (alignment)
    ramp_s: float = 4.0  # smooth speed-up
    heading_rad: float = 0.3  # yaw at rest
    imu_rate_hz: float = 200.0
    gyroscope_noise_density: float = 1.7e-4
    gyroscope_random_walk: float = 2.0e-5
    accelerometer_noise_density: float = 2.0e-3
    accelerometer_random_walk: float = 3.0e-4
    gyro_bias_sigma_rad_s: float = 1.0e-3  # initial bias draw
    accel_bias_sigma_m_s2: float = 0.03
    gps_rate_hz: float = 5.0
    gps_latency_s: float = 0.1
    gps_h_acc_m: float = 1.0  # white horizontal sigma per axis; reported: hypot(gps_h_acc_m, gps_markov_sigma_m)
    gps_markov_sigma_m: float = 0.0  # stationary sigma of the north/east Gauss-Markov error (0: none)
    gps_markov_tau_s: float = 180.0  # its correlation time
    gps_v_acc_m: float = 2.0
    gps_speed_acc_m_s: float = 0.1
    gps_num_sats: int = 10
    gps_outage_s: tuple[float, float] | None = None  # [t0, t1) without fixes
    gps_jump: tuple[float, float, float, float, float] | None = None  # (t0, t1, dn, de, dd): multipath offset [m]
    t_bg_m: tuple[float, float, float] = (0.1, 0.0, -0.2)
    origin: tuple[float, float, float] = (40.43, -76.57, 150.0)  # lat, lon, ellipsoidal height
    baro_rate_hz: float = 20.0
    baro_sigma_m: float = 0.3
    baro_drift_m_sqrt_s: float = 0.0  # random-walk height drift of the barometer
    vo_rate_hz: float = 10.0
    vo_latency_s: float = 0.05
    vo_sigma_t_m: float = 0.02
    vo_sigma_r_rad: float = 0.002
    vo_scale_error: float = 0.0  # the VO measures (1 + vo_scale_error) times the true translation
    T_bc: tuple[Row4, Row4, Row4, Row4] = _T_BC
    with_vo: bool = True
    with_gps: bool = True
    with_baro: bool = True


@dataclass(frozen=True)
class SyntheticFlight:
    """Records in arrival order and the truth at the IMU sample times (truth NED frame)."""

    records: list[Measurement]
    t_s: np.ndarray  # (N,)
    p_n_m: np.ndarray  # (N, 3)
    R_nb: np.ndarray  # (N, 3, 3)
    v_n_m_s: np.ndarray  # (N, 3)
    b_g_rad_s: np.ndarray  # (N, 3)
    b_a_m_s2: np.ndarray  # (N, 3)
    config: SyntheticConfig = field(repr=False)


def _series(name: str, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Value and first two derivatives w.r.t. warped time."""
    const, terms = _PATH[name]
    f, df, ddf = np.full_like(tau, const), np.zeros_like(tau), np.zeros_like(tau)
    for a, w, ph in terms:
        f += a * np.sin(w * tau + ph)
        df += a * w * np.cos(w * tau + ph)
        ddf -= a * w * w * np.sin(w * tau + ph)
    return f, df, ddf


def _warp(t: np.ndarray, rest_s: float, ramp_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """tau(t): 0 at rest, then the integral of a quintic smoothstep (C^2 start), then tau = t + const."""
    x = np.clip((t - rest_s) / ramp_s, 0.0, 1.0)
    after = np.maximum(t - rest_s - ramp_s, 0.0)
    tau = ramp_s * (x**6 - 3 * x**5 + 2.5 * x**4) + after
    w = 6 * x**5 - 15 * x**4 + 10 * x**3
    dw = (30 * x**4 - 60 * x**3 + 30 * x**2) / ramp_s
    return tau, w, dw


def _euler_R(roll: np.ndarray, pitch: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    R = np.empty((roll.size, 3, 3))
    R[:, 0] = np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], axis=1)
    R[:, 1] = np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], axis=1)
    R[:, 2] = np.stack([-sp, cp * sr, cp * cr], axis=1)
    return R


def kinematics(t: np.ndarray, cfg: SyntheticConfig) -> dict[str, np.ndarray]:
    """Exact IMU-frame kinematics at times ``t``: p_nb, v_n, a_n, R_nb, omega_b, f_b (g_n = +g down)."""
    tau, w, dw = _warp(t, cfg.rest_s, cfg.ramp_s)
    pos, vel, acc = [], [], []
    for axis in "ned":
        f, df, ddf = _series(axis, tau)
        pos.append(f)
        vel.append(df * w)
        acc.append(ddf * w * w + df * dw)
    ang, rate = [], []
    for name in ("roll", "pitch", "yaw"):
        f, df, _ = _series(name, tau)
        ang.append(f + (cfg.heading_rad if name == "yaw" else 0.0))
        rate.append(df * w)
    (phi, th, psi), (dphi, dth, dpsi) = ang, rate
    R = _euler_R(phi, th, psi)
    omega = np.stack(
        [
            dphi - dpsi * np.sin(th),
            dth * np.cos(phi) + dpsi * np.sin(phi) * np.cos(th),
            -dth * np.sin(phi) + dpsi * np.cos(phi) * np.cos(th),
        ],
        axis=1,
    )
    p, v, a = np.stack(pos, axis=1), np.stack(vel, axis=1), np.stack(acc, axis=1)
    t_bg = np.asarray(cfg.t_bg_m)
    p = p - _rest_R(cfg) @ t_bg  # the antenna is at the origin at t = 0
    g_n = np.array([0.0, 0.0, atmosphere.G0_M_S2])
    f_b = np.einsum("nji,nj->ni", R, a - g_n)
    return {"p": p, "v": v, "a": a, "R": R, "omega": omega, "f": f_b}


def _rest_R(cfg: SyntheticConfig) -> np.ndarray:
    """Attitude at rest."""
    z = np.zeros(1)
    return _euler_R(_series("roll", z)[0], _series("pitch", z)[0], _series("yaw", z)[0] + cfg.heading_rad)[0]


def truth_offset_n(nav_origin: tuple[float, float, float], cfg: SyntheticConfig) -> np.ndarray:
    """Truth-frame position of the EKF's nav origin, north/east only (the EKF's z origin is the start)."""
    n, e, _ = pymap3d.geodetic2ned(*nav_origin, *cfg.origin)
    return np.array([n, e, 0.0])


def generate(cfg: SyntheticConfig) -> SyntheticFlight:
    """Simulate the stream (deterministic for a given config, one generator per noise source)."""
    seeds = np.random.SeedSequence(cfg.seed).spawn(7)
    rng_imu, rng_bias, rng_gps, rng_baro, rng_vo, rng_init, rng_gps_markov = (np.random.default_rng(s) for s in seeds)
    dt = 1.0 / cfg.imu_rate_hz
    n = round(cfg.duration_s * cfg.imu_rate_hz)
    t = np.arange(1, n + 1) * dt
    truth = kinematics(t, cfg)
    mid = kinematics(t - 0.5 * dt, cfg)  # sample = value over its interval (mid-point)
    b_g = rng_init.normal(0.0, cfg.gyro_bias_sigma_rad_s, 3) + np.cumsum(
        rng_bias.normal(0.0, cfg.gyroscope_random_walk * np.sqrt(dt), (n, 3)), axis=0
    )
    b_a = rng_init.normal(0.0, cfg.accel_bias_sigma_m_s2, 3) + np.cumsum(
        rng_bias.normal(0.0, cfg.accelerometer_random_walk * np.sqrt(dt), (n, 3)), axis=0
    )
    gyro = mid["omega"] + b_g + rng_imu.normal(0.0, cfg.gyroscope_noise_density / np.sqrt(dt), (n, 3))
    accel = mid["f"] + b_a + rng_imu.normal(0.0, cfg.accelerometer_noise_density / np.sqrt(dt), (n, 3))
    records: list[tuple[float, int, Measurement]] = [
        (t[i], 0, ImuSample(float(t[i]), gyro[i], accel[i])) for i in range(n)
    ]
    if cfg.with_gps:
        records += _gps(cfg, rng_gps, rng_gps_markov)
    if cfg.with_baro:
        records += _baro(cfg, rng_baro)
    if cfg.with_vo:
        records += _vo(cfg, rng_vo)
    records.sort(key=lambda r: (r[0], r[1]))
    return SyntheticFlight([r[2] for r in records], t, truth["p"], truth["R"], truth["v"], b_g, b_a, cfg)


def _sample_times(rate_hz: float, cfg: SyntheticConfig) -> np.ndarray:
    return np.arange(1, int(cfg.duration_s * rate_hz) + 1) / rate_hz


def gauss_markov_at(t_s: np.ndarray, sigma: float, tau_s: float, rng: np.random.Generator, dim: int) -> np.ndarray:
    """Stationary first-order Gauss-Markov samples (len(t_s), dim) at increasing times ``t_s``, exact per interval:
    b(0) ~ N(0, sigma^2), b' = phi b + sigma sqrt(1 - phi^2) n with phi = exp(-dt / tau)."""
    n = rng.standard_normal((t_s.size, dim))
    phi = np.exp(-np.diff(t_s, prepend=t_s[:1]) / tau_s)
    b = np.empty_like(n)
    b[0] = sigma * n[0]
    for i in range(1, t_s.size):
        b[i] = phi[i] * b[i - 1] + sigma * np.sqrt(1.0 - phi[i] ** 2) * n[i]
    return b


def _gps(
    cfg: SyntheticConfig, rng: np.random.Generator, rng_markov: np.random.Generator
) -> list[tuple[float, int, Measurement]]:
    t = np.concatenate([[1.0 / cfg.imu_rate_hz], _sample_times(cfg.gps_rate_hz, cfg)])
    if cfg.gps_outage_s is not None:
        t = t[(t < cfg.gps_outage_s[0]) | (t >= cfg.gps_outage_s[1])]
    k = kinematics(t, cfg)
    t_bg = np.asarray(cfg.t_bg_m)
    p_ant = k["p"] + k["R"] @ t_bg
    v_ant = k["v"] + np.einsum("nij,nj->ni", k["R"], np.cross(k["omega"], t_bg))
    sig = np.array([cfg.gps_h_acc_m, cfg.gps_h_acc_m, cfg.gps_v_acc_m])
    p_meas = p_ant + rng.normal(0.0, 1.0, p_ant.shape) * sig
    if cfg.gps_markov_sigma_m > 0.0:
        p_meas[:, :2] += gauss_markov_at(t, cfg.gps_markov_sigma_m, cfg.gps_markov_tau_s, rng_markov, 2)
    h_acc = float(np.hypot(cfg.gps_h_acc_m, cfg.gps_markov_sigma_m))
    if cfg.gps_jump is not None:
        t0, t1, *offset = cfg.gps_jump
        p_meas[(t >= t0) & (t < t1)] += offset  # with unchanged reported accuracy
    v_meas = v_ant + rng.normal(0.0, cfg.gps_speed_acc_m_s, v_ant.shape)
    lat, lon, h = pymap3d.ned2geodetic(p_meas[:, 0], p_meas[:, 1], p_meas[:, 2], *cfg.origin)
    return [
        (
            t[i] + cfg.gps_latency_s,
            1,
            GpsFix(
                float(t[i]),
                float(t[i] + cfg.gps_latency_s),
                float(lat[i]),
                float(lon[i]),
                float(h[i]),
                v_meas[i],
                h_acc,
                cfg.gps_v_acc_m,
                cfg.gps_num_sats,
                cfg.gps_speed_acc_m_s,
            ),
        )
        for i in range(t.size)
    ]


def _baro(cfg: SyntheticConfig, rng: np.random.Generator) -> list[tuple[float, int, Measurement]]:
    t = _sample_times(cfg.baro_rate_hz, cfg)
    k = kinematics(t, cfg)
    drift = np.cumsum(rng.normal(0.0, cfg.baro_drift_m_sqrt_s / np.sqrt(cfg.baro_rate_hz), t.size))
    h = cfg.origin[2] - k["p"][:, 2] + rng.normal(0.0, cfg.baro_sigma_m, t.size) + drift
    p_pa = atmosphere.pressure_pa_from_height_m(h)
    temp = atmosphere.temperature_k_from_height_m(h)
    return [(t[i], 2, BaroSample(float(t[i]), float(t[i]), float(p_pa[i]), float(temp[i]))) for i in range(t.size)]


def _vo(cfg: SyntheticConfig, rng: np.random.Generator) -> list[tuple[float, int, Measurement]]:
    t = _sample_times(cfg.vo_rate_hz, cfg)
    k = kinematics(t, cfg)
    T_bc = np.asarray(cfg.T_bc)
    R_bc, t_bc = T_bc[:3, :3], T_bc[:3, 3]
    R_nc = k["R"] @ R_bc
    p_nc = k["p"] + k["R"] @ t_bc
    cov = np.diag([cfg.vo_sigma_t_m**2] * 3 + [cfg.vo_sigma_r_rad**2] * 3)
    out = []
    for i in range(1, t.size):
        R_rel = R_nc[i - 1].T @ R_nc[i]
        p_rel = R_nc[i - 1].T @ (p_nc[i] - p_nc[i - 1])
        noise = rng.normal(0.0, 1.0, 6) * np.sqrt(np.diag(cov))
        arrival = t[i] + cfg.vo_latency_s
        rp = RelativePose(
            float(t[i - 1]),
            float(t[i]),
            R_rel @ so3.exp(noise[3:]),
            (1.0 + cfg.vo_scale_error) * p_rel + noise[:3],
            cov,
            arrival,
            "ideal",
        )
        out.append((arrival, 3, rp))
    return out


def position_error_n(
    flight: SyntheticFlight, t_s: np.ndarray, p_nb_m: np.ndarray, nav_origin: tuple[float, float, float]
) -> np.ndarray:
    """Estimate minus truth at the estimate's times (IMU sample times), in the EKF's nav frame."""
    idx = np.searchsorted(flight.t_s, t_s - 1e-9)
    return p_nb_m - (flight.p_n_m[idx] - truth_offset_n(nav_origin, flight.config))
