name: ci_high_altitude
description: "CI: a climb to 100+ m above ground; long-range VO"
seed: 3
mission: {preset: ci_high_altitude}
timeline:
  - {type: gps_outage, t0_s: 60.0, t1_s: 110.0}
variants: [ekf, ekf_no_vo, ekf_stereo_vo]
gates: []
