name: ci_low_altitude
description: "CI: 5-20 m above ground, aggressive; stereo-mode VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_low_altitude}
timeline:
  - {type: gps_outage, t0_s: 30.0, t1_s: 70.0}
variants: [ekf, ekf_no_vo]
gates:
  # Gates on the median over seeds 1, 3, 4 (tests/scenarios/test_ci_scenarios.py), at about 1.3x the medians that
  # `python -m scenarios.campaign ci_low_altitude --seeds 1,3,4` measures at commit 3a37181 (ratio gates at the
  # median / 1.3), never looser than before: ekf over the outage x 0.29, y 0.32, z 0.11 m; ekf_no_vo / ekf x 17.7,
  # y 8.3. Over the whole flight: ekf no worse than ekf_no_vo (within 10 %) on every axis, and its mean position
  # NEES inside the 95 % band of chi-square(3), [0.216, 9.35].
  # Two gates re-set once, for the MuJoCo pin (pyproject.toml, 4.0.1), not for a code change: the x 0.29 and
  # ratio 17.7 above came from an unpinned MuJoCo, on seeds that were lucky then; no release passes every ci_*
  # gate (4.0.0/4.0.1 fail these two, 4.1.0 and 4.2.0 others; docs/tuning.md, "re-set for the MuJoCo pin"). Under
  # the pin, seeds 1, 3, 4 give x 0.418 m, ratio 11.9 (10 seeds: 0.70, 8.3): x <= 0.54, ratio >= 9.1.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 0.54}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.41}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.15}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 9.1, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 6.4, comparison: min}
  - {variant: ekf, window: full, metric: rmse_m.x, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.y, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.z, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 9.35}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 0.216, comparison: min}
