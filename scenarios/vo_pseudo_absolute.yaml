name: vo_pseudo_absolute
description: "VO as a pseudo-absolute measurement for the first 220 s, then relative (Sec. 5.3, Fig. 16)"
seed: 7
mission: {preset: paper_flight}
estimator:
  vo_mode: pseudo_absolute
  pseudo_absolute_until_s: 220.0
  initial_heading_error_deg: 3.0
variants: [ekf, ekf_ideal_vo, ekf_no_vo]
