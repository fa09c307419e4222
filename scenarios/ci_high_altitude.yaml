name: ci_high_altitude
description: "CI: a climb to 100+ m above ground; long-range VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_high_altitude}
timeline:
  - {type: gps_outage, t0_s: 60.0, t1_s: 110.0}
variants: [ekf, ekf_no_vo, ekf_stereo_vo]
gates:
  # Regression gates at 2-3x what was measured (seed 3, over the outage: ekf x 1.11, y 3.24, z 0.78 m;
  # ekf_stereo_vo x 2.99, y 3.08 m; ekf_no_vo x 23.8, y 29.8 m). Tighten as the system improves; never loosen.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 3.0}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 7.0}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 2.0}
  - {variant: ekf_stereo_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 9.0}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_horizontal_m, ratio_to: ekf, threshold: 3.0, comparison: min}
