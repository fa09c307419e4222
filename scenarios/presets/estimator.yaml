# The estimator tuning every scenario starts from (a scenario's `estimator:` block overrides it key by key).
# As a user tunes an EKF for a real airframe: the IMU noise densities are what the IMU reads in flight on this
# quadrotor, motor vibration included (measured on gps_outage_500s, seed 7: accelerometer error 0.29 m/s^2 and
# gyro error 0.0078 rad/s RMS per 100 Hz sample while flying, i.e. 0.029 m/s^2/sqrt(Hz) and 7.8e-4
# rad/s/sqrt(Hz) as white-noise densities), rounded up; the datasheet densities (80 ug/sqrt(Hz),
# 0.03 deg/s/sqrt(Hz)) hold only with the motors stopped. Random walks: the MicroStrain's bias stability
# (sim_world/sensors/presets/imu.yaml), with margin.
imu:
  accelerometer_noise_density: 0.04     # m/s^2/sqrt(Hz)
  gyroscope_noise_density: 1.0e-3       # rad/s/sqrt(Hz)
  accelerometer_random_walk: 1.0e-4     # m/s^3/sqrt(Hz)
  gyroscope_random_walk: 1.0e-5         # rad/s^2/sqrt(Hz)
# The barometer-bias state (beyond the paper, off in the estimator's own defaults): the simulated MS5611
# drifts (Gauss-Markov, 12 Pa ~ 1 m, tau 300 s). Measured on ci_outage (seed 3), ekf_ideal_vo over the
# outage: z RMSE 0.88 m without it, 0.33 m with it; mean position NEES 82 -> 6.6.
baro: {bias_state: true, bias_random_walk_m_sqrt_s: 0.08, sigma_m: 0.35}
