"""VoConfig: every tunable of the long-range stereo VO, loadable with ``measurements.config.load``."""

from __future__ import annotations

from dataclasses import dataclass, field


def _r(lo: float | None, hi: float | None = None) -> dict:
    return {"range": (lo, hi)}


@dataclass(frozen=True)
class VoConfig:
    """Long-range stereo VO (paper Sec. 3). ``long_range=False`` is the static-baseline-only variant.

    Without the long-range mechanisms every new feature with at least ``static_min_disparity_px`` is
    triangulated by the static baseline and treated as exact (ORB-SLAM2-like); there is no mode switch,
    no inverse-depth filter, no multi-view triangulation and no map-point uncertainty in tracking.
    """

    long_range: bool = True
    # What each measurement is relative to (issue 11, Sec. 2): "previous_frame", the paper's frame-to-frame
    # measurement (Sec. 4.3); or "keyframe", one relative pose per keyframe from the previous keyframe (the EKF's
    # clone held at the anchor keyframe in between), an ablation that was less accurate in the ci_* campaigns
    # (docs/tuning.md). The scale error the frames share is the EKF's optional VO-scale state's job.
    relative_to: str = field(default="previous_frame", metadata={"choices": ("previous_frame", "keyframe")})
    # features and matching
    grid_cols: int = field(default=8, metadata=_r(1, 64))
    grid_rows: int = field(default=6, metadata=_r(1, 64))
    features_per_cell: int = field(default=6, metadata=_r(1, 100))
    fast_threshold: int = field(default=12, metadata=_r(1, 255))
    klt_window_px: int = field(default=21, metadata=_r(5, 61))
    klt_levels: int = field(default=3, metadata=_r(0, 6))
    search_radius_px: float = field(default=25.0, metadata=_r(1.0, None))  # guided search around the prediction
    stereo_patch_radius_px: int = field(default=3, metadata=_r(1, 10))
    max_disparity_px: float = field(default=64.0, metadata=_r(1.0, 300.0))
    # Sub-pixel disparity (stereo_matching.py): "linear" pulls toward whole pixels, "bspline" does not; linear kept
    # on the campaigns (docs/tuning.md)
    subpixel: str = field(default="linear", metadata={"choices": ("linear", "bspline")})
    stereo_search_margin_px: float = field(default=3.0, metadata=_r(0.5, 50.0))  # around a tracked point's disparity
    min_zncc: float = field(default=0.85, metadata=_r(-1.0, 1.0))
    min_texture_grey: float = field(default=3.0, metadata=_r(0.0, None))
    # pose tracking (Eq. 8-14)
    sigma_px: float = field(default=0.2, metadata=_r(1e-3, None))  # reprojection 1-sigma (KLT accuracy)
    # The right row u_r = u_l - d: "independent" of u_l with sigma_px, or "disparity": u_l's error plus the matcher's
    # own disparity sigma (stereo_sigma_d_px) in tracking, triangulation and the local BA. "disparity" at 0.08 px (the
    # matcher's measured sigma) with bspline sub-pixel is better at 100-150 m over ten seeds, but worse in z at 10 m
    # (ci_low_altitude 0.187 against 0.136 m, worse on 9 of 10 seeds: scenarios.campaign.compare, docs/tuning.md);
    # bspline alone costs that z too (0.213, 9 of 10 seeds)
    right_row_noise: str = field(default="independent", metadata={"choices": ("independent", "disparity")})
    # The same three in long-range mode only (Sec. 3.1: disparities of about a pixel) where given; null: as above.
    # long_range_stereo_sigma_d_px sets the rows' sigma (a long-range frame adds no static-stereo point). On: the
    # matcher's own model (disparity rows, its measured 0.08 px, bspline), which holds the map's scale at 100-150 m
    # (gps_outage_500s x over the outage better on every one of ten seeds; docs/tuning.md)
    long_range_right_row_noise: str | None = field(
        default="disparity", metadata={"choices": ("independent", "disparity", None)}
    )
    long_range_stereo_sigma_d_px: float | None = field(default=0.08, metadata=_r(1e-3, None))
    long_range_subpixel: str | None = field(default="bspline", metadata={"choices": ("linear", "bspline", None)})
    # Those three only where the prior puts the camera at least this high above the nav origin (take-off) [m]
    # (RelativePose.height_m: the EKF's; a frame without it, as with no prior, counts as below). 0: at any height
    long_range_min_height_m: float = field(default=0.0, metadata=_r(0.0, None))
    # and only where the frame's depth quantile (long_range_depth_quantile) is at most this many times that height:
    # where terrain fills the view. A camera 15-150 m up over terrain has 1.2-2.4; the low flights' long-range frames
    # at rest and in tilted turns, whose features sit on the skyline (disparity sigma 2-3x terrain's), 30 and more
    # (scenarios.vo_drift --modes). 0: no such test. On at 5 at any height: gps_outage_300s's leg at 27 m keeps its
    # scale (y over the outage better on ten of ten seeds; x worse, a heading error it had hidden) and every ci_*
    # gate passes (docs/tuning.md)
    long_range_max_depth_per_height: float = field(default=5.0, metadata=_r(0.0, None))
    huber_k: float = field(default=1.5, metadata=_r(0.1, None))  # on the whitened residual norm
    # Eq. 8: the IMU prior starts the optimiser and guides matching; with prior_in_estimate it also enters the
    # estimate (the paper's blend, weight w = reprojection_weight). On: the vision-only answer (false, issue 11
    # Sec. 1) was less accurate in the 5-seed campaigns, even with the EKF's VO-scale state (docs/tuning.md).
    prior_in_estimate: bool = True
    reprojection_weight: float = field(default=0.9, metadata=_r(0.0, 1.0))  # Eq. 8 w, in [0, 1)
    lm_iterations: int = field(default=10, metadata=_r(1, 100))
    min_variance_factor: float = field(default=1.0, metadata=_r(0.0, None))  # floor of the a-posteriori factor
    min_inliers: int = field(default=15, metadata=_r(6, None))
    prior_floor_sigma_m: float = field(default=0.005, metadata=_r(0.0, None))  # added to the prior's sigmas,
    prior_floor_sigma_rad: float = field(default=5e-4, metadata=_r(0.0, None))  # so it never pins the pose
    # A measuring tool, not a model (0: off): k > 0 multiplies each prior's translation by 1 + k 2^-48 before use, a
    # change in its last bits. The VO turns a last bit into another feature track, so this is a new draw of every
    # seed with the same sensor noise and the same equations: a campaign swept over k (`--sweep vo.redraw=1,2,3`)
    # shows how far a change that only reshuffles last bits (another summation order, an inert state) moves each
    # gate, beside what a change of the model does (python -m scenarios.campaign.compare; docs/tuning.md, "Redraws")
    redraw: int = field(default=0, metadata=_r(0, 1023))
    # mode switch and keyframes (Sec. 3.1)
    long_range_depth_ratio: float = field(default=100.0, metadata=_r(1.0, None))  # median depth / baseline
    # Which depth the ratio takes: the median (0.5, the paper's "current baseline-depth ratio"), or a lower quantile
    # q, so that a frame is long range only where a share 1 - q of its points is far. Low over the ground with the
    # horizon in view (at rest, tilted turns, landing) most features sit on the far skyline and the median says
    # long range although some are near enough for static stereo (docs/tuning.md, "Horizon frames": 0.25 fails
    # ci_low_altitude's z gate, so the default stays the median).
    long_range_depth_quantile: float = field(default=0.5, metadata=_r(0.05, 0.5))
    stereo_min_disparity_px: float = field(default=3.0, metadata=_r(0.0, None))  # direct triangulation, stereo mode
    static_min_disparity_px: float = field(default=0.5, metadata=_r(0.0, None))  # long_range=False
    stereo_keyframe_interval: int = field(default=4, metadata=_r(1, None))
    long_range_keyframe_parallax: float = field(default=0.03, metadata=_r(0.0, None))  # translation / median depth
    max_keyframe_interval: int = field(default=30, metadata=_r(1, None))
    keyframe_track_ratio: float = field(default=0.6, metadata=_r(0.0, 1.0))
    window_keyframes: int = field(default=6, metadata=_r(2, 50))
    max_landmarks: int = field(default=1500, metadata=_r(50, None))
    # inverse-depth filter (Sec. 3.3) and multi-view triangulation (Sec. 3.2)
    # Filter (Eq. 4-6), paper: sigma_d^2 = 1 (kept: smaller values lost in the EKF loop, docs/tuning.md)
    sigma_d_px: float = field(default=1.0, metadata=_r(1e-3, None))
    # the matcher's disparity sigma (Eq. 1 for static-stereo points, the right row's "disparity" model); its robust
    # sigma on rendered frames is 0.06-0.07 px at 40-150 m, 0.11-0.15 px at 10 m (scenarios.disparity_bench)
    stereo_sigma_d_px: float = field(default=0.25, metadata=_r(1e-3, None))
    # and its growth with the disparity d: sigma_d^2 = stereo_sigma_d_px^2 + (stereo_sigma_d_per_px d)^2; the matcher
    # gives 0.08-0.18 px at 3-16 px of disparity (10 m), which 0.013 fits over 0.08. Off: no gain on ci_low_altitude
    stereo_sigma_d_per_px: float = field(default=0.0, metadata=_r(0.0, None))
    sigma_u1_px: float = field(default=2.0, metadata=_r(1e-3, None))  # paper: sigma_u1^2 = 4
    converged_rel_sigma: float = field(default=0.1, metadata=_r(1e-4, 1.0))  # sigma_rho / rho to join the map
    min_rho_per_m: float = field(default=1e-4, metadata=_r(0.0, None))
    max_epipolar_px: float = field(default=2.0, metadata=_r(0.1, None))
    min_parallax_deg: float = field(default=1.0, metadata=_r(0.0, 90.0))
    ba_iterations: int = field(default=3, metadata=_r(0, 50))
    # Sec. 3.4's structure-only local BA at each keyframe (keyframe poses held fixed); off, an ablation, was less
    # accurate in the EKF on gps_outage_500s and two ci_* flights (docs/tuning.md)
    local_ba: bool = True
