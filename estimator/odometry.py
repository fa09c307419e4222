"""The interface between the EKF pipeline and a visual odometry (the VO itself lives in ``estimator.vo``)."""

from __future__ import annotations

from typing import Protocol

from measurements import RelativePose, StereoFrame


class FrameOdometry(Protocol):
    """A frame-to-frame odometry fed with the EKF's IMU-integral prior.

    ``process`` gets each stereo frame and the prior relative pose from the previous frame time to this
    frame's time (camera frame, with covariance; None for the first frame or when the EKF has none) and
    returns the measured relative pose over the same interval, or None on tracking loss.
    """

    def process(self, frame: StereoFrame, prior: RelativePose | None) -> RelativePose | None: ...
