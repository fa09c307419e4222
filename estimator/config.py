"""Frozen EKF configuration (``EkfConfig``), loaded from YAML dicts with ``measurements.config.load``.

IMU noise uses Kalibr names and units (continuous-time densities). Sigmas are 1-sigma. Angles in the
config are in degrees where the key says ``_deg``, otherwise radians. A calibration that the dataset gives
(the IMU's Kalibr noise, ``vo.T_bc``, ``gps.t_bg_m``) is ``None`` by default: ``estimator.configure`` takes it
from the dataset, and the filter refuses to start without it where it needs it (``EkfConfig.require_calibration``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from measurements.config import ConfigError, load
from measurements.euroc.calibration import KALIBR_KEYS

_POS = (0.0, None)
_QUANTILE = (0.5, 0.999999)

Row4 = tuple[float, float, float, float]


@dataclass(frozen=True)
class ImuInflationConfig:
    """In-flight inflation of a dataset's Kalibr IMU noise (``imu0/sensor.yaml``), one factor per Kalibr key.

    Kalibr measures the IMU at rest; in flight the motors' vibration adds broadband noise (far more on the
    accelerometer than on the gyro) and the biases wander faster, so the filter's densities are the
    dataset's times these factors (OpenVINS users inflate their Kalibr values the same way).
    ``estimator.configure`` applies them; a density stated in the config's ``imu`` block wins over both.
    """

    gyroscope_noise_density: float = field(default=1.0, metadata={"range": (1.0, None)})
    gyroscope_random_walk: float = field(default=1.0, metadata={"range": (1.0, None)})
    accelerometer_noise_density: float = field(default=1.0, metadata={"range": (1.0, None)})
    accelerometer_random_walk: float = field(default=1.0, metadata={"range": (1.0, None)})


@dataclass(frozen=True)
class ImuNoiseConfig:
    """IMU noise densities (Kalibr names) and the largest sample interval integrated in one step. A density left
    ``None`` is the dataset's (``imu0/sensor.yaml``) times its ``in_flight_inflation`` factor."""

    gyroscope_noise_density: float | None = field(default=None, metadata={"range": _POS})  # rad/s/sqrt(Hz)
    gyroscope_random_walk: float | None = field(default=None, metadata={"range": _POS})  # rad/s^2/sqrt(Hz)
    accelerometer_noise_density: float | None = field(default=None, metadata={"range": _POS})  # m/s^2/sqrt(Hz)
    accelerometer_random_walk: float | None = field(default=None, metadata={"range": _POS})  # m/s^3/sqrt(Hz)
    max_dt_s: float = field(default=0.05, metadata={"range": (1e-4, None)})  # longer: an IMU gap, bridged
    # A jump beyond max_gap_s is taken for a corrupt timestamp and the sample dropped, unless the next sample
    # confirms it (a real dropout, then bridged).
    max_gap_s: float = field(default=1.0, metadata={"range": (1e-3, None)})
    # What a held sample does not know over a gap (estimator.imu_gap): 1-sigma rate and specific-force errors.
    gap_gyro_sigma_rad_s: float = field(default=0.2, metadata={"range": _POS})
    gap_accel_sigma_m_s2: float = field(default=1.0, metadata={"range": _POS})
    gravity_m_s2: float = field(default=9.80665, metadata={"range": (9.7, 9.9)})  # g_n = (0, 0, +g) in NED
    in_flight_inflation: ImuInflationConfig = field(default_factory=ImuInflationConfig)  # of the dataset's Kalibr


@dataclass(frozen=True)
class InitConfig:
    """Initial alignment (Sec. 5.2) and initial covariance sigmas (Eq. 30)."""

    alignment_s: float = field(default=1.0, metadata={"range": (0.05, None)})  # IMU at rest used for roll/pitch
    gyro_bias_from_rest: bool = True  # initial gyro bias = mean rate at rest
    # Where the nav frame starts: the first GPS fix (the paper), or the first pose at rest (no GPS, as on a real
    # EuRoC sequence: IMU + VO, the IMU at the origin; needs gps.enabled false).
    nav_origin: Literal["first_gps_fix", "first_pose"] = "first_gps_fix"
    heading_deg: float = field(default=0.0, metadata={"range": (-360.0, 360.0)})  # initial yaw in NED
    heading_error_deg: float = field(default=0.0, metadata={"range": (-180.0, 180.0)})  # added to heading_deg
    sigma_p_m: float = field(default=0.5, metadata={"range": _POS})  # floor; horizontal uses max(., h_acc)
    sigma_roll_pitch_deg: float = field(default=1.0, metadata={"range": _POS})
    sigma_yaw_deg: float = field(default=5.0, metadata={"range": _POS})
    sigma_v_m_s: float = field(default=0.1, metadata={"range": _POS})
    sigma_bg_rad_s: float = field(default=2.0e-3, metadata={"range": _POS})
    sigma_ba_m_s2: float = field(default=0.05, metadata={"range": _POS})


@dataclass(frozen=True)
class GpsConfig:
    """GPS update (Eq. 39-40), its health model (Sec. 4.4) and the recovery policy after an outage."""

    enabled: bool = True
    # antenna in body FRD (the paper's t_ig), m; None: the dataset's (gps0/sensor.yaml t_bg_m)
    t_bg_m: tuple[float, float, float] | None = None
    gate_quantile: float = field(default=0.95, metadata={"range": _QUANTILE})
    min_sats: int = field(default=4, metadata={"range": (0, None)})  # fewer: rejected ("gps_health" in the counters)
    good_sats: int = field(default=8, metadata={"range": (1, None)})  # fewer: sigmas inflated by good/num
    sigma_pos_floor_m: float = field(default=0.3, metadata={"range": _POS})
    sigma_vel_floor_m_s: float = field(default=0.05, metadata={"range": _POS})
    # Recovery: after recovery_rejections consecutive chi2 rejections of trusted fixes (h_acc <=
    # recovery_max_h_acc_m, num_sats >= good_sats) reset position/velocity to GPS, but only for a streak that
    # began at least recovery_min_outage_s after the last accepted fix (an outage, not a multipath jump).
    recovery_rejections: int = field(default=5, metadata={"range": (0, None)})  # 0: no recovery reset
    recovery_max_h_acc_m: float = field(default=5.0, metadata={"range": _POS})
    recovery_min_outage_s: float = field(default=5.0, metadata={"range": (0.0, None)})
    # A lock-out ends in a reset too: trusted fixes rejected for recovery_lockout_s since the last accepted one,
    # however the streak began (a state dragged off by a bad VO run, with GPS never lost). Longer than a
    # multipath episode (15-20 s in the gps_multipath scenario), which must only be rejected; PX4 EKF2 resets
    # after 7 s (EKF2_RESET_TIMEOUT_MAX).
    recovery_lockout_s: float = field(default=30.0, metadata={"range": _POS})
    # GPS position-error state (beyond the paper; on: a receiver's error is correlated over minutes,
    # docs/tuning.md): the receiver's slowly wandering north/east error as first-order Gauss-Markov, stationary
    # 1-sigma bias_sigma_m [m] per axis, correlation time bias_tau_s [s]. With it on, a fix's white sigma is
    # sqrt(sigma^2 - bias_sigma_m^2) of its (floored, health-inflated) reported sigma, but at least
    # bias_white_floor_m [m].
    bias_state: bool = True
    bias_sigma_m: float = field(default=1.4, metadata={"range": (1e-3, None)})
    bias_tau_s: float = field(default=180.0, metadata={"range": (1.0, None)})
    bias_white_floor_m: float = field(default=0.3, metadata={"range": (1e-3, None)})


@dataclass(frozen=True)
class BaroConfig:
    """Barometer update (Eq. 41-42): height from ISA pressure relative to the first reading."""

    enabled: bool = True
    sigma_m: float = field(default=0.35, metadata={"range": _POS})  # with the bias state taking the drift
    gate_quantile: float = field(default=0.95, metadata={"range": _QUANTILE})
    # Height-bias state (beyond the paper; on: the barometer drifts, and without it the filter is overconfident
    # in z, docs/tuning.md): a random walk from N(0, bias_sigma_m^2); small at start, since the reference is
    # taken at rest from the same barometer.
    bias_state: bool = True
    bias_sigma_m: float = field(default=0.1, metadata={"range": _POS})
    bias_random_walk_m_sqrt_s: float = field(default=0.08, metadata={"range": (0.0, None)})  # m/sqrt(s)


@dataclass(frozen=True)
class VoFusionConfig:
    """The EKF's VO update (the ``estimator: vo:`` block): through the clone (Eq. 31-38) or, until
    ``pseudo_absolute_until_s``, pseudo-absolute. The VO itself is ``estimator.vo.config.VoConfig``."""

    enabled: bool = True
    vo_mode: Literal["relative", "pseudo_absolute"] = "relative"
    pseudo_absolute_until_s: float = field(default=220.0, metadata={"range": (0.0, None)})
    gate_quantile: float = field(default=0.95, metadata={"range": _QUANTILE})
    # left camera pose in body (the paper's T_is); None: the dataset's (cam0/sensor.yaml T_BS)
    T_bc: tuple[Row4, Row4, Row4, Row4] | None = None
    clone_time_tol_s: float = field(default=1e-6, metadata={"range": _POS})
    # VO-scale state (beyond the paper; on, docs/tuning.md): the VO measures (1 + s) times the true
    # translation, s a random walk from N(0, scale_sigma^2). A stereo VO's scale error is common to the frames
    # of a map (sub-pixel disparity bias, depth errors held fixed); GPS makes it observable, and through an
    # outage it is carried over with a growing sigma. Its walk [1/sqrt(s)] is q0 + q1 h at the height h [m] above
    # the nav origin (take-off): q0 scale_random_walk_per_sqrt_s, q1 scale_random_walk_per_sqrt_s_per_m, since
    # a stereo map's relative depth error, and so its scale error, grows with the depth of the scene; h counts
    # from scale_random_walk_from_height_m h0 (q0 + q1 max(0, h - h0)), above every low flight's highest point
    # (docs/tuning.md). On at 1e-5 from 30 m: the filter follows the
    # high legs' scale and says so (gps_outage_500s consistent over its outage); below 30 m, q0 alone, as before
    # (docs/tuning.md).
    scale_state: bool = True
    scale_sigma: float = field(default=0.02, metadata={"range": (1e-6, None)})
    scale_random_walk_per_sqrt_s: float = field(default=3e-4, metadata={"range": (0.0, None)})
    scale_random_walk_per_sqrt_s_per_m: float = field(default=1e-5, metadata={"range": (0.0, None)})
    scale_random_walk_from_height_m: float = field(default=30.0, metadata={"range": (0.0, None)})
    # Added in quadrature to each relative pose's rotation sigma [rad] (beyond the paper; 0: the VO's own
    # covariance): the VO's rotation drift, which its per-frame covariance does not state, left to the gyro (off:
    # measured in docs/tuning.md). The floor is f0 + f1 h at the height h [m] above the nav origin (as the scale
    # walk's), f0 rotation_sigma_floor_rad, f1 rotation_sigma_floor_rad_per_m; about every axis ("all"), or about
    # the nav frame's vertical only ("heading": roll and pitch, which gravity makes observable, stay the VO's).
    rotation_sigma_floor_rad: float = field(default=0.0, metadata={"range": (0.0, None)})
    rotation_sigma_floor_rad_per_m: float = field(default=0.0, metadata={"range": (0.0, None)})
    rotation_sigma_floor_axes: Literal["all", "heading"] = "all"
    # The relative pose's translation covariance is multiplied by this (its cross terms with the rotation by the
    # square root, so it stays positive semi-definite; beyond the paper; 1: the VO's own): the VO's correlated
    # translation error over windows of seconds, which its per-frame covariance does not state (issue 11 Sec. 2;
    # measured in docs/tuning.md).
    translation_cov_scale: float = field(default=1.0, metadata={"range": (1.0, None)})


@dataclass(frozen=True)
class EkfConfig:
    """Everything the stochastic-cloning EKF needs. The defaults are what every scenario flies (but for the
    dataset's calibration, ``None`` here, which ``estimator.configure`` adds, and ``scenarios/presets/tuning.yaml``'s
    in-flight IMU inflation)."""

    imu: ImuNoiseConfig = field(default_factory=ImuNoiseConfig)
    init: InitConfig = field(default_factory=InitConfig)
    gps: GpsConfig = field(default_factory=GpsConfig)
    baro: BaroConfig = field(default_factory=BaroConfig)
    vo: VoFusionConfig = field(default_factory=VoFusionConfig)
    buffer_s: float = field(default=2.0, metadata={"range": (2.0, 60.0)})  # ring buffer (Sec. 4.4, Fig. 8)
    min_eigenvalue: float = field(default=1e-12, metadata={"range": (0.0, None)})  # SPD repair floor
    max_future_s: float = field(default=1.0, metadata={"range": (0.0, None)})  # measurement ahead of the IMU: refused

    def __post_init__(self) -> None:
        if self.vo.T_bc is not None:
            T = np.asarray(self.vo.T_bc)
            R = T[:3, :3]
            rigid = np.allclose(R.T @ R, np.eye(3), atol=1e-6) and np.linalg.det(R) > 0
            if not rigid or not np.allclose(T[3], [0, 0, 0, 1]):
                raise ConfigError(
                    "vo.T_bc: not a rigid transform (rotation block must be orthonormal, last row 0 0 0 1)"
                )
        if self.init.nav_origin == "first_pose" and self.gps.enabled:
            raise ConfigError("init.nav_origin: first_pose needs gps.enabled false (fixes need a geodetic origin)")

    def require_calibration(self, path: str = "ekf") -> None:
        """A ConfigError for the first calibration the filter needs that is still ``None``: the IMU's Kalibr noise,
        the camera extrinsic where the VO update is on, the antenna lever arm where the first fix makes the nav
        origin."""
        needed = (
            *((f"imu.{k}", True, getattr(self.imu, k), f"imu0/sensor.yaml {k}") for k in KALIBR_KEYS),
            ("vo.T_bc", self.vo.enabled, self.vo.T_bc, "cam0/sensor.yaml T_BS"),
            ("gps.t_bg_m", self.init.nav_origin == "first_gps_fix", self.gps.t_bg_m, "gps0/sensor.yaml t_bg_m"),
        )
        for key, needs, value, source in needed:
            if needs and value is None:
                raise ConfigError(
                    f"{path}.{key}: not set; it comes from the dataset ({source}, through estimator.configure) "
                    "or is stated in the config"
                )


def load_ekf_config(data: dict[str, Any] | None, path: str = "ekf") -> EkfConfig:
    """``EkfConfig`` from a parsed YAML mapping (unknown keys rejected with their path)."""
    try:
        return load(EkfConfig, data, path)
    except ConfigError as e:
        msg = str(e)
        if msg.startswith(("vo.T_bc", "init.nav_origin")) and path:  # raised by __post_init__ (no path)
            raise ConfigError(f"{path}.{msg}") from None
        raise
