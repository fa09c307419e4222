name: ci_low_altitude
description: "CI: 5-20 m above ground, aggressive; stereo-mode VO"
seed: 3
mission: {preset: ci_low_altitude}
timeline:
  - {type: gps_outage, t0_s: 30.0, t1_s: 70.0}
variants: [ekf, ekf_no_vo]
gates: []
