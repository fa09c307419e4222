name: ci_outage
description: "CI: a short low-altitude flight with GPS lost for its last 40 s"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_outage}
timeline:
  - {type: gps_outage, t0_s: 50.0, t1_s: 90.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo, ekf_ideal_vo_drift]
gates:
  # Gates on the median over seeds 1-10 (tests/scenarios/test_ci_scenarios.py), set on the ten-seed medians that
  # `python -m scenarios.campaign ci_outage --seeds 10 --jobs 2` measures at commit a4e9d91 (MuJoCo 4.0.1): each at
  # 1.3x its median (ratio gates at the median / 1.3), or the gate before it where that is tighter and the ten-seed
  # median passes it. Over the whole flight: ekf no worse than ekf_no_vo (within 10 %) on every axis, and its mean
  # position NEES inside the 95 % band of chi-square(3), [0.216, 9.35].
  # Ten-seed medians: ekf over the outage x 0.395, y 0.667, z 0.128 m; ekf_no_vo / ekf x 9.5, y 11.2; ekf_ideal_vo
  # horizontal 1.15 m. Until then the gates were on seeds 1, 3, 4 (y 0.57 m there): y <= 0.65, which the default
  # fails on ten seeds (and on 50 % of the 3-seed subsets), is re-set at 0.87 (docs/tuning.md, "The CI on ten
  # seeds"); z is tightened, the others kept.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 0.44}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.87}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.166}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 7.6, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 8.8, comparison: min}
  - {variant: ekf_ideal_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 1.17}
  - {variant: ekf, window: full, metric: rmse_m.x, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.y, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.z, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 9.35}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 0.216, comparison: min}
