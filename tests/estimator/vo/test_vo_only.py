"""vo_only: chaining relative poses into a trajectory, and the gyro-only prior."""

import numpy as np
import pytest

from estimator.vo import LongRangeStereoVO, VoConfig, gyro_prior, run_vo_only
from estimator.vo.synthetic import SyntheticSequence, default_calibration
from measurements import ImuSample, so3


def test_chained_trajectory_drift_low_altitude(low_sequence: SyntheticSequence) -> None:
    seq = low_sequence
    traj = run_vo_only(seq.frames, LongRangeStereoVO(VoConfig(relative_to="previous_frame")), seq.T_wc[0])
    assert traj.valid.all() and traj.T_wc.shape == (len(seq.frames), 4, 4)
    np.testing.assert_array_equal(traj.T_wc[0], seq.T_wc[0])
    dist = np.sum(np.linalg.norm(np.diff(seq.T_wc[:, :3, 3], axis=0), axis=1))
    assert np.linalg.norm(traj.T_wc[-1, :3, 3] - seq.T_wc[-1, :3, 3]) < 0.01 * dist
    T_bc = default_calibration().T_bc
    np.testing.assert_allclose(traj.body_poses(T_bc)[0] @ T_bc, seq.T_wc[0], atol=1e-12)


def test_a_keyframe_odometry_is_refused_with_a_clear_error(low_sequence: SyntheticSequence) -> None:
    with pytest.raises(ValueError, match="relative_to: previous_frame"):
        run_vo_only(low_sequence.frames[:12], LongRangeStereoVO(VoConfig(relative_to="keyframe")), low_sequence.T_wc[0])


def test_gyro_prior_integrates_constant_rate_into_camera_frame() -> None:
    T_bc = default_calibration().T_bc
    w_b = np.array([0.1, -0.2, 0.3])
    imu = [ImuSample(t_s=0.005 * k, gyro_b_rad_s=w_b, accel_b_m_s2=np.zeros(3)) for k in range(41)]
    p = gyro_prior(imu, 0.05, 0.15, T_bc, gyroscope_noise_density=1e-3, gyro_bias_sigma_rad_s=1e-3)
    R_bc = T_bc[:3, :3]
    np.testing.assert_allclose(p.R_c0c1, R_bc.T @ so3.exp(w_b * 0.1) @ R_bc, atol=1e-12)
    assert p.cov[0, 0] >= 1e6 and np.isclose(p.cov[3, 3], 1e-6 * 0.1 + 1e-8)
    with pytest.raises(ValueError, match="t1_s"):
        gyro_prior(imu, 0.2, 0.1, T_bc, 1e-3, 1e-3)
