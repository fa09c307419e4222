name: ci_high_altitude
description: "CI: a climb to 100+ m above ground; long-range VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_high_altitude}
timeline:
  - {type: gps_outage, t0_s: 60.0, t1_s: 110.0}
variants: [ekf, ekf_no_vo, ekf_stereo_vo]
gates:
  # Gates on the median over seeds 1-10 (tests/scenarios/test_ci_scenarios.py), set on the ten-seed medians that
  # `python -m scenarios.campaign ci_high_altitude --seeds 10 --jobs 2` measures at commit a4e9d91 (MuJoCo 4.0.1): each at
  # 1.3x its median (ratio gates at the median / 1.3), or the gate before it where that is tighter and the ten-seed
  # median passes it. Over the whole flight: ekf no worse than ekf_no_vo (within 10 %) on every axis, and its mean
  # position NEES inside the 95 % band of chi-square(3), [0.216, 9.35].
  # Ten-seed medians: ekf over the outage x 0.92, y 2.10, z 0.51 m; ekf_stereo_vo horizontal 3.37 m; ekf_no_vo /
  # ekf horizontal 10.2. Until then the gates were on seeds 1, 3, 4, where the default was lucky (y 0.68 m there,
  # 2.10 over ten): the y gate of 0.89 m, failed by the default on ten seeds and on 82 % of the 3-seed subsets, is
  # re-set at 2.73 (docs/tuning.md, "The CI on ten seeds"); x, ekf_stereo_vo are tightened, z and the ratio kept.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 1.2}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 2.73}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.53}
  - {variant: ekf_stereo_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 4.38}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_horizontal_m, ratio_to: ekf, threshold: 9.7, comparison: min}
  - {variant: ekf, window: full, metric: rmse_m.x, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.y, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.z, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 9.35}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 0.216, comparison: min}
