"""The stochastic-cloning EKF of Song, Nuske, Scherer (Sensors 2017, Sec. 4) on measurement records.

Entry point: ``estimator.pipeline.run_estimator(records, config, odometry=None) -> EstimatorResult``; on a
dataset folder (EuRoC layout, read through ``euroc``): ``python -m estimator.run DATASET --out DIR``
(``dataset_run``), configured from the folder's sensor.yaml files by ``configure``.

- ``config``: ``EkfConfig`` (load from YAML with ``estimator.config.load_ekf_config``).
- ``state``: the nominal ``NavState`` and the named error-state slices ``IDX`` (Eq. 19, 20, 26; optional
  barometer-bias and GPS-error slots beyond the paper).
- ``propagation``: IMU integration (Eq. 18, 21) and the Jacobians J_S, J_W (Eq. 22-25).
- ``rotation``: exp, log, J_r^-1 and 3x3 products on python floats, for the hot loop.
- ``state_helper``: the only owner of P: propagate (Eq. 27-29), gated Joseph update (Eq. 37-38), clone, reset.
- ``updates``: one module per sensor (``gps`` Eq. 39-40, ``baro`` Eq. 41-42, ``vo_relative`` Eq. 31-36,
  ``vo_pseudo_absolute``), each building H, residual and R.
- ``alignment``: roll/pitch at rest (Sec. 5.2), heading from the config, P(0) of Eq. 30.
- ``ekf``: the filter with its ring buffer for delayed measurements (Sec. 4.4, Fig. 8).
- ``odometry``: the ``FrameOdometry`` protocol the VO (``estimator.vo``) implements.
- ``arrival``: records in arrival order (the input contract), shared with the scenario runner.
- ``synthetic`` / ``bench``: a synthetic measurement stream and ``python -m estimator.bench`` (thread CPU
  time per IMU sample at the harness's rates and at the older stress rates).

The estimator never imports the simulator, MuJoCo, rerun, evaluation or scenarios.
"""

import measurements  # noqa: F401  (first: measurements.cpu_baseline pins the numeric kernels before numpy loads)
