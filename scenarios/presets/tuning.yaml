# What every scenario adds to the estimator's own defaults (estimator/config.py, estimator/vo/config.py, which
# are what the scenarios fly): only what is specific to this harness's simulated airframe. A scenario's own
# `estimator:` and `vo:` blocks override it key by key. The experiments behind the values (commands, seeds,
# commits, figures) are in docs/tuning.md.
estimator:
  imu:
    # the dataset's Kalibr values x one factor each for flight (vibration): in-flight values / MicroStrain preset's
    in_flight_inflation:
      accelerometer_noise_density: 50.98789037603569   # 0.04 / 7.845e-4
      gyroscope_noise_density: 1.9098548510313216      # 1.0e-3 / 5.236e-4
      accelerometer_random_walk: 4.653327128897162     # 1.0e-4 / 2.149e-5
      gyroscope_random_walk: 2.0920502092050213        # 1.0e-5 / 4.780e-6
