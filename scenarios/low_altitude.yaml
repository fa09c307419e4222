name: low_altitude
description: "5-20 m above ground with aggressive manoeuvres: stereo mode"
seed: 7
mission: {preset: low_altitude}
variants: [ekf, ekf_no_vo, vo_only]
