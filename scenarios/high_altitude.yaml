name: high_altitude
description: "Long legs at 100-150 m above ground: the long-range VO case (Table 1, Fig. 14)"
seed: 7
mission: {preset: high_altitude}
variants: [vo_only, ekf_stereo_vo, ekf, ekf_no_vo]
