name: ci_high_altitude
description: "CI: a climb to 100+ m above ground; long-range VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_high_altitude}
timeline:
  - {type: gps_outage, t0_s: 60.0, t1_s: 110.0}
variants: [ekf, ekf_no_vo, ekf_stereo_vo]
gates:
  # Gates on the median over seeds 1, 3, 4 (tests/scenarios/test_ci_scenarios.py), at about 1.3x the medians that
  # `python -m scenarios.campaign ci_high_altitude --seeds 1,3,4` measures at commit 3a37181 (ratio gates at the
  # median / 1.3), never looser than before: ekf over the outage x 1.28, y 0.69, z 0.41 m; ekf_stereo_vo
  # horizontal 4.92 m; ekf_no_vo / ekf horizontal 12.6. Over the whole flight: ekf no worse than ekf_no_vo
  # (within 10 %) on every axis, and its mean position NEES inside the 95 % band of chi-square(3), [0.216, 9.35].
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 1.66}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.89}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.53}
  - {variant: ekf_stereo_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 4.93}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_horizontal_m, ratio_to: ekf, threshold: 9.7, comparison: min}
  - {variant: ekf, window: full, metric: rmse_m.x, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.y, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.z, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 9.35}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 0.216, comparison: min}
