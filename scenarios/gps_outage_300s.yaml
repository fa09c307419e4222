name: gps_outage_300s
description: "The paper's 12-minute flight; GPS lost from 300 s to 360 s (Table 2, rows 1-2)"
seed: 7
mission: {preset: paper_flight}
timeline:
  - {type: gps_outage, t0_s: 300.0, t1_s: 360.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo, ekf_ideal_vo_drift]
gates:
  # The paper's Table 2 figures for the full system over [300, 360] s, against the truth the paper scored
  # against (truth: paper: GPS minus its first fix, barometer minus its value at rest); never loosened.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 1.38, truth: paper}  # paper Table 2: 1.3782 m
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 2.27, truth: paper}  # paper Table 2: 2.2670 m
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.59, truth: paper}  # paper Table 2: 0.5859 m
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 5.0, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 5.0, comparison: min}
  # Against the true truth, at the ceilings that ekf_ideal_vo measures (median of 10 seeds over the outage,
  # `python -m scenarios.campaign gps_outage_300s --seeds 10`, commit 3a37181): x 1.40, y 1.33, z 0.65 m.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 1.40}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 1.33}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.65}
