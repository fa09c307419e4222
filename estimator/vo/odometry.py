"""LongRangeStereoVO: the long-range stereo VO of the paper (Sec. 3, Fig. 1) as a ``FrameOdometry``.

Per frame: guided KLT of every landmark from its IMU-predicted position (Sec. 3.5), stereo matching
along rows, motion-only LM with the IMU-integral constraint (Eq. 8-14), the inverse-depth filter for
candidates (Sec. 3.3), and on keyframes multi-view triangulation (Sec. 3.2), local BA (Sec. 3.4) and new
features, triangulated by the static baseline in stereo mode or queued as candidates in long-range mode
(Sec. 3.1). Returns the relative pose from its anchor: the previous frame at every frame
(``relative_to: previous_frame``, the default, the paper's Sec. 4.3) or the previous keyframe at each new
keyframe (``keyframe``, issue 11 Sec. 2); None at the frames in between, and on tracking loss (then it
re-initialises, takes the frame as its new anchor and counts the event in ``tracking_losses``).
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace

import numpy as np

from estimator.vo import inverse_depth
from estimator.vo.camera import StereoCamera, disparity_var
from estimator.vo.config import VoConfig
from estimator.vo.features import detect_grid, track_klt
from estimator.vo.local_ba import refine_points
from estimator.vo.local_map import Keyframe, LocalMap
from estimator.vo.pose_tracking import TrackingParams, track_pose
from estimator.vo.relative import inv_T, make_T, prior_in_tracking_chart, relative_cov
from estimator.vo.stereo_matching import match_rows
from estimator.vo.triangulation import triangulate_keyframe_pair
from measurements import RelativePose, StereoFrame

MODES = ("stereo", "long_range")  # Sec. 3.1: static-stereo points, or long-range (monocular-like) tracking

STAGES = ("detection", "stereo_matching", "tracking", "optimisation", "mapping")


class LongRangeStereoVO:
    """Implements ``estimator.odometry.FrameOdometry``: ``process(frame, prior) -> RelativePose | None``, with
    ``prior`` and the answer relative to ``anchor_t_s``.

    Output ``counts``: ``features`` tracked plus newly detected in this frame, ``matches`` inliers with a
    right-image match, ``inliers`` of the pose optimisation, ``map_points`` converged/triangulated landmarks
    (candidates excluded), ``keyframes`` in the window. ``tracking_losses`` counts loss events,
    ``timings_s`` accumulates the wall time of each stage in ``STAGES``.
    """

    def __init__(self, config: VoConfig | None = None) -> None:
        self.config = config if config is not None else VoConfig()
        c = self.config
        self.map = LocalMap(c.max_landmarks, c.window_keyframes)
        self.tracking_losses = 0
        self.frames = 0
        self.mode = "stereo"
        self.timings_s: dict[str, float] = defaultdict(float)
        # per mode (Sec. 3.1): the u_r row's noise (``camera.pixel_noise_cov``: the matcher's disparity sigma, or
        # None, independent rows), the tracking parameters and the sub-pixel refinement (``VoConfig.long_range_*``)
        self._sigma_d_per_px = c.stereo_sigma_d_per_px
        self._sigma_d_rows = {mode: _row_sigma(c, mode) for mode in MODES}
        self._subpixel = {mode: _in_mode(mode, c.long_range_subpixel) or c.subpixel for mode in MODES}
        shared = (c.sigma_px, c.huber_k, c.reprojection_weight, c.lm_iterations, c.min_variance_factor)
        self._params = {
            mode: TrackingParams(*shared, c.prior_in_estimate, self._sigma_d_rows[mode], self._sigma_d_per_px)
            for mode in MODES
        }
        self._lost = False
        self._prev_left: np.ndarray | None = None
        self._T_mc = np.eye(4)
        self._T_rel_last = np.eye(4)
        self._anchor: tuple[float, np.ndarray, np.ndarray | None] = (0.0, np.eye(4), None)  # t_s, T_mc, cov_X
        self._next_kf_id = 0
        self._frames_since_kf = 0
        self._kf_landmarks = 0
        self._kf_p_m = np.zeros(3)
        self._stereo_model = False
        self._depth_q_m = np.inf  # the last frame's depth quantile (Sec. 3.1's mode switch)

    # ------------------------------------------------------------------ public
    @property
    def depth_quantile_m(self) -> float:
        """The depth quantile (``long_range_depth_quantile``) of the last frame's map points, the one Sec. 3.1's
        mode switch took; inf before the first."""
        return self._depth_q_m

    @property
    def anchor_t_s(self) -> float | None:
        """Time of the frame the next answer (and its prior) is relative to; None before the first frame."""
        return None if self._prev_left is None else self._anchor[0]

    def process(self, frame: StereoFrame, prior: RelativePose | None) -> RelativePose | None:
        """Relative pose of the left camera from ``anchor_t_s`` to ``frame`` (None: no measurement here)."""
        _validate(frame)
        if prior is not None and abs(prior.t_from_s - self._anchor[0]) > 1e-6:
            raise ValueError(f"prior.t_from_s {prior.t_from_s!r}: a prior starts at anchor_t_s {self._anchor[0]!r}")
        if prior is not None and self.config.redraw:
            prior = redrawn(prior, self.config.redraw)
        self.frames += 1
        self._stereo_model = _keeps_stereo_model(prior, self.config, self._depth_q_m)
        cam = StereoCamera.from_calibration(frame.calib)
        tracked, out = (False, None) if self._prev_left is None else self._track(frame, cam, prior)
        if not tracked:
            if self._prev_left is not None and not self._lost:
                self.tracking_losses += 1
            self._lost = self._prev_left is not None
            self._initialise(frame, cam)
        else:
            self._lost = False
        self._prev_left = frame.left
        return out

    # ------------------------------------------------------------------ internals
    @contextmanager
    def _timer(self, stage: str) -> Iterator[None]:
        t0 = time.perf_counter()
        yield
        self.timings_s[stage] += time.perf_counter() - t0

    def _initialise(self, frame: StereoFrame, cam: StereoCamera) -> None:
        self.map.clear()
        self._T_mc = np.eye(4)
        self._anchor = (frame.t_s, np.eye(4), None)
        empty = np.zeros(0, dtype=int)
        no_obs = (empty, np.zeros((0, 3)), np.zeros(0, dtype=bool))
        self._insert_keyframe(frame, cam, np.eye(4), np.zeros((6, 6)), *no_obs, initial=True)

    def _track(
        self, frame: StereoFrame, cam: StereoCamera, prior: RelativePose | None
    ) -> tuple[bool, RelativePose | None]:
        """(tracked, measurement): False on tracking loss; the measurement is None between keyframes."""
        lost = (False, None)
        c, m = self.config, self.map
        slots = m.slots
        if len(slots) < c.min_inliers:
            return lost
        t_anchor, T_mc_anchor, cov_X_anchor = self._anchor
        pose_prior = (
            prior_in_tracking_chart(prior, inv_T(T_mc_anchor), c.prior_floor_sigma_m, c.prior_floor_sigma_rad)
            if prior is not None
            else None
        )
        T_c1m_pred = (
            make_T(pose_prior.R_cm, pose_prior.t_cm)
            if pose_prior is not None
            else inv_T(self._T_rel_last) @ inv_T(self._T_mc)  # constant velocity from the previous frame
        )
        R0, t0 = T_c1m_pred[:3, :3], T_c1m_pred[:3, 3]
        idx, obs, has_right, disparity = self._match_landmarks(frame, cam, slots, R0, t0)
        if len(idx) < c.min_inliers:
            return lost
        with self._timer("optimisation"):
            res = track_pose(
                cam, m.P_m[idx], obs, has_right, R0, t0, self._params[self._model], m.cov_m[idx], pose_prior,
                c.long_range,
            )  # fmt: skip
        n_inliers = int(res.inliers.sum())
        if n_inliers < c.min_inliers or not np.all(np.isfinite(res.cov)):
            return lost
        T_mc = inv_T(make_T(res.R_cm, res.t_cm))
        keep = idx[res.inliers]
        m.remove(np.setdiff1d(slots, keep))
        m.uv[keep] = obs[res.inliers, :2]
        obs, has_right, disparity = obs[res.inliers], has_right[res.inliers], disparity[res.inliers]
        with self._timer("mapping"):
            if c.long_range:
                self._filter_candidates(cam, keep, T_mc, obs, disparity)
        depth = (m.P_m[keep] @ res.R_cm.T + res.t_cm)[:, 2]
        depth = depth[m.is_map[keep]] if m.is_map[keep].any() else depth
        median_depth = float(np.median(depth))
        depth_q_m = _depth_quantile(depth, c.long_range_depth_quantile)
        self._set_mode(depth_q_m / cam.baseline_m, depth_q_m)
        self._frames_since_kf += 1
        n_new = 0
        keyframe = self._need_keyframe(len(keep), T_mc, median_depth)
        if keyframe:
            n_new = self._insert_keyframe(frame, cam, T_mc, res.cov, keep, obs, has_right)
        self._T_rel_last, self._T_mc = inv_T(self._T_mc) @ T_mc, T_mc
        if not keyframe and c.relative_to == "keyframe":
            return True, None
        T_ac = inv_T(T_mc_anchor) @ T_mc
        cov = relative_cov(T_ac, res.cov, cov_X_anchor)
        self._anchor = (frame.t_s, T_mc, res.cov)
        counts = {
            "features": int(len(idx) + n_new),
            "matches": int(has_right.sum()),
            "inliers": n_inliers,
            "map_points": int(m.is_map[m.alive].sum()),
            "keyframes": len(m.keyframes),
        }
        return True, RelativePose(
            t_from_s=t_anchor, t_to_s=frame.t_s, R_c0c1=T_ac[:3, :3], p_c0c1_m=T_ac[:3, 3], cov=cov,
            t_arrival_s=frame.t_arrival_s, mode=self.mode, counts=counts,
        )  # fmt: skip

    def _match_landmarks(
        self, frame: StereoFrame, cam: StereoCamera, slots: np.ndarray, R0: np.ndarray, t0: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Frame-to-map matching guided by the predicted pose (Sec. 3.5), then stereo matching along rows.

        Each landmark is tracked by KLT from its last pixel, starting at its projection from the predicted
        pose (R0, t0) and kept within ``search_radius_px`` of it; its right match is searched around the
        predicted disparity (widened by the candidate's inverse-depth sigma). Returns the tracked slots,
        (u_l, v_l, u_r) observations, whether u_r was found, and the disparity (NaN where not).
        """
        c, m = self.config, self.map
        with self._timer("tracking"):
            P_c = m.P_m[slots] @ R0.T + t0
            front = P_c[:, 2] > 0.5
            P_c[~front] = [0.0, 0.0, 1.0]
            proj = cam.project(P_c)
            uv_pred = np.where(front[:, None], proj[:, :2], m.uv[slots])
            uv, ok = track_klt(
                self._prev_left, frame.left, m.uv[slots], uv_pred, c.klt_window_px, c.klt_levels, c.search_radius_px
            )
            ok &= front
        idx, uv = slots[ok], uv[ok]
        with self._timer("stereo_matching"):
            fb = cam.fx_px * cam.baseline_m
            margin = c.stereo_search_margin_px + np.where(m.is_map[idx], 0.0, 3.0 * fb * np.sqrt(m.var_rho[idx]))
            d_pred = proj[ok, 0] - proj[ok, 2]
            d_lo = np.clip(d_pred - margin, -2.0, c.max_disparity_px)
            d_hi = np.clip(d_pred + margin, 0.0, c.max_disparity_px)
            disparity = match_rows(
                frame.left, frame.right, uv, d_lo, d_hi, c.stereo_patch_radius_px, c.min_zncc, c.min_texture_grey,
                self._subpixel[self._model],
            )  # fmt: skip
        has_right = np.isfinite(disparity)
        return idx, np.column_stack([uv, uv[:, 0] - np.nan_to_num(disparity)]), has_right, disparity

    @property
    def _model(self) -> str:
        """The mode whose matcher model (``VoConfig.long_range_*``) this frame uses: stereo mode's in a long-range
        frame below ``long_range_min_height_m`` or beyond ``long_range_max_depth_per_height``."""
        return "stereo" if self._stereo_model else self.mode

    def _set_mode(self, depth_baseline_ratio: float, depth_q_m: float) -> None:
        """Sec. 3.1: long-range (monocular-like) mode when the depth-to-baseline ratio is large; ``depth_q_m`` the
        depth quantile it is taken from (``_keeps_stereo_model``)."""
        far = self.config.long_range and depth_baseline_ratio > self.config.long_range_depth_ratio
        self.mode = "long_range" if far else "stereo"
        self._depth_q_m = depth_q_m

    def _need_keyframe(self, n_tracked: int, T_mc: np.ndarray, median_depth_m: float) -> bool:
        c = self.config
        if n_tracked < c.keyframe_track_ratio * self._kf_landmarks or self._frames_since_kf >= c.max_keyframe_interval:
            return True
        if self.mode == "stereo":
            return self._frames_since_kf >= c.stereo_keyframe_interval
        parallax = np.linalg.norm(T_mc[:3, 3] - self._kf_p_m) / max(median_depth_m, 1e-6)
        return parallax >= c.long_range_keyframe_parallax

    def _filter_candidates(
        self, cam: StereoCamera, keep: np.ndarray, T_mc: np.ndarray, obs: np.ndarray, disparity: np.ndarray
    ) -> None:
        """Sec. 3.3, Eq. 4-6 for every tracked candidate; converged candidates join the map."""
        c, m = self.config, self.map
        sel = ~m.is_map[keep]
        s = keep[sel]
        if len(s) == 0:
            return
        T_1k = inv_T(T_mc)[None] @ m.T_mk[s]
        xy_1 = cam.back_project(obs[sel, :2])[:, :2]
        rho, var, _ = inverse_depth.update(
            m.rho[s], m.var_rho[s], m.P0[s], T_1k[:, :3, :3], T_1k[:, :3, 3], xy_1, disparity[sel], self._id_params(cam)
        )
        rho = np.maximum(rho, c.min_rho_per_m)
        var = np.maximum(var, self._anchor_error_var(cam, m.P0[s], T_1k, xy_1))
        self._set_ray_points(cam, s, rho, var)
        m.is_map[s] = np.sqrt(var) < c.converged_rel_sigma * rho

    def _anchor_error_var(self, cam: StereoCamera, P0: np.ndarray, T_1k: np.ndarray, xy_1: np.ndarray) -> np.ndarray:
        """Floor of var(rho): the anchor bearing's own pixel error (sigma_px), common to every Eq. 5
        observation, is not averaged down by the product of Eq. 6 (a deviation that keeps map points honest)."""
        R_10, t_10 = T_1k[:, :3, :3], T_1k[:, :3, 3]
        sig = self.config.sigma_px
        var_x = inverse_depth.pseudo_baseline_observation(xy_1[:, 0], P0, R_10, t_10, 0, cam.fx_px, sig)[1]
        var_y = inverse_depth.pseudo_baseline_observation(xy_1[:, 1], P0, R_10, t_10, 1, cam.fy_px, sig)[1]
        return np.nan_to_num(np.fmin(var_x, var_y), nan=0.0)

    def _id_params(self, cam: StereoCamera) -> inverse_depth.InverseDepthParams:
        c = self.config
        return inverse_depth.InverseDepthParams(cam.fx_px, cam.fy_px, cam.baseline_m, c.sigma_d_px, c.sigma_u1_px)

    def _set_ray_points(self, cam: StereoCamera, s: np.ndarray, rho: np.ndarray, var: np.ndarray) -> None:
        m = self.map
        m.rho[s], m.var_rho[s] = rho, var
        P_k = m.P0[s] / rho[:, None]
        m.P_m[s] = np.einsum("nij,nj->ni", m.T_mk[s, :3, :3], P_k) + m.T_mk[s, :3, 3]
        lateral = (P_k[:, 2] * self.config.sigma_px / cam.fx_px) ** 2
        m.cov_m[s] = inverse_depth.ray_cov(m.P0[s], rho, var, m.T_mk[s, :3, :3], lateral)

    def _insert_keyframe(
        self,
        frame: StereoFrame,
        cam: StereoCamera,
        T_mc: np.ndarray,
        cov_X: np.ndarray,
        keep: np.ndarray,
        obs: np.ndarray,
        has_right: np.ndarray,
        initial: bool = False,
    ) -> int:
        """Triangulate candidates across keyframes, add the keyframe, run the local BA, add new features.

        Returns the number of new landmarks.
        """
        c, m = self.config, self.map
        kf_id = self._next_kf_id
        self._next_kf_id += 1
        with self._timer("mapping"):
            if c.long_range and len(keep):
                self._triangulate_candidates(cam, T_mc, cov_X, keep, obs, has_right)
        with self._timer("detection"):
            new_uv = detect_new_features(frame.left, m.uv[keep], c)
        with self._timer("stereo_matching"):
            d = match_new_features(frame.left, frame.right, new_uv, c, self._subpixel[self._model])
        with self._timer("mapping"):
            new = self._add_landmarks(cam, T_mc, cov_X, kf_id, new_uv, d, initial)
            m.keyframes.append(
                Keyframe(
                    kf_id, T_mc.copy(), cov_X.copy(), np.concatenate([m.uid[keep], m.uid[new]]),
                    np.concatenate([obs, m.anchor_obs[new]]),
                    np.concatenate([has_right, np.ones(len(new), dtype=bool)]),
                )
            )  # fmt: skip
            if c.local_ba and c.ba_iterations > 0 and len(m.keyframes) >= 2:
                self._local_ba(cam)
        self._frames_since_kf = 0
        self._kf_landmarks = len(m.slots)
        self._kf_p_m = T_mc[:3, 3].copy()
        return len(new)

    def _add_landmarks(
        self,
        cam: StereoCamera,
        T_mc: np.ndarray,
        cov_X: np.ndarray,
        kf_id: int,
        uv: np.ndarray,
        d: np.ndarray,
        initial: bool,
    ) -> np.ndarray:
        """New features: static-stereo map points (stereo mode) or inverse-depth candidates (Sec. 3.1, 3.3)."""
        c, m = self.config, self.map
        finite = np.isfinite(d)
        if not c.long_range:
            direct = finite & (d >= c.static_min_disparity_px)
            candidate = np.zeros_like(direct)
        else:
            if initial:
                good = d[finite]
                # depth quantile q is the disparity quantile 1 - q (d = f_x B / z)
                d_q = _depth_quantile(good, 1.0 - c.long_range_depth_quantile) if len(good) else 0.0
                ratio = cam.fx_px / d_q if d_q > 0 else np.inf
                self._set_mode(ratio, ratio * cam.baseline_m)
            direct = finite & (d >= c.stereo_min_disparity_px) & (self.mode == "stereo")
            candidate = finite & ~direct
        rows = np.flatnonzero(direct | candidate)[: m.free_count()]
        s = m.add(len(rows))
        if len(s) == 0:
            return s
        m.T_mk[s] = T_mc
        m.anchor_cov_X[s] = cov_X
        m.anchor_kf[s] = kf_id
        m.uv[s] = uv[rows]
        m.anchor_obs[s] = np.column_stack([uv[rows], uv[rows, 0] - d[rows]])
        m.P0[s] = cam.back_project(uv[rows])
        rho, var = inverse_depth.stereo_prior(d[rows], self._id_params(cam), c.min_rho_per_m)
        is_direct = direct[rows]
        # Eq. 1 with the matcher's disparity sigma at each point's disparity (``camera.disparity_var``)
        sigma_d2 = disparity_var(c.stereo_sigma_d_px, c.stereo_sigma_d_per_px, d[rows[is_direct]])
        var[is_direct] *= (np.sqrt(sigma_d2) / c.sigma_d_px) ** 2
        self._set_ray_points(cam, s, rho, var)
        m.is_map[s] = is_direct
        return s

    def _triangulate_candidates(
        self,
        cam: StereoCamera,
        T_mc: np.ndarray,
        cov_X: np.ndarray,
        keep: np.ndarray,
        obs: np.ndarray,
        has_right: np.ndarray,
    ) -> None:
        """Sec. 3.2, Fig. 3: four-ray triangulation of candidates between their anchor and this keyframe."""
        c, m = self.config, self.map
        sel = ~m.is_map[keep] & has_right
        s = keep[sel]
        if len(s) == 0:
            return
        P_new = np.zeros((len(s), 3))
        ok = np.zeros(len(s), dtype=bool)
        for kf in np.unique(m.anchor_kf[s]):
            g = m.anchor_kf[s] == kf
            P_new[g], ok[g] = triangulate_keyframe_pair(
                cam, m.T_mk[s[g][0]], m.anchor_obs[s[g]], T_mc, obs[sel][g], c.max_epipolar_px,
                np.deg2rad(c.min_parallax_deg),
            )  # fmt: skip
        s, P_new = s[ok], P_new[ok]
        if len(s) == 0:
            return
        T_cm = inv_T(T_mc)
        T_km = np.linalg.inv(m.T_mk[s])
        R_cm = np.concatenate([T_km[:, :3, :3], np.broadcast_to(T_cm[:3, :3], (len(s), 3, 3))])
        t_cm = np.concatenate([T_km[:, :3, 3], np.broadcast_to(T_cm[:3, 3], (len(s), 3))])
        two_obs = np.concatenate([m.anchor_obs[s], obs[sel][ok]])
        pose_cov = np.concatenate([m.anchor_cov_X[s], np.broadcast_to(cov_X, (len(s), 6, 6))])
        P, cov, good = refine_points(
            cam, P_new, np.tile(np.arange(len(s)), 2), R_cm, t_cm, two_obs, np.ones(2 * len(s), dtype=bool),
            c.sigma_px, c.huber_k, c.ba_iterations, pose_cov, self._sigma_d_rows[self._model], self._sigma_d_per_px,
        )  # fmt: skip
        s = s[good]
        m.P_m[s], m.cov_m[s], m.is_map[s] = P[good], cov[good], True

    def _local_ba(self, cam: StereoCamera) -> None:
        """Sec. 3.4: structure-only BA of map points seen by at least two window keyframes."""
        c, m = self.config, self.map
        pts, R_cm, t_cm, obs, has_right, pose_cov = [], [], [], [], [], []
        for kf in m.keyframes:
            s = m.slots_of(kf.uids)
            valid = s >= 0
            valid[valid] = m.is_map[s[valid]]
            T_cm = inv_T(kf.T_mc)
            pts.append(s[valid])
            R_cm.append(np.broadcast_to(T_cm[:3, :3], (int(valid.sum()), 3, 3)))
            t_cm.append(np.broadcast_to(T_cm[:3, 3], (int(valid.sum()), 3)))
            obs.append(kf.obs[valid])
            has_right.append(kf.has_right[valid])
            pose_cov.append(np.broadcast_to(kf.cov_X, (int(valid.sum()), 6, 6)))
        pts_all = np.concatenate(pts)
        _, index, n_obs = np.unique(pts_all, return_inverse=True, return_counts=True)
        use = n_obs[index] >= 2
        if not use.any():
            return
        slots_used, index = np.unique(pts_all[use], return_inverse=True)
        P, cov, good = refine_points(
            cam, m.P_m[slots_used], index, np.concatenate(R_cm)[use], np.concatenate(t_cm)[use],
            np.concatenate(obs)[use], np.concatenate(has_right)[use], c.sigma_px, c.huber_k, c.ba_iterations,
            np.concatenate(pose_cov)[use], self._sigma_d_rows[self._model], self._sigma_d_per_px,
        )  # fmt: skip
        s = slots_used[good]
        m.P_m[s], m.cov_m[s] = P[good], cov[good]


def detect_new_features(left: np.ndarray, tracked_uv: np.ndarray, c: VoConfig) -> np.ndarray:
    """A keyframe's new features: FAST corners in the grid cells that hold no tracked feature (Sec. 3.5)."""
    return detect_grid(
        left, tracked_uv, c.grid_cols, c.grid_rows, c.features_per_cell, c.fast_threshold, c.klt_window_px // 2 + 2
    )


def match_new_features(
    left: np.ndarray, right: np.ndarray, uv: np.ndarray, c: VoConfig, subpixel: str | None = None
) -> np.ndarray:
    """Disparities of a keyframe's new features, searched over the whole range (Sec. 3.1); ``subpixel`` overrides
    the config's refinement (the disparity bench compares them)."""
    n = len(uv)
    return match_rows(
        left, right, uv, np.full(n, -1.0), np.full(n, c.max_disparity_px), c.stereo_patch_radius_px, c.min_zncc,
        c.min_texture_grey, subpixel or c.subpixel,
    )  # fmt: skip


def _depth_quantile(values: np.ndarray, q: float) -> float:
    """The q-quantile of ``values``; np.median's own value at 0.5 (the default's bytes)."""
    return float(np.median(values)) if q == 0.5 else float(np.quantile(values, q))


def _keeps_stereo_model(prior: RelativePose | None, c: VoConfig, depth_q_m: float) -> bool:
    """Whether a long-range frame keeps stereo mode's matcher model: the prior puts the camera below
    ``c.long_range_min_height_m`` above the nav origin, or the last depth quantile is beyond
    ``c.long_range_max_depth_per_height`` times that height; with a minimum or a ratio, a frame without the EKF's
    height (no prior: the first frame, a restart) keeps it."""
    min_height_m, ratio = c.long_range_min_height_m, c.long_range_max_depth_per_height
    if min_height_m <= 0.0 and ratio <= 0.0:
        return False
    if prior is None or prior.height_m is None:
        return True
    return prior.height_m < min_height_m or (ratio > 0.0 and not depth_q_m <= ratio * prior.height_m)


def _in_mode(mode: str, long_range_value: float | str | None) -> float | str | None:
    """A ``VoConfig.long_range_*`` value where it applies in ``mode``; None: the stereo-mode key's value."""
    return long_range_value if mode == "long_range" else None


def _row_sigma(c: VoConfig, mode: str) -> float | None:
    """The u_r row's disparity sigma in ``mode`` (``camera.pixel_noise_cov``); None: rows independent of u_l."""
    rows = _in_mode(mode, c.long_range_right_row_noise) or c.right_row_noise
    sigma = _in_mode(mode, c.long_range_stereo_sigma_d_px) or c.stereo_sigma_d_px
    return sigma if rows == "disparity" else None


def redrawn(prior: RelativePose, k: int) -> RelativePose:
    """``prior`` with its translation times 1 + k 2^-48 (``VoConfig.redraw``): the same prior but for its last bits."""
    return replace(prior, p_c0c1_m=prior.p_c0c1_m * (1.0 + k * 2.0**-48))


def _validate(frame: StereoFrame) -> None:
    cal = frame.calib
    for name, img in (("left", frame.left), ("right", frame.right)):
        if not isinstance(img, np.ndarray) or img.dtype != np.uint8 or img.ndim != 2:
            raise ValueError(
                f"StereoFrame.{name}: expected a 2-D uint8 grayscale image, got {getattr(img, 'shape', img)}"
            )
        if img.shape != (cal.height_px, cal.width_px):
            raise ValueError(
                f"StereoFrame.{name}: shape {img.shape} does not match calib {cal.height_px}x{cal.width_px} (HxW)"
            )
    if not (cal.fx_px > 0 and cal.fy_px > 0 and cal.baseline_m > 0):
        raise ValueError(f"StereoFrame.calib: fx_px, fy_px and baseline_m must be positive, got {cal}")
