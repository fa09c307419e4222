name: ci_outage
description: "CI: a short low-altitude flight with GPS lost for its last 40 s"
seed: 3
mission: {preset: ci_outage}
timeline:
  - {type: gps_outage, t0_s: 50.0, t1_s: 90.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo]
gates: []
