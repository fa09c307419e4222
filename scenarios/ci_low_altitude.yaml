name: ci_low_altitude
description: "CI: 5-20 m above ground, aggressive; stereo-mode VO"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_low_altitude}
timeline:
  - {type: gps_outage, t0_s: 30.0, t1_s: 70.0}
variants: [ekf, ekf_no_vo]
gates:
  # Gates on the median over seeds 1-10 (tests/scenarios/test_ci_scenarios.py), set on the ten-seed medians that
  # `python -m scenarios.campaign ci_low_altitude --seeds 10 --jobs 2` measures at commit ded4e8e (MuJoCo 4.0.1, the numeric
  # kernels pinned by measurements.cpu_baseline, so that every x86-64 machine gives these bytes): each at 1.3x its
  # median (ratio gates at the median / 1.3), or the gate before it where that is tighter and the ten-seed median
  # passes it. Over the whole flight: ekf no worse than ekf_no_vo (within 10 %) on every axis, and its mean
  # position NEES inside the 95 % band of chi-square(3), [0.216, 9.35].
  # Ten-seed medians: ekf over the outage x 0.584, y 0.518, z 0.136 m; ekf_no_vo / ekf x 8.2, y 9.6 (the gates
  # before were on another machine's kernels, docs/tuning.md "One set of numeric kernels"): x and the y ratio are
  # tightened, y, z and the x ratio kept. The same command at 995b65c (vo.long_range_max_depth_per_height: 5):
  # x 0.592, y 0.491, z 0.135 m; ekf_no_vo / ekf x 8.2, y 9.8.
  # Redraws (docs/tuning.md, "Redraws"): the same command with `--variants ekf --sweep vo.redraw=1,2,3` at f62b94f
  # (the same code, each prior's translation changed in its last bits) gives three more draws of every seed.
  # Ten-seed medians over the committed draw and the three: x 0.592, 0.597, 0.616, 0.529; y 0.491, 0.440, 0.404,
  # 0.460; z 0.135, 0.139, 0.139, 0.159 m; ekf_no_vo / ekf y 9.83, 7.75, 8.56, 7.37. z <= 0.15 fails the third
  # redraw and is re-set at its median with a 10 % margin (0.175); every other gate passes every draw and is kept.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 0.76}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.65}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.175}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 6.4, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 7.3, comparison: min}
  - {variant: ekf, window: full, metric: rmse_m.x, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.y, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.z, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 9.35}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 0.216, comparison: min}
