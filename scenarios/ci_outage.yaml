name: ci_outage
description: "CI: a short low-altitude flight with GPS lost for its last 40 s"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_outage}
timeline:
  - {type: gps_outage, t0_s: 50.0, t1_s: 90.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo, ekf_ideal_vo_drift]
gates:
  # Gates on the median over seeds 1, 3, 4 (tests/scenarios/test_ci_scenarios.py), at about 1.3x the medians that
  # `python -m scenarios.campaign ci_outage --seeds 1,3,4` measures at commit 3a37181 (ratio gates at the median / 1.3),
  # never looser than before: ekf over the outage x 0.34, y 0.50, z 0.14 m; ekf_no_vo / ekf x 7.7, y 11.4;
  # ekf_ideal_vo horizontal 0.92 m. Over the whole flight: ekf no worse than ekf_no_vo (within 10 %) on every
  # axis, and its mean position NEES inside the 95 % band of chi-square(3), [0.216, 9.35].
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 0.44}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.65}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.18}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 7.6, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 8.8, comparison: min}
  - {variant: ekf_ideal_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 1.17}
  - {variant: ekf, window: full, metric: rmse_m.x, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.y, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.z, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 9.35}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 0.216, comparison: min}
