"""LongRangeStereoVO on synthetic image sequences: accuracy, long-range vs static baseline, loss, input errors.

Measured on these sequences (no prior), translation error as % of the per-frame translation: low altitude
0.7 % (long-range config) / 0.6 % (static), rotation ~0.006 deg; high altitude 2.5 % (long-range) against
5.1 % (static baseline only). NEES 0.4-0.8: conservative on these clean images (variance factor >= 1).
"""

import dataclasses
import itertools

import numpy as np
import pytest

from estimator.vo import LongRangeStereoVO, VoConfig
from estimator.vo.bench import prior_leak
from estimator.vo.odometry import redrawn
from estimator.vo.synthetic import SyntheticSequence, make_sequence, noisy_prior
from measurements import so3
from measurements.config import ConfigError, load

# the long_range_* keys: stereo mode's model in long-range frames too, and the matcher's own model (the default's)
STEREO_MODEL_IN_LONG_RANGE = {
    "long_range_right_row_noise": None,
    "long_range_stereo_sigma_d_px": None,
    "long_range_subpixel": None,
}
LONG_RANGE_MODEL = {  # everywhere in long-range mode: no minimum height, no depth-per-height test
    "long_range_right_row_noise": "disparity",
    "long_range_stereo_sigma_d_px": 0.08,
    "long_range_subpixel": "bspline",
    "long_range_min_height_m": 0.0,
    "long_range_max_depth_per_height": 0.0,
}


def _run(seq: SyntheticSequence, config: VoConfig, with_prior: bool = False, frames=None, height_m=None):
    vo = LongRangeStereoVO(config)
    rng = np.random.default_rng(5)
    frames = frames if frames is not None else seq.frames
    outs, t_err, r_err, dist, nees = [], [], [], [], []
    index = {f.t_s: k for k, f in enumerate(frames)}
    for k, frame in enumerate(frames):
        prior, a = None, vo.anchor_t_s
        if with_prior and a is not None:
            T_ak = np.linalg.inv(seq.T_wc[index[a]]) @ seq.T_wc[k]
            prior = dataclasses.replace(noisy_prior(T_ak, a, frame.t_s, 0.05, 0.002, rng), height_m=height_m)
        out = vo.process(frame, prior)
        outs.append(out)
        if out is None:
            continue
        T = np.linalg.inv(seq.T_wc[index[out.t_from_s]]) @ seq.T_wc[k]
        e = np.concatenate([out.p_c0c1_m - T[:3, 3], so3.log(T[:3, :3].T @ out.R_c0c1)])
        t_err.append(np.linalg.norm(e[:3]))
        r_err.append(np.linalg.norm(e[3:]))
        dist.append(np.linalg.norm(T[:3, 3]))
        nees.append(e @ np.linalg.solve(out.cov, e))
    stats = {
        "rel_trans": float(np.sum(t_err) / np.sum(dist)),
        "rot_deg": float(np.rad2deg(np.mean(r_err))),
        "nees": float(np.mean(nees)),
    }
    return vo, outs, stats


def test_low_altitude_stereo_mode_accuracy(low_sequence: SyntheticSequence) -> None:
    vo, outs, s = _run(low_sequence, VoConfig(relative_to="previous_frame"))
    assert outs[0] is None and all(o is not None for o in outs[1:])
    assert {o.mode for o in outs[1:]} == {"stereo"}
    assert s["rel_trans"] < 0.02 and s["rot_deg"] < 0.05
    assert 0.5 < s["nees"] < 15.0  # chi-square(6) mean is 6; conservative here: clean images, variance factor >= 1
    assert vo.tracking_losses == 0
    assert set(outs[-1].counts) == {"features", "matches", "inliers", "map_points", "keyframes"}


def test_high_altitude_long_range_accuracy_and_beats_static(high_sequence: SyntheticSequence) -> None:
    _, outs, lr = _run(high_sequence, VoConfig(relative_to="previous_frame"))
    _, _, st = _run(high_sequence, VoConfig(long_range=False, relative_to="previous_frame"))
    assert {o.mode for o in outs[1:]} == {"long_range"}
    assert outs[-1].counts["map_points"] > 50  # candidates converged or were triangulated into the map
    assert lr["rel_trans"] < 0.05 and lr["rot_deg"] < 0.05
    assert 0.5 < lr["nees"] < 15.0
    assert lr["rel_trans"] < 0.7 * st["rel_trans"]


def test_prior_is_used(high_sequence: SyntheticSequence) -> None:
    _, outs, s = _run(
        high_sequence,
        VoConfig(relative_to="previous_frame", prior_in_estimate=False),
        with_prior=True,
        frames=high_sequence.frames[:20],
    )
    assert all(o is not None for o in outs[1:])
    assert s["rel_trans"] < 0.08


def test_tracking_loss_on_black_frames_is_counted_and_recovered(low_sequence: SyntheticSequence) -> None:
    frames = list(low_sequence.frames[:22])
    for k in (10, 11, 12):
        f = frames[k]
        frames[k] = dataclasses.replace(f, left=np.zeros_like(f.left), right=np.zeros_like(f.right))
    vo, outs, s = _run(low_sequence, VoConfig(relative_to="previous_frame"), frames=frames)
    assert all(outs[k] is None for k in (10, 11, 12, 13))  # 13: its previous frame was black
    assert all(outs[k] is not None for k in range(14, 22))
    assert outs[15].t_from_s == frames[14].t_s  # relative to the previous frame again
    assert vo.tracking_losses == 1
    assert s["rel_trans"] < 0.03


def test_deterministic(low_sequence: SyntheticSequence) -> None:
    a = _run(low_sequence, VoConfig(), frames=low_sequence.frames[:8])[1]
    b = _run(low_sequence, VoConfig(), frames=low_sequence.frames[:8])[1]
    assert [x is None for x in a] == [y is None for y in b] and any(x is not None for x in a)
    for x, y in zip(a, b, strict=True):
        if x is not None:
            assert x.p_c0c1_m.tobytes() == y.p_c0c1_m.tobytes() and x.cov.tobytes() == y.cov.tobytes()


def test_redraw_changes_the_priors_last_bits_only(high_sequence: SyntheticSequence) -> None:
    """vo.redraw k: each prior's translation times 1 + k 2^-48, a last-bit change (0: the prior as given)."""
    T = np.eye(4)
    T[:3, 3] = (0.3, -0.1, 1.2)
    prior = noisy_prior(T, 0.0, 0.1, 0.05, 0.002, np.random.default_rng(1))
    for k in (1, 3, 1023):
        p = redrawn(prior, k).p_c0c1_m
        assert not np.array_equal(p, prior.p_c0c1_m)
        np.testing.assert_allclose(p, prior.p_c0c1_m, rtol=1024 * 2.0**-48, atol=0.0)
    assert redrawn(prior, 2).R_c0c1 is prior.R_c0c1 and redrawn(prior, 2).cov is prior.cov
    frames = high_sequence.frames[:12]
    base = _run(high_sequence, VoConfig(relative_to="previous_frame"), with_prior=True, frames=frames)[1]
    again = _run(high_sequence, VoConfig(relative_to="previous_frame", redraw=0), with_prior=True, frames=frames)[1]
    other = _run(high_sequence, VoConfig(relative_to="previous_frame", redraw=1), with_prior=True, frames=frames)[1]
    pairs = [(x, y, z) for x, y, z in zip(base, again, other, strict=True) if x is not None]
    assert pairs and all(x.p_c0c1_m.tobytes() == y.p_c0c1_m.tobytes() for x, y, _ in pairs)  # 0 is off
    assert any(x.p_c0c1_m.tobytes() != z.p_c0c1_m.tobytes() for x, _, z in pairs)  # 1 reaches the answer
    with pytest.raises(ConfigError, match="redraw"):
        load(VoConfig, {"redraw": -1})


def test_bad_frames_raise_clear_errors(low_sequence: SyntheticSequence) -> None:
    f = low_sequence.frames[0]
    vo = LongRangeStereoVO()
    with pytest.raises(ValueError, match=r"StereoFrame\.left"):
        vo.process(dataclasses.replace(f, left=f.left.astype(np.float32)), None)
    with pytest.raises(ValueError, match=r"StereoFrame\.right: shape"):
        vo.process(dataclasses.replace(f, right=f.right[:100]), None)


def test_config_loads_and_rejects_bad_keys() -> None:
    cfg = load(VoConfig, {"long_range": False, "sigma_px": 0.7, "window_keyframes": 4}, "vo")
    assert cfg == VoConfig(long_range=False, sigma_px=0.7, window_keyframes=4)
    with pytest.raises(ConfigError, match=r"vo\.sigma_pix: unknown key"):
        load(VoConfig, {"sigma_pix": 1.0}, "vo")
    with pytest.raises(ConfigError, match=r"vo\.reprojection_weight"):
        load(VoConfig, {"reprojection_weight": 1.5}, "vo")


def test_fast_rotation_is_tracked_with_the_imu_prior() -> None:
    """Sec. 3.5: random 5 deg yaw jumps every frame (~30 px image motion, no constant velocity). The
    prior-guided search tracks every frame; without a prior most frames are lost."""
    seq = make_sequence(10.0, 20, seed=6, yaw_jitter_deg=5.0)
    _, with_prior, s = _run(seq, VoConfig(relative_to="previous_frame", prior_in_estimate=False), with_prior=True)
    _, without, _ = _run(seq, VoConfig(relative_to="previous_frame"))
    assert all(o is not None for o in with_prior[1:])
    assert s["rel_trans"] < 0.03 and s["rot_deg"] < 0.05
    assert sum(o is None for o in without[1:]) > len(without) // 2


def test_long_range_keyframes_follow_the_parallax_threshold(high_sequence: SyntheticSequence) -> None:
    """Sec. 3.1 keyframe policy in long-range mode: halving the parallax threshold inserts more keyframes over
    the same flight, and accuracy holds."""
    dense, outs, s = _run(high_sequence, VoConfig(relative_to="previous_frame", long_range_keyframe_parallax=0.015))
    sparse, _, _ = _run(high_sequence, VoConfig(relative_to="previous_frame", long_range_keyframe_parallax=0.03))
    assert {o.mode for o in outs[1:]} == {"long_range"}
    assert dense.map.keyframes[-1].kf_id >= 1.4 * sparse.map.keyframes[-1].kf_id
    assert s["rel_trans"] < 0.05 and 0.5 < s["nees"] < 15.0


def test_biased_prior_does_not_leak_into_the_vision_only_answer() -> None:
    """Sec. 3.5 / issue 11: a prior 1 % too long along track (1 cm sigma, a GPS-aided EKF's) at 130 m. Vision
    only, the VO's translation moves by under 5 % of the prior's error; the Eq. 8 blend (w = 0.9, the
    default) takes on most of it (measured 76 % over 60 frames: ``python -m estimator.vo.bench
    --prior-leak``) while reporting the same vision-only sigma."""
    vision = prior_leak(130.0, 20, VoConfig(prior_in_estimate=False))
    blend = prior_leak(130.0, 20, VoConfig(prior_in_estimate=True, reprojection_weight=0.9))
    assert abs(vision["leak"]) < 0.05
    assert blend["leak"] > 0.4
    assert blend["sigma_along_m"] < 1.2 * vision["sigma_along_m"]


def test_keyframe_measurements_chain_from_keyframe_to_keyframe(high_sequence: SyntheticSequence) -> None:
    """relative_to: keyframe: one answer per keyframe, each from the previous answer's frame (the anchor), the
    prior taken from the anchor too; the chained answers reach the truth as the frame-to-frame ones do."""
    vo, outs, kf = _run(high_sequence, VoConfig(relative_to="keyframe", prior_in_estimate=False), with_prior=True)
    _, _, fr = _run(high_sequence, VoConfig(relative_to="previous_frame", prior_in_estimate=False), with_prior=True)
    answers = [o for o in outs if o is not None]
    assert 3 <= len(answers) < 0.5 * len(outs)  # fewer measurements than frames
    for prev, o in itertools.pairwise(answers):
        assert o.t_from_s == prev.t_to_s  # consecutive: no frame of the chain is lost
    assert vo.anchor_t_s == answers[-1].t_to_s or outs[-1] is None
    assert kf["rel_trans"] < 0.05 and fr["rel_trans"] < 0.1
    assert 0.3 < kf["nees"] < 30.0


def test_disparity_right_row_is_wired_through_the_vo(high_sequence: SyntheticSequence) -> None:
    """``right_row_noise: disparity`` reaches tracking, triangulation and the BA (other answers than the default's)
    and the long-range VO stays as accurate on the synthetic 150 m sequence."""
    cfg = VoConfig(relative_to="previous_frame")
    _, outs_ind, _ = _run(high_sequence, cfg)
    _, outs, s = _run(high_sequence, dataclasses.replace(cfg, right_row_noise="disparity", stereo_sigma_d_px=0.08))
    assert any(a.p_c0c1_m.tobytes() != b.p_c0c1_m.tobytes() for a, b in zip(outs[1:], outs_ind[1:], strict=True))
    assert s["rel_trans"] < 0.05 and s["rot_deg"] < 0.05
    assert 0.5 < s["nees"] < 15.0
    with pytest.raises(ConfigError, match="right_row_noise"):
        load(VoConfig, {"right_row_noise": "white"})


def test_long_range_matcher_model_applies_in_long_range_mode_only(
    low_sequence: SyntheticSequence, high_sequence: SyntheticSequence
) -> None:
    """The ``long_range_*`` keys leave the stereo-mode VO (10 m) byte for byte as it was, change the answers where
    it tracks in long-range mode (150 m) and keep them accurate; a bad value is refused with the key named."""
    base = dataclasses.replace(VoConfig(relative_to="previous_frame"), **STEREO_MODEL_IN_LONG_RANGE)
    lr = dataclasses.replace(base, **LONG_RANGE_MODEL)
    vo_low, low_base, _ = _run(low_sequence, base)
    _, low_lr, _ = _run(low_sequence, lr)
    assert vo_low.mode == "stereo"
    for a, b in zip(low_base, low_lr, strict=True):
        assert (a is None and b is None) or (a.p_c0c1_m.tobytes(), a.cov.tobytes()) == (
            b.p_c0c1_m.tobytes(),
            b.cov.tobytes(),
        )
    vo_high, high_base, _ = _run(high_sequence, base)
    _, high_lr, s = _run(high_sequence, lr)
    assert vo_high.mode == "long_range"
    assert any(a.p_c0c1_m.tobytes() != b.p_c0c1_m.tobytes() for a, b in zip(high_lr[1:], high_base[1:], strict=True))
    assert s["rel_trans"] < 0.05 and s["rot_deg"] < 0.05
    assert 0.5 < s["nees"] < 15.0
    for key, bad in (("long_range_subpixel", "cubic"), ("long_range_right_row_noise", "white")):
        with pytest.raises(ConfigError, match=key):
            load(VoConfig, {key: bad})
    with pytest.raises(ConfigError, match="long_range_stereo_sigma_d_px"):
        load(VoConfig, {"long_range_stereo_sigma_d_px": 0.0})


def test_long_range_matcher_model_waits_for_the_minimum_height(high_sequence: SyntheticSequence) -> None:
    """With ``long_range_min_height_m``, a long-range frame uses the ``long_range_*`` model only where the prior's
    height reaches the minimum: below it (or with no prior) the VO gives the answers of stereo mode's model, byte
    for byte; above it those of the model without a minimum. A negative minimum is refused with the key named."""
    base = dataclasses.replace(VoConfig(relative_to="previous_frame"), **STEREO_MODEL_IN_LONG_RANGE)
    lr = dataclasses.replace(base, **LONG_RANGE_MODEL)
    gated = dataclasses.replace(lr, long_range_min_height_m=22.0)

    def answers(config: VoConfig, with_prior: bool, height_m: float | None) -> list[bytes]:
        vo, outs, _ = _run(high_sequence, config, with_prior=with_prior, height_m=height_m)
        assert vo.mode == "long_range"
        return [b"" if o is None else o.p_c0c1_m.tobytes() + o.cov.tobytes() for o in outs]

    assert answers(gated, True, 21.9) == answers(base, True, 21.9)
    assert answers(gated, False, None) == answers(base, False, None)  # no prior: no height, below
    above = answers(gated, True, 150.0)
    assert above == answers(lr, True, 150.0)
    assert above != answers(base, True, 150.0)
    with pytest.raises(ConfigError, match="long_range_min_height_m"):
        load(VoConfig, {"long_range_min_height_m": -1.0})


def test_long_range_matcher_model_waits_for_terrain_to_fill_the_view(high_sequence: SyntheticSequence) -> None:
    """With ``long_range_max_depth_per_height``, a long-range frame uses the ``long_range_*`` model only where its
    depth quantile is at most that many times the prior's height: the 150 m sequence's terrain (depths of about one
    to two heights) passes a ratio of 100 (the answers of the model without it) and fails one of 0.1 (stereo
    mode's model, byte for byte). The default: 5, at any height; a negative ratio is refused with the key named."""
    base = dataclasses.replace(VoConfig(relative_to="previous_frame"), **STEREO_MODEL_IN_LONG_RANGE)
    lr = dataclasses.replace(base, **LONG_RANGE_MODEL)
    default = VoConfig()
    assert (default.long_range_min_height_m, default.long_range_max_depth_per_height) == (0.0, 5.0)
    assert default.long_range_subpixel == "bspline"

    def answers(config: VoConfig, height_m: float) -> list[bytes]:
        vo, outs, _ = _run(high_sequence, config, with_prior=True, height_m=height_m)
        assert vo.mode == "long_range"
        return [b"" if o is None else o.p_c0c1_m.tobytes() + o.cov.tobytes() for o in outs]

    terrain = answers(dataclasses.replace(lr, long_range_max_depth_per_height=100.0), 150.0)
    assert terrain == answers(lr, 150.0)
    assert terrain != answers(base, 150.0)
    skyline = answers(dataclasses.replace(lr, long_range_max_depth_per_height=0.1), 150.0)
    assert skyline == answers(base, 150.0)
    with pytest.raises(ConfigError, match="long_range_max_depth_per_height"):
        load(VoConfig, {"long_range_max_depth_per_height": -1.0})


def test_disparity_sigma_growth_is_wired_through_the_vo(low_sequence: SyntheticSequence) -> None:
    """``stereo_sigma_d_per_px`` reaches the stereo-mode VO at 10 m (disparities of 10-20 px: other answers than
    without it), keeps it accurate, and a negative value is refused with the key named."""
    cfg = VoConfig(relative_to="previous_frame", right_row_noise="disparity", stereo_sigma_d_px=0.08)
    _, outs_flat, _ = _run(low_sequence, cfg)
    _, outs, s = _run(low_sequence, dataclasses.replace(cfg, stereo_sigma_d_per_px=0.013))
    assert any(a.p_c0c1_m.tobytes() != b.p_c0c1_m.tobytes() for a, b in zip(outs[1:], outs_flat[1:], strict=True))
    assert s["rel_trans"] < 0.02 and s["rot_deg"] < 0.05
    assert 0.3 < s["nees"] < 15.0
    with pytest.raises(ConfigError, match="stereo_sigma_d_per_px"):
        load(VoConfig, {"stereo_sigma_d_per_px": -0.01})


def test_depth_quantile_keeps_a_skyline_over_near_ground_in_stereo_mode(
    low_sequence: SyntheticSequence, high_sequence: SyntheticSequence
) -> None:
    """A frame whose upper two thirds see far ground (150 m: disparities under 0.7 px) and whose lower third sees
    ground 10 m away (10-20 px), as a low camera with the horizon in view does: the median depth says long range
    (the paper's rule, the default), the 25 % depth quantile says stereo, where the near third is triangulated
    directly. Rows are stitched whole, so each row's stereo geometry is its own scene's."""
    near, far = low_sequence.frames[0], high_sequence.frames[0]
    cut = 2 * far.left.shape[0] // 3
    frame = dataclasses.replace(
        far,
        left=np.vstack([far.left[:cut], near.left[cut:]]),
        right=np.vstack([far.right[:cut], near.right[cut:]]),
    )
    modes = {}
    for q in (0.5, 0.25):
        vo = LongRangeStereoVO(VoConfig(long_range_depth_quantile=q))
        vo.process(frame, None)
        modes[q] = vo.mode
        n_direct = int(vo.map.is_map[vo.map.alive].sum())
        assert (n_direct > 0) == (q == 0.25), (q, n_direct)  # static-stereo points only in stereo mode
    assert modes == {0.5: "long_range", 0.25: "stereo"}
    with pytest.raises(ConfigError, match="long_range_depth_quantile"):
        load(VoConfig, {"long_range_depth_quantile": 0.6})
