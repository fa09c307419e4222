name: ci_outage
description: "CI: a short low-altitude flight with GPS lost for its last 40 s"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_outage}
timeline:
  - {type: gps_outage, t0_s: 50.0, t1_s: 90.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo]
gates:
  # Regression gates at 2-3x what the system measured when they were written (seed 3, ekf over the outage:
  # x 0.61, y 0.88, z 0.89 m; ekf_no_vo x 10.4, y 7.2 m; ekf_ideal_vo horizontal 0.80 m). The VO's decisions
  # depend on its prior, so tiny numerical changes move these figures by some 10 %: margins are wide.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 1.5}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 2.0}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 2.0}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 5.0, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 3.0, comparison: min}
  - {variant: ekf_ideal_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 2.0}
