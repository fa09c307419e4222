"""The interface between the EKF pipeline and a visual odometry (the VO itself lives in ``estimator.vo``)."""

from __future__ import annotations

from typing import Protocol

from measurements import RelativePose, StereoFrame


class FrameOdometry(Protocol):
    """An odometry fed with the EKF's IMU-integral prior, measuring relative to an anchor frame.

    ``anchor_t_s`` is the time of the frame that the next measurement will be relative to (None before
    the first frame): the previous frame for a frame-to-frame odometry, the last keyframe for a keyframe
    one. ``process`` gets each stereo frame and the prior relative pose from ``anchor_t_s`` to this frame's
    time (camera frame, with covariance; None for the first frame or when the EKF has none) and returns the
    measured relative pose from the anchor, or None (no measurement at this frame: not a keyframe, or
    tracking lost). The EKF keeps its clone at the anchor (``estimator.pipeline``).
    """

    @property
    def anchor_t_s(self) -> float | None: ...

    def process(self, frame: StereoFrame, prior: RelativePose | None) -> RelativePose | None: ...
