"""Measurement records shared by every package: the one leaf module everybody may import.

Conventions (DESIGN.md §2), stated once here:

- Frames: world ``w`` = MuJoCo world, ENU (x east, y north, z up), origin at the take-off point;
  nav ``n`` = local NED, origin at the first GPS fix; body ``b`` = IMU frame, FRD; camera ``c`` =
  OpenCV (x right, y down, z forward), left camera is the stereo reference.
- ``R_ab`` rotates vectors of frame ``b`` into frame ``a`` (``v_a = R_ab @ v_b``); ``p_ab`` is the
  origin of ``b`` in ``a``; ``T_ab`` is the 4x4 pose of ``b`` in ``a``. ``T_bc`` is the camera in the
  body frame (the paper's T_is); ``t_bg`` the GPS antenna in body (the paper's t_ig).
- Quaternions only at the boundaries (TUM files, rerun): Hamilton, order x y z w.
- SI units; time in float seconds since scenario start on one clock for all sensors. Records that
  reach the estimator late carry both their measurement time ``t_s`` and arrival time ``t_arrival_s``.

This module imports numpy only, after ``cpu_baseline`` has pinned its kernels (before numpy loads).
"""

from measurements import cpu_baseline  # noqa: F401  (first: it must run before numpy loads)
from measurements.records import (
    BaroSample,
    EstimateTrack,
    GpsFix,
    GroundTruthTrack,
    ImuSample,
    Measurement,
    RelativePose,
    StereoCalibration,
    StereoFrame,
    UpdateRecord,
)

__all__ = [
    "BaroSample",
    "EstimateTrack",
    "GpsFix",
    "GroundTruthTrack",
    "ImuSample",
    "Measurement",
    "RelativePose",
    "StereoCalibration",
    "StereoFrame",
    "UpdateRecord",
]
