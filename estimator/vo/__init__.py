"""Long-range stereo visual odometry of Song, Nuske, Scherer (Sensors 2017), Sec. 3.

    vo = LongRangeStereoVO(VoConfig())                 # VoConfig(long_range=False): static baseline only
    rel = vo.process(frame, prior)                     # StereoFrame, RelativePose | None -> RelativePose | None
    traj = run_vo_only(frames, LongRangeStereoVO(), T_wc0, priors)   # the vo_only variant (priors: gyro_prior)

``LongRangeStereoVO`` implements ``estimator.odometry.FrameOdometry``. ``python -m estimator.vo.bench [DIR]``
times it (frames/s, per-stage breakdown); ``--drift`` measures VO-only drift on synthetic sequences.
"""

from estimator.vo.config import VoConfig
from estimator.vo.odometry import LongRangeStereoVO
from estimator.vo.vo_only import VoTrajectory, gyro_prior, run_vo_only

__all__ = ["LongRangeStereoVO", "VoConfig", "VoTrajectory", "gyro_prior", "run_vo_only"]
