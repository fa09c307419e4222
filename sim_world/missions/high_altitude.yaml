# About 12 min of high-altitude flight: a quick climb to 100-150 m above ground and long legs (stereo VO in
# its long-range, monocular-like mode).
name: high_altitude
min_clearance_m: 3.0
accel_m_s2: 2.5
climb_rate_m_s: 2.0
turn_tilt_deg: 25.0
segments:
  - {type: rest, duration_s: 5.0}
  - {type: takeoff, height_agl_m: 10.0, climb_rate_m_s: 2.0, hold_s: 2.0}
  - {type: climb, height_agl_m: 110.0, climb_rate_m_s: 5.0, speed_m_s: 5.0}
  - {type: straight, duration_s: 60.0, speed_m_s: 12.0, height_agl_m: 120.0}
  - {type: straight, duration_s: 50.0, speed_m_s: 12.0, turn_deg: 90.0, height_agl_m: 140.0}
  - {type: lawnmower, lanes: 4, lane_length_m: 600.0, spacing_m: 150.0, first_turn: left, speed_m_s: 13.0,
     height_agl_m: 130.0}
  - {type: circle, turns: 1.0, radius_m: 200.0, direction: right, speed_m_s: 12.0, height_agl_m: 150.0}
  - {type: straight, duration_s: 50.0, speed_m_s: 14.0, turn_deg: 135.0, height_agl_m: 110.0}
  - {type: goto, x_m: 0.0, y_m: 0.0, speed_m_s: 14.0, height_agl_m: 120.0}
  - {type: descent, height_agl_m: 10.0, climb_rate_m_s: 4.0, speed_m_s: 0.0}
  - {type: landing, descent_rate_m_s: 1.0, settle_s: 2.0}
  - {type: rest, duration_s: 5.0}
