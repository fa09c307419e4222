"""The dataset boundary: one package reads and writes a dataset folder in the EuRoC/ASL layout (DESIGN.md §3).

- :mod:`measurements.euroc.dataset`: the record streams (IMU, GPS, barometer, ground truth, ideal VO, camera times):
  writers for the simulator's export, :func:`~measurements.euroc.dataset.read_dataset` for everyone.
- :mod:`measurements.euroc.calibration`: the rig from the ``sensor.yaml`` files (stereo calibration, rectification of a
  raw pair, Kalibr IMU noise, the GPS lever arm).
- :mod:`measurements.euroc.frames`: the stereo images as ``StereoFrame`` records (OpenCV, imported only there).
- :mod:`measurements.euroc.rosbag`: the same streams as a ROS 1 or ROS 2 bag (the ``rosbags`` library).

It imports ``measurements``, numpy, PyYAML and OpenCV, never ``sim_world``, ``estimator``, ``evaluation``
or ``scenarios`` (tests/test_import_boundaries.py), so that the estimator and the evaluation can read a
dataset without the simulator.
"""
