# CI: about 90 s; low-altitude aggressive flight, then legs (the CI scenario cuts GPS at about 50 s).
name: ci_outage
min_clearance_m: 3.0
accel_m_s2: 3.0
turn_tilt_deg: 30.0
segments:
  - {type: rest, duration_s: 3.0}
  - {type: takeoff, height_agl_m: 8.0, climb_rate_m_s: 2.0, hold_s: 1.0}
  - {type: straight, duration_s: 8.0, speed_m_s: 10.0, height_agl_m: 10.0}
  - {type: figure_eight, repeats: 1, tilt_deg: 30.0, speed_m_s: 10.0}
  - {type: straight, duration_s: 14.0, speed_m_s: 10.0, turn_deg: 90.0, height_agl_m: 15.0}
  - {type: goto, x_m: 0.0, y_m: 0.0, speed_m_s: 10.0, height_agl_m: 8.0}
  - {type: landing, descent_rate_m_s: 1.5, settle_s: 1.0}
  - {type: rest, duration_s: 2.0}
