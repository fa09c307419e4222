name: ci_outage
description: "CI: a short low-altitude flight with GPS lost for its last 40 s"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_outage}
timeline:
  - {type: gps_outage, t0_s: 50.0, t1_s: 90.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo]
gates:
  # Gates on the median over seeds 1, 3, 4 (tests/scenarios/test_ci_scenarios.py), at about 1.3x the medians
  # that `python -m scenarios.campaign ci_outage --seeds 1,3,4` measured at commit a236c1c (ratio gates at the
  # median / 1.3): ekf over the outage x 0.56, y 0.73, z 0.64 m; ekf_no_vo / ekf x 10.0, y 9.6;
  # ekf_ideal_vo horizontal 0.90 m.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 0.74}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.96}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.83}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 7.6, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 7.4, comparison: min}
  - {variant: ekf_ideal_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 1.17}
