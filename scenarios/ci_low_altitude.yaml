name: ci_low_altitude
description: "CI: 5-20 m above ground, aggressive; stereo-mode VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_low_altitude}
timeline:
  - {type: gps_outage, t0_s: 30.0, t1_s: 70.0}
variants: [ekf, ekf_no_vo]
gates:
  # Regression gates at 2-3x what was measured (seed 3, ekf over the outage: x 0.62, y 0.47, z 0.69 m;
  # ekf_no_vo x 7.2, y 13.7 m). Tighten as the system improves; never loosen.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 1.5}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 1.5}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 1.5}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 5.0, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 5.0, comparison: min}
