"""Long-range stereo visual odometry (paper Sec. 3): ``LongRangeStereoVO(VoConfig())`` implements
``estimator.odometry.FrameOdometry``; ``run_vo_only`` chains its output into a trajectory."""

from estimator.vo.config import VoConfig
from estimator.vo.odometry import LongRangeStereoVO
from estimator.vo.vo_only import VoTrajectory, gyro_prior, run_vo_only

__all__ = ["LongRangeStereoVO", "VoConfig", "VoTrajectory", "gyro_prior", "run_vo_only"]
