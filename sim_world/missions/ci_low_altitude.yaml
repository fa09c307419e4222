# CI: about 80 s of aggressive low-altitude flight (5-20 m above ground) over the take-off area.
name: ci_low_altitude
min_clearance_m: 3.0
accel_m_s2: 3.0
turn_tilt_deg: 30.0
segments:
  - {type: rest, duration_s: 3.0}
  - {type: takeoff, height_agl_m: 8.0, climb_rate_m_s: 2.0, hold_s: 1.0}
  - {type: straight, duration_s: 6.0, speed_m_s: 10.0, height_agl_m: 10.0}
  - {type: figure_eight, repeats: 1, tilt_deg: 35.0, speed_m_s: 12.0}   # aggressive: 35 deg bank reversals
  - {type: straight, duration_s: 6.0, speed_m_s: 10.0, turn_deg: 120.0, height_agl_m: 15.0}
  - {type: circle, turns: 1.0, tilt_deg: 35.0, direction: right, speed_m_s: 12.0}
  - {type: goto, x_m: 0.0, y_m: 0.0, speed_m_s: 8.0, height_agl_m: 8.0}
  - {type: landing, descent_rate_m_s: 1.0, settle_s: 1.0}
  - {type: rest, duration_s: 2.0}
