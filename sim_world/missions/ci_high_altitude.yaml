# CI: about 110 s; a quick climb to more than 100 m above ground, two legs, return, descent and landing.
name: ci_high_altitude
min_clearance_m: 3.0
accel_m_s2: 3.0
turn_tilt_deg: 25.0
segments:
  - {type: rest, duration_s: 3.0}
  - {type: takeoff, height_agl_m: 10.0, climb_rate_m_s: 3.0, hold_s: 1.0}
  - {type: climb, height_agl_m: 110.0, climb_rate_m_s: 7.0, speed_m_s: 6.0}
  - {type: straight, duration_s: 16.0, speed_m_s: 12.0, height_agl_m: 115.0}
  - {type: straight, duration_s: 12.0, speed_m_s: 12.0, turn_deg: 120.0}
  - {type: goto, x_m: 0.0, y_m: 0.0, speed_m_s: 12.0}
  - {type: descent, height_agl_m: 8.0, climb_rate_m_s: 7.0, speed_m_s: 0.0}
  - {type: landing, descent_rate_m_s: 1.5, settle_s: 1.0}
  - {type: rest, duration_s: 2.0}
