# IMU presets: preset name -> ImuConfig parameters (SI units, Kalibr noise names, all 1-sigma).
# `vibration:` is left at the VibrationConfig defaults (soft-mounted IMU on a running multirotor:
# about 1 m/s^2 and 0.02 rad/s RMS per axis at hover, before averaging); a scenario may override it.
#
# Random walk from bias stability. A datasheet "in-run bias stability" B is the floor of the Allan
# deviation. ASSUMPTION: we model it as a rate random walk K whose Allan deviation K*sqrt(tau/3)
# reaches B at tau_B, i.e. K = B * sqrt(3 / tau_B), with tau_B stated per preset.

microstrain_3dm_gx3_35:
  # The paper's IMU (Sec. 5.1, ref. [27]): LORD MicroStrain 3DM-GX3-35 datasheet values.
  rate_hz: 100.0                                 # the paper's IMU rate
  gyroscope_noise_density: 5.236e-4              # 0.03 deg/s/sqrt(Hz) * pi/180
  gyroscope_random_walk: 4.780e-6                # B = 18 deg/h = 8.727e-5 rad/s, tau_B = 1000 s
  accelerometer_noise_density: 7.845e-4          # 80 ug/sqrt(Hz) * 9.80665
  accelerometer_random_walk: 2.149e-5            # B = 0.04 mg = 3.923e-4 m/s^2, tau_B = 1000 s
  gyroscope_turn_on_bias_sigma_rad_s: 4.363e-3   # initial bias error +-0.25 deg/s, taken as 1-sigma
  accelerometer_turn_on_bias_sigma_m_s2: 0.01961 # initial bias error +-0.002 g, taken as 1-sigma
  gyroscope_scale_factor_sigma: 5.0e-4           # scale factor stability +-0.05 %
  accelerometer_scale_factor_sigma: 5.0e-4       # scale factor stability +-0.05 %
  gyroscope_misalignment_sigma_rad: 8.727e-4     # alignment error +-0.05 deg
  accelerometer_misalignment_sigma_rad: 8.727e-4 # alignment error +-0.05 deg
  gyroscope_range_rad_s: 5.236                   # +-300 deg/s
  accelerometer_range_m_s2: 49.03                # +-5 g

consumer_mems:
  # MPU-6000 class consumer MEMS (InvenSense MPU-6000 datasheet noise and ranges) after the usual
  # flight-controller calibration: boot-time gyro offset removal and a six-position accel calibration
  # (the residual turn-on, scale and misalignment values are ASSUMPTIONS, not datasheet numbers).
  rate_hz: 100.0
  gyroscope_noise_density: 8.727e-5              # 0.005 deg/s/sqrt(Hz)
  gyroscope_random_walk: 1.679e-5                # ASSUMED B = 20 deg/h = 9.696e-5 rad/s, tau_B = 100 s
  accelerometer_noise_density: 3.923e-3          # 400 ug/sqrt(Hz)
  accelerometer_random_walk: 3.397e-4            # ASSUMED B = 0.2 mg = 1.961e-3 m/s^2, tau_B = 100 s
  gyroscope_turn_on_bias_sigma_rad_s: 8.727e-4   # 0.05 deg/s residual after boot calibration
  accelerometer_turn_on_bias_sigma_m_s2: 0.049   # 5 mg residual after calibration (raw: +-50 mg)
  gyroscope_scale_factor_sigma: 5.0e-3           # 0.5 % residual (raw sensitivity tolerance +-3 %)
  accelerometer_scale_factor_sigma: 5.0e-3       # 0.5 % residual (raw +-3 %)
  gyroscope_misalignment_sigma_rad: 5.0e-3       # residual cross-axis (raw cross-axis sensitivity +-2 %)
  accelerometer_misalignment_sigma_rad: 5.0e-3
  gyroscope_range_rad_s: 34.91                   # +-2000 deg/s
  accelerometer_range_m_s2: 156.9                # +-16 g
