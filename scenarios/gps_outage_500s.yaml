name: gps_outage_500s
description: "The paper's 12-minute flight; GPS lost from 500 s to the end (Table 2, rows 3-4)"
seed: 7
mission: {preset: paper_flight}
timeline:
  - {type: gps_outage, t0_s: 500.0, t1_s: 720.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo, ekf_ideal_vo_drift]
gates:
  # The paper's Table 2 figures for the full system over [500, 720] s, against the truth the paper scored
  # against (truth: paper: GPS minus its first fix, barometer minus its value at rest); never loosened.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 3.57, truth: paper}  # paper Table 2: 3.5654 m
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 3.88, truth: paper}  # paper Table 2: 3.8767 m
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.55, truth: paper}  # paper Table 2: 0.5535 m
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 5.0, comparison: min}  # IMU alone drifts
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 5.0, comparison: min}  # IMU alone drifts
  # Against the true truth, at the ceilings that ekf_ideal_vo measures (median of 10 seeds over the outage,
  # `python -m scenarios.campaign gps_outage_500s --seeds 10`, commit 3a37181): x 4.01, y 5.22, z 1.50 m.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 4.01}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 5.22}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 1.50}
