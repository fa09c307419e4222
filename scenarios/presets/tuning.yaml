# The tuning every scenario starts from: `estimator:` (the EKF) and `vo:` (the stereo VO); a scenario's own
# `estimator:` and `vo:` blocks override it key by key. One line of reason per key; the experiments behind
# them (commands, seeds, commits, figures) are in docs/tuning.md.
estimator:
  imu:
    # the dataset's Kalibr values x one factor each for flight (vibration): in-flight values / MicroStrain preset's
    in_flight_inflation:
      accelerometer_noise_density: 50.98789037603569   # 0.04 / 7.845e-4
      gyroscope_noise_density: 1.9098548510313216      # 1.0e-3 / 5.236e-4
      accelerometer_random_walk: 4.653327128897162     # 1.0e-4 / 2.149e-5
      gyroscope_random_walk: 2.0920502092050213        # 1.0e-5 / 4.780e-6
  # baro bias state on (beyond the paper): the barometer drifts; without it the filter is overconfident in z
  baro: {bias_state: true, bias_random_walk_m_sqrt_s: 0.08, sigma_m: 0.35}
  # GPS error state on: a receiver's error is correlated over minutes (Gauss-Markov: sigma 1.4 m, tau 180 s)
  gps: {bias_state: true, bias_sigma_m: 1.4, bias_tau_s: 180.0, bias_white_floor_m: 0.3}
  # VO-scale state on (beyond the paper): the VO's scale error is common to the frames of its map
  vo: {scale_state: true, scale_sigma: 0.02, scale_random_walk_per_sqrt_s: 3.0e-4}
vo:
  # the paper's Eq. 8 blend: vision-only answers were less accurate in the 5-seed campaigns (docs/tuning.md)
  prior_in_estimate: true
  # w = 0.9: a heavy IMU prior fed the EKF's own drift back to it as vision
  reprojection_weight: 0.9
