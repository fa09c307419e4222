name: repetitive_texture
description: "Flight over the repetitive-texture terrain (Fig. 10f: similar texture)"
seed: 7
world:
  render: {texture: repetitive}
mission: {preset: low_altitude}
variants: [ekf, vo_only, ekf_no_vo]
