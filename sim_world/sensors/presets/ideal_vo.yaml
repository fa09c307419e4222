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
  # The real long-range stereo VO's error statistics (mav0/ideal_vo1, variant ekf_ideal_vo_drift): the per-frame
  # noise it states, plus the scale and rotation drift it does not state. Measured at commit 426b72c (VoConfig
  # defaults + scenarios/presets/tuning.yaml, the VO inside the EKF as `ekf` runs it, rendered frames) by
  #   python -m scenarios.vo_statistics gps_outage_500s --seed 7     (7204 relative poses, 5-150 m)
  #   python -m scenarios.vo_statistics ci_outage --seed 3           (922, 8-15 m)
  #   python -m scenarios.vo_statistics ci_high_altitude --seed 3    (1119, 10-130 m)
  # Heights are the camera's above the take-off point; figures are gps_outage_500s's unless named.
  rate_hz: 10.0
  latency_s: 0.1
  translation_sigma_fraction: 0.0
  translation_sigma_floor_m: 0.002     # stated sigma 0.19 cm + 2.28 cm per 100 m (ci_high_altitude 0.02 + 2.61)
  translation_sigma_per_height: 2.3e-4
  rotation_sigma_rad: 1.4e-4           # stated, median 0.141 mrad (0.127 above 90 m, 0.154 below 40 m)
  # scale drift, Gauss-Markov fits to 10 s windows: below 40 m sigma 0.88 %, tau 47 s (window errors -3.05 to
  # +0.61 %; ci_outage 0.56 %, a steady -0.47 %); above 90 m 2.05 %, tau 86 s (-4.59 to +1.79 %; ci_high_altitude
  # 2.44 %, a steady -2.40 %): sigma_s = 0.75 % + 1.1 % per 100 m, tau between the two
  scale_sigma: 0.0075
  scale_sigma_per_height: 1.1e-4
  scale_tau_s: 60.0
  # rotation drift rate per axis, Gauss-Markov fits: below 40 m 0.36 mrad/s (ci_outage 0.70), above 90 m 0.17
  # (ci_high_altitude 0.21), tau 10 s in both bands: one value between them (no height dependence modelled)
  rotation_drift_sigma_rad_s: 2.5e-4
  rotation_drift_tau_s: 10.0
