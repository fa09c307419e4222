name: ci_outage
description: "CI: a short low-altitude flight with GPS lost for its last 40 s"
seed: 3
mission: {preset: ci_outage}
timeline:
  - {type: gps_outage, t0_s: 50.0, t1_s: 90.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo]
gates:
  # Regression gates, set at about twice what the system measured when they were written (seed 3:
  # ekf x 0.61, y 0.45, z 0.08 m; ekf_no_vo x 9.7, y 7.3 m; ekf_ideal_vo NEES 6.6). Tighten, never loosen.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 1.2}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 1.0}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.3}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 5.0, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 5.0, comparison: min}
  - {variant: ekf_ideal_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 1.6}
  - {variant: ekf_ideal_vo, window: full, metric: nees_pos_mean, threshold: 12.0}
