# The paper's flight (Song et al. 2017, Sec. 5): 12 min, take-off at (0, 0), aggressive low-altitude flight
# 5-20 m above ground, a sharp climb to 100-150 m above ground at about 400 s, high-altitude legs, return,
# descent and landing near the start. At rest on the ground for the first 5 s (roll/pitch initialisation).
name: paper_flight
min_clearance_m: 3.0
accel_m_s2: 3.0
climb_rate_m_s: 2.0
turn_tilt_deg: 30.0
segments:
  - {type: rest, duration_s: 5.0}
  - {type: takeoff, height_agl_m: 10.0, climb_rate_m_s: 2.0, hold_s: 2.0}
  - {type: straight, duration_s: 15.0, speed_m_s: 10.0, height_agl_m: 12.0}
  - {type: figure_eight, repeats: 2, tilt_deg: 35.0, speed_m_s: 12.0}        # aggressive
  - {type: straight, duration_s: 20.0, speed_m_s: 10.0, turn_deg: 90.0, height_agl_m: 15.0}
  - {type: lawnmower, lanes: 6, lane_length_m: 250.0, spacing_m: 30.0, first_turn: left, speed_m_s: 10.0,
     height_agl_m: 10.0}
  - {type: circle, turns: 3.0, tilt_deg: 35.0, direction: right, speed_m_s: 12.0}   # aggressive
  - {type: straight, duration_s: 30.0, speed_m_s: 12.0, turn_deg: -60.0, height_agl_m: 20.0}
  - {type: figure_eight, repeats: 1, tilt_deg: 35.0, speed_m_s: 11.0, height_agl_m: 12.0}   # aggressive
  - {type: straight, duration_s: 20.0, speed_m_s: 12.0, turn_deg: 120.0, height_agl_m: 8.0}
  - {type: climb, height_agl_m: 120.0, climb_rate_m_s: 5.0, speed_m_s: 6.0}   # the sharp climb, ~400 s
  - {type: straight, duration_s: 53.0, speed_m_s: 12.0, height_agl_m: 130.0}
  - {type: circle, turns: 1.0, radius_m: 150.0, direction: left, speed_m_s: 12.0}
  - {type: straight, duration_s: 45.0, speed_m_s: 14.0, turn_deg: -90.0, height_agl_m: 140.0}
  - {type: goto, x_m: 0.0, y_m: 0.0, speed_m_s: 14.0, height_agl_m: 120.0}
  - {type: descent, height_agl_m: 10.0, climb_rate_m_s: 4.0, speed_m_s: 0.0}
  - {type: landing, descent_rate_m_s: 1.0, settle_s: 2.0}
  - {type: rest, duration_s: 6.0}
