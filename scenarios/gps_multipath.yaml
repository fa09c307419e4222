name: gps_multipath
description: "GPS multipath jumps of several metres with good reported accuracy: the chi-square test must reject them"
seed: 7
mission: {preset: paper_flight}
timeline:
  - {type: gps_multipath, t0_s: 150.0, t1_s: 165.0, offset_enu_m: [8.0, -6.0, 4.0]}
  - {type: gps_multipath, t0_s: 450.0, t1_s: 470.0, offset_enu_m: [-10.0, 5.0, 6.0]}
  - {type: gps_degraded, t0_s: 600.0, t1_s: 640.0}
variants: [ekf_ideal_vo, ekf_no_vo, ekf]
