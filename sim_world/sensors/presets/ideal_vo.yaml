# Ideal-VO presets: preset name -> IdealVoConfig parameters (1-sigma).
long_range_stereo:
  # ASSUMED noise of the order of the paper's long-range stereo VO (Table 1: a few metres of path RMSE
  # over the 12-min flight), at the paper's stereo rate.
  rate_hz: 10.0                     # stereo rate (Sec. 5.1)
  latency_s: 0.1                    # image transfer + VO computation
  translation_sigma_fraction: 0.01  # of the distance between frames
  translation_sigma_floor_m: 0.01
  rotation_sigma_rad: 0.002
