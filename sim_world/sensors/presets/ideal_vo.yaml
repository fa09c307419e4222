# Ideal-VO presets: preset name -> IdealVoConfig parameters (1-sigma).
long_range_stereo:
  # ASSUMED noise of the order of the paper's long-range stereo VO (Table 1: a few metres of path RMSE
  # over the 12-min flight), at the paper's stereo rate.
  rate_hz: 10.0                     # stereo rate (Sec. 5.1)
  latency_s: 0.1                    # image transfer + VO computation
  translation_sigma_fraction: 0.01  # of the distance between frames
  translation_sigma_floor_m: 0.01
  rotation_sigma_rad: 0.002
long_range_stereo_measured:
  # The real long-range stereo VO's error statistics (mav0/ideal_vo1, variant ekf_ideal_vo_drift): per-frame
  # noise as it states it, plus the scale and rotation drift it does not state. PLACEHOLDER, measured below.
  rate_hz: 10.0
  latency_s: 0.1
  translation_sigma_fraction: 0.0
  translation_sigma_floor_m: 0.004
  translation_sigma_per_height: 1.7e-4
  rotation_sigma_rad: 1.5e-4
  scale_sigma: 0.004
  scale_sigma_per_height: 1.5e-4
  scale_tau_s: 60.0
  rotation_drift_sigma_rad_s: 3.0e-4
  rotation_drift_tau_s: 30.0
