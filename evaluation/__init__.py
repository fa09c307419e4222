"""Scoring of runs against ground truth (DESIGN.md §3): metrics, gates, metrics.json, report, plots, rerun.

Reads ground truth and estimates from records or run-folder files; never imports sim_world, estimator,
scenarios or mujoco. Entry points: :func:`evaluation.pipeline.evaluate_run` (score and write a run folder),
:func:`evaluation.pipeline.rescore_run` (re-score a run folder from its files), ``python -m evaluation.score``
(any trajectory against a dataset folder, or beside a run folder's variants).
"""

import measurements  # noqa: F401  (first: measurements.cpu_baseline pins the numeric kernels before numpy loads)
