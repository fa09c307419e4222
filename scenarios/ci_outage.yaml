name: ci_outage
description: "CI: a short low-altitude flight with GPS lost for its last 40 s"
seed: 3
images: cache  # the campaign's seeds share the clean renders (noise added on reading): each pose renders once
mission: {preset: ci_outage}
timeline:
  - {type: gps_outage, t0_s: 50.0, t1_s: 90.0}
variants: [ekf, ekf_no_vo, ekf_ideal_vo, ekf_ideal_vo_drift]
gates:
  # Gates on the median over seeds 1-10 (tests/scenarios/test_ci_scenarios.py), set on the ten-seed medians that
  # `python -m scenarios.campaign ci_outage --seeds 10 --jobs 2` measures at commit ded4e8e (MuJoCo 4.0.1, the numeric
  # kernels pinned by measurements.cpu_baseline, so that every x86-64 machine gives these bytes): each at 1.3x its
  # median (ratio gates at the median / 1.3), or the gate before it where that is tighter and the ten-seed median
  # passes it. Over the whole flight: ekf no worse than ekf_no_vo (within 10 %) on every axis, and its mean
  # position NEES inside the 95 % band of chi-square(3), [0.216, 9.35].
  # Ten-seed medians: ekf over the outage x 0.337, y 0.545, z 0.198 m; ekf_no_vo / ekf x 16.6, y 14.8; ekf_ideal_vo
  # horizontal 1.15 m. The gates before were set on the medians of one machine whose NumPy and OpenBLAS kernels
  # differed (z 0.128 there; 0.173, 0.184 and 0.198 on this one with three kernel sets): z <= 0.166, failed with the
  # pinned kernels, is re-set at 0.26 (docs/tuning.md, "One set of numeric kernels"); y and both ratios are
  # tightened, x and ekf_ideal_vo kept.
  # Redraws (docs/tuning.md, "Redraws"): the same command with `--variants ekf --sweep vo.redraw=1,2,3` at f62b94f
  # (the same code, each prior's translation changed in its last bits) gives three more draws of every seed.
  # Ten-seed medians over the committed draw and the three: x 0.336, 0.502, 0.341, 0.535 m; ekf_no_vo / ekf x 16.6,
  # 7.89, 13.0, 10.0. The committed draw passed x <= 0.44 and the x ratio >= 12.7; two of the three redraws failed
  # both: those two are re-set to pass every draw, at the worst draw's median with a 10 % margin (x <= 0.59,
  # ratio >= 7.2); every other gate passes every draw and is kept. A code change is a draw too: judge one with
  # `python -m scenarios.campaign.compare BASE OTHER --redraws DIR`, not with these medians alone.
  # Tighten them as the system improves; never loosen them to make a change pass.
  - {variant: ekf, window: gps_outage, metric: rmse_m.x, threshold: 0.59}
  - {variant: ekf, window: gps_outage, metric: rmse_m.y, threshold: 0.71}
  - {variant: ekf, window: gps_outage, metric: rmse_m.z, threshold: 0.26}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.x, ratio_to: ekf, threshold: 7.2, comparison: min}
  - {variant: ekf_no_vo, window: gps_outage, metric: rmse_m.y, ratio_to: ekf, threshold: 11.3, comparison: min}
  - {variant: ekf_ideal_vo, window: gps_outage, metric: rmse_horizontal_m, threshold: 1.17}
  - {variant: ekf, window: full, metric: rmse_m.x, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.y, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: rmse_m.z, ratio_to: ekf_no_vo, threshold: 1.1}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 9.35}
  - {variant: ekf, window: full, metric: nees_pos_mean, threshold: 0.216, comparison: min}
