# The tuning every scenario starts from: `estimator:` (the EKF) and `vo:` (the stereo VO); a scenario's own
# `estimator:` and `vo:` blocks override it key by key.
estimator:
# As a user tunes an EKF for a real airframe: the IMU noise is the dataset's Kalibr values (imu0/sensor.yaml, the
# datasheet densities, valid with the motors stopped) inflated for flight, one factor per Kalibr key
# (estimator.configure). Densities: what the IMU reads in flight on this quadrotor, motor vibration included
# (measured on gps_outage_500s, seed 7: 0.029 m/s^2/sqrt(Hz), 7.8e-4 rad/s/sqrt(Hz)), rounded up to 0.04 and
# 1.0e-3; random walks: the MicroStrain's bias stability with margin, 1.0e-4 and 1.0e-5. Each factor is that
# value over the microstrain_3dm_gx3_35 preset's (sim_world/sensors/presets/imu.yaml), to full precision so
# that the filter runs on the very numbers it ran on before the factors; a scenario with another IMU preset
# keeps the factors, so the filter follows the IMU it flies.
  imu:
    in_flight_inflation:
      accelerometer_noise_density: 50.98789037603569   # 0.04 / 7.845e-4
      gyroscope_noise_density: 1.9098548510313216      # 1.0e-3 / 5.236e-4
      accelerometer_random_walk: 4.653327128897162     # 1.0e-4 / 2.149e-5
      gyroscope_random_walk: 2.0920502092050213        # 1.0e-5 / 4.780e-6
  # The barometer-bias state (beyond the paper) stays off, as in the paper. The simulated MS5611 drifts
  # (Gauss-Markov, 12 Pa ~ 1 m, tau 300 s) and the state models that: with ideal VO it helps (ci_outage,
  # seed 3, ekf_ideal_vo over the outage: z RMSE 0.88 m without, 0.33 m with; NEES 82 -> 6.6), but with the
  # real VO the bias absorbs the VO's vertical drift at altitude (ci_high_altitude, ekf: z 0.77 m without,
  # 1.92 m with). Switch it on with estimator: {baro: {bias_state: true}}.
  baro: {bias_state: false, bias_random_walk_m_sqrt_s: 0.08, sigma_m: 0.35}
  # The GPS error state (beyond the paper: north/east first-order Gauss-Markov, Eq. 39 + b). A receiver's
  # error is correlated over minutes (the simulated one: 1.47 m, tau 180 s, 0.3 m white); fused as white
  # noise (the paper) the filter believes its position to ~0.2 m and rejects good fixes once VO makes it
  # confident. Measured on gps_outage_500s (seed 7), before -> after: within 3 sigma x/y over the flight,
  # ekf_no_vo 0.66/0.56 -> 1.00/1.00, ekf 0.28/0.36 -> 0.88/0.83; GPS fixes rejected by ekf 350 -> 242;
  # ekf over the outage x 17.8 -> 13.7 m, y 3.85 -> 1.37 m.
  gps: {bias_state: true, bias_sigma_m: 1.4, bias_tau_s: 180.0, bias_white_floor_m: 0.3}
vo:
  # prior_in_estimate: the paper's Eq. 8 blend (w = reprojection_weight) stays on for the scenarios until the
  # VO's correlated errors are fused as such (issue 11, Sec. 2): with the vision-only answer (false, the
  # library default) and per-frame white fusion, gps_outage_500s seed 7 gave ekf x/y 25.70/2.79 m over the
  # outage against 11.02/1.11 m with the blend (`python -m scenarios.run gps_outage_500s`, both with
  # `subpixel: bspline`; one seed, so a pointer, not a decision), and the ci_* medians of 3 seeds missed two of their gates
  # (`python -m pytest tests/scenarios/test_ci_scenarios.py`). The blend's cost: a 1 %-biased prior comes out
  # at 76 % in the VO's translation at 130 m, 0.2 % vision-only (`python -m estimator.vo.bench --prior-leak`).
  prior_in_estimate: true
  reprojection_weight: 0.9
