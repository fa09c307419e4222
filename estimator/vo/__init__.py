"""Long-range stereo visual odometry (paper Sec. 3): ``LongRangeStereoVO(VoConfig())`` implements
``estimator.odometry.FrameOdometry``; ``run_vo_only`` chains its output into a trajectory."""

from estimator.vo.config import VoConfig
from estimator.vo.odometry import LongRangeStereoVO

__all__ = ["LongRangeStereoVO", "VoConfig"]
