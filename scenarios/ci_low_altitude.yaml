name: ci_low_altitude
description: "CI: 5-20 m above ground, aggressive; stereo-mode VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_low_altitude}
timeline:
  - {type: gps_outage, t0_s: 30.0, t1_s: 70.0}
variants: [ekf, ekf_no_vo]
gates:
  # Gates on the median over seeds 1, 3, 4 (tests/scenarios/test_ci_scenarios.py), at about 1.3x the medians
  # that `python -m scenarios.campaign ci_low_altitude --seeds 1,3,4` measured at commit a236c1c (ratio gates at the
  # median / 1.3): ekf over the outage x 0.36, y 0.33, z 0.60 m; ekf_no_vo / ekf x 18.8, y 5.6.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 0.47}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.44}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.79}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 14.4, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 5.0, comparison: min}
