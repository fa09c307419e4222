name: ci_low_altitude
description: "CI: 5-20 m above ground, aggressive; stereo-mode VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_low_altitude}
timeline:
  - {type: gps_outage, t0_s: 30.0, t1_s: 70.0}
variants: [ekf, ekf_no_vo]
gates:
  # Gates on the median over seeds 1-10 (tests/scenarios/test_ci_scenarios.py), set on the ten-seed medians that
  # `python -m scenarios.campaign ci_low_altitude --seeds 10 --jobs 2` measures at commit a4e9d91 (MuJoCo 4.0.1): each at
  # 1.3x its median (ratio gates at the median / 1.3), or the gate before it where that is tighter and the ten-seed
  # median passes it. Over the whole flight: ekf no worse than ekf_no_vo (within 10 %) on every axis, and its mean
  # position NEES inside the 95 % band of chi-square(3), [0.216, 9.35].
  # Ten-seed medians: ekf over the outage x 0.70, y 0.50, z 0.136 m; ekf_no_vo / ekf x 8.3, y 6.9. Until then the
  # gates were on seeds 1, 3, 4 (x 0.42, y 0.35 m, ratio x 11.9 there): x <= 0.54, y <= 0.41 and ratio x >= 9.1,
  # which the default fails on ten seeds (and on 67 %, 93 % and 67 % of the 3-seed subsets), are re-set at 0.91,
  # 0.65 and 6.4 (docs/tuning.md, "The CI on ten seeds"); z and the y ratio are kept.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 0.91}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.65}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.15}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 6.4, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 6.4, comparison: min}
  - {variant: ekf, window: full, metric: rmse_m.x, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.y, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.z, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 9.35}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 0.216, comparison: min}
