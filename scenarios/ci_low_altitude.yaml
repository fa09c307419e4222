name: ci_low_altitude
description: "CI: 5-20 m above ground, aggressive; stereo-mode VO"
seed: 3
mission: {preset: ci_low_altitude}
timeline:
  - {type: gps_outage, t0_s: 30.0, t1_s: 70.0}
variants: [ekf, ekf_no_vo]
gates:
  # Regression gates, about twice what was measured (seed 3: ekf x 0.25, y 0.37, z 0.09 m; ekf_no_vo x 5.4,
  # y 13.8 m). Tighten, never loosen.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 0.6}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.8}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.3}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 5.0, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 5.0, comparison: min}
