name: ci_high_altitude
description: "CI: a climb to 100+ m above ground; long-range VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_high_altitude}
timeline:
  - {type: gps_outage, t0_s: 60.0, t1_s: 110.0}
variants: [ekf, ekf_no_vo, ekf_stereo_vo]
gates:
  # Gates on the median over seeds 1, 3, 4 (tests/scenarios/test_ci_scenarios.py), at about 1.3x the medians
  # that `python -m scenarios.campaign ci_high_altitude --seeds 1,3,4` measured at commit a236c1c (ratio gates at the
  # median / 1.3): ekf over the outage x 1.48, y 2.23, z 0.41 m; ekf_stereo_vo horizontal
  # 3.79 m; ekf_no_vo / ekf horizontal 11.8.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 1.93}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 2.9}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.54}
  - {variant: ekf_stereo_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 4.93}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_horizontal_m, ratio_to: ekf, threshold: 9.1, comparison: min}
