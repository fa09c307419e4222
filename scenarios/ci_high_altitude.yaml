name: ci_high_altitude
description: "CI: a climb to 100+ m above ground; long-range VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_high_altitude}
timeline:
  - {type: gps_outage, t0_s: 60.0, t1_s: 110.0}
variants: [ekf, ekf_no_vo, ekf_stereo_vo]
gates:
  # Gates on the median over seeds 1-10 (tests/scenarios/test_ci_scenarios.py), set on the ten-seed medians that
  # `python -m scenarios.campaign ci_high_altitude --seeds 10 --jobs 2` measures at commit ded4e8e (MuJoCo 4.0.1, the numeric
  # kernels pinned by measurements.cpu_baseline, so that every x86-64 machine gives these bytes): each at 1.3x its
  # median (ratio gates at the median / 1.3), or the gate before it where that is tighter and the ten-seed median
  # passes it. Over the whole flight: ekf no worse than ekf_no_vo (within 10 %) on every axis, and its mean
  # position NEES inside the 95 % band of chi-square(3), [0.216, 9.35].
  # Ten-seed medians: ekf over the outage x 0.670, y 2.59, z 0.418 m; ekf_stereo_vo horizontal 3.72 m; ekf_no_vo /
  # ekf horizontal 9.29. The gates before were set on another machine's kernels (docs/tuning.md, "One set of numeric
  # kernels"; ratio 10.2 there): the ratio gate of 9.7, failed with the pinned kernels, is re-set at 7.1; x is
  # tightened, y, z and ekf_stereo_vo kept. The same command at 995b65c (vo.long_range_max_depth_per_height: 5):
  # x 0.827, y 1.23, z 0.397 m; ekf_stereo_vo 3.07 m; ekf_no_vo / ekf 12.6.
  # Redraws (docs/tuning.md, "Redraws"): the same command with `--variants ekf --sweep vo.redraw=1,2,3` at f62b94f
  # (the same code, each prior's translation changed in its last bits) gives three more draws of every seed.
  # Ten-seed medians over the committed draw and the three: x 0.827, 0.941, 0.834, 0.779; y 1.23, 1.10, 0.919, 1.42;
  # z 0.397, 0.397, 0.385, 0.357 m; ekf_no_vo / ekf 12.6, 13.4, 13.1, 14.3 (ekf_stereo_vo, a VO variant too, was not
  # redrawn). x <= 0.88 fails the first redraw and is re-set at its median with a 10 % margin (1.04); every other
  # gate passes every draw and is kept.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 1.04}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 2.73}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.53}
  - {variant: ekf_stereo_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 4.38}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_horizontal_m, ratio_to: ekf, threshold: 7.1, comparison: min}
  - {variant: ekf, window: full, metric: rmse_m.x, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.y, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.z, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 9.35}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 0.216, comparison: min}
