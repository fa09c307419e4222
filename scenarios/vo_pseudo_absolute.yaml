name: vo_pseudo_absolute
description: "VO as a pseudo-absolute measurement for the first 220 s, then relative (Sec. 5.3, Fig. 16)"
seed: 7
mission: {preset: paper_flight}
estimator:
  vo: {vo_mode: pseudo_absolute, pseudo_absolute_until_s: 220.0}
  init: {heading_error_deg: 3.0}   # the paper's XY error in the pseudo-absolute phase comes from the heading
variants: [ekf, ekf_ideal_vo, ekf_no_vo]
