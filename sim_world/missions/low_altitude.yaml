# About 12 min of aggressive low-altitude flight, 5-20 m above ground (stereo VO in its stereo mode).
name: low_altitude
min_clearance_m: 3.0
accel_m_s2: 3.0
climb_rate_m_s: 2.0
turn_tilt_deg: 30.0
segments:
  - {type: rest, duration_s: 5.0}
  - {type: takeoff, height_agl_m: 8.0, climb_rate_m_s: 2.0, hold_s: 2.0}
  - {type: straight, duration_s: 15.0, speed_m_s: 10.0, height_agl_m: 10.0}
  - {type: figure_eight, repeats: 2, tilt_deg: 35.0, speed_m_s: 12.0}
  - {type: straight, duration_s: 25.0, speed_m_s: 11.0, turn_deg: 90.0, height_agl_m: 15.0}
  - {type: lawnmower, lanes: 10, lane_length_m: 300.0, spacing_m: 30.0, first_turn: right, speed_m_s: 10.0,
     height_agl_m: 8.0}
  - {type: circle, turns: 3.0, tilt_deg: 35.0, direction: left, speed_m_s: 12.0}
  - {type: straight, duration_s: 30.0, speed_m_s: 12.0, turn_deg: -120.0, height_agl_m: 18.0}
  - {type: figure_eight, repeats: 2, tilt_deg: 35.0, speed_m_s: 11.0, height_agl_m: 12.0}
  - {type: straight, duration_s: 30.0, speed_m_s: 12.0, turn_deg: 90.0, height_agl_m: 6.0}
  - {type: circle, turns: 2.0, tilt_deg: 30.0, direction: right, speed_m_s: 10.0, height_agl_m: 10.0}
  - {type: straight, duration_s: 25.0, speed_m_s: 12.0, turn_deg: -45.0, height_agl_m: 20.0}
  - {type: figure_eight, repeats: 1, tilt_deg: 35.0, speed_m_s: 12.0, height_agl_m: 10.0}
  - {type: goto, x_m: 0.0, y_m: 0.0, speed_m_s: 12.0, height_agl_m: 8.0}
  - {type: landing, descent_rate_m_s: 1.0, settle_s: 2.0}
  - {type: rest, duration_s: 5.0}
