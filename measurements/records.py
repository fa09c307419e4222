"""Plain frozen measurement records (OpenVINS ``ImuData`` style). See the package docstring for frames."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, slots=True)
class ImuSample:
    """One IMU sample in body FRD, averaged over the sample interval ending at ``t_s``."""

    t_s: float
    gyro_b_rad_s: np.ndarray  # (3,) angular rate, rad/s
    accel_b_m_s2: np.ndarray  # (3,) specific force, m/s^2 (reads about -9.81 on z at rest, FRD)


@dataclass(frozen=True, slots=True)
class GpsFix:
    """One GPS fix of the antenna (not the IMU): WGS84 geodetic position and NED velocity."""

    t_s: float  # measurement (fix) time
    t_arrival_s: float  # when the estimator receives it (t_s + latency)
    lat_deg: float
    lon_deg: float
    height_m: float  # ellipsoidal height
    v_ned_m_s: np.ndarray  # (3,) velocity north, east, down
    h_acc_m: float  # receiver-reported horizontal accuracy, 1-sigma per axis
    v_acc_m: float  # receiver-reported vertical accuracy, 1-sigma
    num_sats: int
    speed_acc_m_s: float = 0.1  # receiver-reported velocity accuracy, 1-sigma per axis


@dataclass(frozen=True, slots=True)
class BaroSample:
    """One barometer reading: static pressure and temperature."""

    t_s: float
    t_arrival_s: float
    pressure_pa: float
    temperature_k: float


@dataclass(frozen=True, slots=True)
class StereoCalibration:
    """Rectified pinhole stereo pair; the right camera sits at +baseline_m along the left camera's x."""

    width_px: int
    height_px: int
    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float
    baseline_m: float
    T_bc: np.ndarray  # (4, 4) left camera pose in the body (IMU) frame: the paper's T_is

    @property
    def K(self) -> np.ndarray:
        """3x3 intrinsic matrix."""
        return np.array([[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]])


@dataclass(frozen=True, slots=True)
class StereoFrame:
    """A rectified 8-bit grayscale stereo pair taken at ``t_s`` (hardware-triggered)."""

    t_s: float
    left: np.ndarray  # (H, W) uint8
    right: np.ndarray  # (H, W) uint8
    calib: StereoCalibration
    t_arrival_s: float | None = None  # None: available at t_s

    @property
    def arrival_s(self) -> float:
        return self.t_s if self.t_arrival_s is None else self.t_arrival_s


@dataclass(frozen=True, slots=True)
class RelativePose:
    """A relative pose measurement between two camera times, in the left-camera frame.

    ``R_c0c1``/``p_c0c1_m`` give the camera pose at ``t_to_s`` (c1) expressed in the camera frame at
    ``t_from_s`` (c0). ``cov`` is 6x6 over (translation [m], rotation [rad]) with the rotation error
    right-multiplied: R = R_c0c1 exp([d_theta]x). The EKF turns it into the body frame (paper Eq. 36).
    """

    t_from_s: float
    t_to_s: float
    R_c0c1: np.ndarray  # (3, 3)
    p_c0c1_m: np.ndarray  # (3,)
    cov: np.ndarray  # (6, 6)
    t_arrival_s: float | None = None  # None: available at t_to_s
    mode: str = "stereo"  # "stereo", "long_range", "ideal"
    counts: dict[str, int] = field(default_factory=dict)  # features, matches, inliers, map_points
    height_m: float | None = None  # an EKF prior's: the body's height above the nav origin at t_to_s [m]

    @property
    def arrival_s(self) -> float:
        return self.t_to_s if self.t_arrival_s is None else self.t_arrival_s


Measurement = ImuSample | GpsFix | BaroSample | StereoFrame | RelativePose


@dataclass(frozen=True, slots=True)
class UpdateRecord:
    """What one measurement update did (PX4 ``EstimatorAidSource`` style)."""

    sensor: str  # "gps", "baro", "vo", ...
    t_s: float
    accepted: bool
    reason: str  # "ok", "chi2", "nan", "out_of_order", "too_old", ...
    innovation: np.ndarray  # (k,)
    innovation_cov: np.ndarray  # (k, k)
    nis: float  # normalized innovation squared r^T S^-1 r
    gate: float  # chi-square threshold used


@dataclass(frozen=True, slots=True)
class GroundTruthTrack:
    """Ground truth arrays at truth rate, world frame ``w`` (ENU, take-off origin), body FRD."""

    t_s: np.ndarray  # (N,)
    p_wb_m: np.ndarray  # (N, 3) IMU position in world
    R_wb: np.ndarray  # (N, 3, 3) IMU (FRD) orientation in world
    v_w_m_s: np.ndarray  # (N, 3) IMU velocity in world
    omega_b_rad_s: np.ndarray  # (N, 3) true angular rate, body
    f_b_m_s2: np.ndarray  # (N, 3) true specific force, body
    b_g_rad_s: np.ndarray  # (N, 3) true gyro bias
    b_a_m_s2: np.ndarray  # (N, 3) true accelerometer bias
    origin_lat_deg: float
    origin_lon_deg: float
    origin_height_m: float


@dataclass(frozen=True, slots=True)
class EstimateTrack:
    """An estimator's output (IMU rate), nav frame ``n`` (NED, origin at the first GPS fix)."""

    t_s: np.ndarray  # (N,)
    p_nb_m: np.ndarray  # (N, 3)
    R_nb: np.ndarray  # (N, 3, 3)
    v_n_m_s: np.ndarray  # (N, 3)
    P_p_nb_m2: np.ndarray  # (N, 3, 3) covariance of p_nb_m, m^2
    b_g_rad_s: np.ndarray | None = None  # (N, 3)
    b_a_m_s2: np.ndarray | None = None  # (N, 3)
