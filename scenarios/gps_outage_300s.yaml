name: gps_outage_300s
description: "The paper's 12-minute flight; GPS lost from 300 s to 360 s (Table 2, rows 1-2)"
seed: 7
mission: {preset: paper_flight}
timeline:
  - {type: gps_outage, t0_s: 300.0, t1_s: 360.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo]
gates:
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, max: 1.38, note: "paper Table 2: 1.3782 m"}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, max: 2.27, note: "paper Table 2: 2.2670 m"}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, max: 0.59, note: "paper Table 2: 0.5859 m"}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, min: 5.0}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, min: 5.0}
