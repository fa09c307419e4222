# GPS presets: preset name -> GpsConfig parameters (1-sigma per axis; world ENU error axes).
ublox_m8n_standalone:
  # A standalone (no RTK/SBAS) u-blox M8N-class receiver as on most MAVs: about 1.5 m horizontal
  # 1-sigma per axis in total, vertical about twice that; the slow part wanders with a correlation
  # time of a few minutes (ionosphere/ephemeris/multipath mix), the fast part is receiver noise.
  rate_hz: 4.0                      # the paper's GPS rate (Sec. 5.1)
  latency_s: 0.1                    # fix time to arrival at the estimator
  t_bg_m: [-0.10, 0.0, -0.25]       # antenna on a mast behind and above the IMU (FRD: z down)
  white_sigma_horizontal_m: 0.3
  white_sigma_vertical_m: 0.6
  markov_sigma_horizontal_m: 1.47   # hypot(0.3, 1.47) = 1.50 m horizontal total
  markov_sigma_vertical_m: 2.94     # hypot(0.6, 2.94) = 3.00 m vertical total
  markov_tau_s: 180.0
  velocity_sigma_m_s: 0.1
  num_sats: 12
