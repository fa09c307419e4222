"""Offscreen stereo rendering of the render world from a ground-truth IMU pose.

Both eyes are drawn in one call (MuJoCo's side-by-side stereo with the camera's ``ipd`` = baseline): the
rig's mocap body sits midway between the eyes, with MuJoCo's camera axes (x right, y up, looking along -z).
``render_frames`` renders a sequence pipelined: GL's threads rasterise the next frame while this one gets
its noise and goes to the consumer.
"""

from __future__ import annotations

import ctypes
from collections.abc import Iterator

import cv2
import mujoco
import numpy as np

from measurements import StereoCalibration, StereoFrame
from measurements.so3 import exp as so3_exp
from measurements.so3 import quat_xyzw_from_R
from sim_world.render.calibration import make_calibration
from sim_world.render.config import CameraConfig, RenderWorldConfig
from sim_world.render.gl import create_context
from sim_world.render.sensor import expose, frame_rng
from sim_world.render.sky import SkyFill
from sim_world.render.terrain_mesh import box_sphere
from sim_world.render.world import GROUP_HIDDEN, GROUP_VISIBLE, ZFAR_M, ZNEAR_M, build_world
from sim_world.terrain import Terrain

R_CV_MJ = np.diag([1.0, -1.0, -1.0])  # MuJoCo camera axes (x right, y up, -z forward) in OpenCV camera axes


class StereoRenderer:
    """Renders rectified grayscale stereo pairs of ``terrain`` dressed by ``world_cfg``."""

    def __init__(self, world_cfg: RenderWorldConfig, cam_cfg: CameraConfig, terrain: Terrain, seed: int) -> None:
        self.world_cfg, self.cam_cfg, self.seed = world_cfg, cam_cfg, int(seed)
        self.terrain_cfg = terrain.config
        self.calib: StereoCalibration = make_calibration(cam_cfg)
        self.world = build_world(world_cfg, cam_cfg, terrain)
        W, H = cam_cfg.width_px, cam_cfg.height_px
        self._gl = create_context(2 * W, H)
        m = self.world.model
        self._ctx = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._ctx)
        self._ctx.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._upload_gray_textures()
        self._half_fov_rad = float(np.arctan(np.hypot(W / 2.0, H / 2.0) / cam_cfg.fx_px))  # to the image corner
        self._scene = mujoco.MjvScene(m, maxgeom=m.ngeom + 16)
        self._scene.stereo = mujoco.mjtStereo.mjSTEREO_SIDEBYSIDE
        self._opt = mujoco.MjvOption()
        self._opt.geomgroup[:] = 0
        self._opt.geomgroup[0] = self._opt.geomgroup[GROUP_VISIBLE] = 1
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = self.world.camera_id
        self._pert = mujoco.MjvPerturb()
        self._rect = mujoco.MjrRect(0, 0, 2 * W, H)
        self._grey = np.empty((H, 2 * W), np.uint8)  # GL rows: bottom-up
        self._depth = np.empty((H, 2 * W), np.float32)
        self._sky = SkyFill(world_cfg, self.calib.K, W, H)
        self._in_flight = False

    def _upload_gray_textures(self) -> None:
        """Upload the world's grey textures as single-channel GL textures with mipmaps, then drop them.

        MuJoCo uploads RGB only and offers no filter option, so this sets the GL texture objects of its
        context directly through PyOpenGL (which MuJoCo's own EGL and OSMesa contexts are built on).
        """
        from OpenGL import GL

        min_filter = GL.GL_LINEAR_MIPMAP_NEAREST if self.world_cfg.texture_filter == "bilinear" else None
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)  # for the one-channel read-back in _collect
        for tex_id, img in self.world.gray_textures.items():
            GL.glBindTexture(GL.GL_TEXTURE_2D, int(self._ctx.texture[tex_id]))
            h, w = img.shape
            GL.glTexImage2D(GL.GL_TEXTURE_2D, 0, GL.GL_LUMINANCE8, w, h, 0, GL.GL_LUMINANCE, GL.GL_UNSIGNED_BYTE, img)
            GL.glGenerateMipmap(GL.GL_TEXTURE_2D)
            if min_filter is not None:
                GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, min_filter)
        GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
        self.world.gray_textures.clear()

    def _pose_rig(self, p_w: np.ndarray, R_wb: np.ndarray) -> np.ndarray:
        """Place the rig for IMU pose (p_w, R_wb); returns R_wc of the (left) camera."""
        if p_w.shape != (3,) or not np.isfinite(p_w).all():
            raise ValueError(f"p_w must be 3 finite metres (world ENU), got {p_w!r}")
        if R_wb.shape != (3, 3) or not np.isfinite(R_wb).all() or np.abs(R_wb.T @ R_wb - np.eye(3)).max() > 1e-6:
            raise ValueError(f"R_wb must be a 3x3 rotation matrix (body FRD in world ENU), got {R_wb!r}")
        T_bc = self.calib.T_bc
        R_wc = R_wb @ T_bc[:3, :3]
        p_wc = p_w + R_wb @ T_bc[:3, 3]
        p_rig = p_wc + 0.5 * self.calib.baseline_m * R_wc[:, 0]
        w = self.world
        q = quat_xyzw_from_R(R_wc @ R_CV_MJ)
        w.data.mocap_pos[w.mocap_id] = p_rig
        w.data.mocap_quat[w.mocap_id] = [q[3], q[0], q[1], q[2]]  # MuJoCo: w x y z
        self._cull(p_rig, R_wc[:, 2])
        mujoco.mj_kinematics(w.model, w.data)
        mujoco.mj_camlight(w.model, w.data)
        return R_wc

    def _in_view(
        self, p_w: np.ndarray, forward_w: np.ndarray, centres_m: np.ndarray, radii_m: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """(k,) which bounding spheres reach into the view cone; and their centres' distances."""
        rel = centres_m - p_w
        dist = np.linalg.norm(rel, axis=1)
        ang = np.arccos(np.clip(rel @ forward_w / np.maximum(dist, 1e-9), -1.0, 1.0))
        in_cone = ang <= self._half_fov_rad + np.arcsin(np.clip(radii_m / np.maximum(dist, 1e-9), 0.0, 1.0))
        return (dist <= radii_m) | in_cone, dist

    def _cull(self, p_w: np.ndarray, forward_w: np.ndarray) -> None:
        """Show each terrain tile in view at its level of detail, and the ring segments and object chunks that
        are in view and in range."""
        w, cfg = self.world, self.world_cfg
        shown, dist = self._in_view(p_w, forward_w, w.cull_centres_m, w.cull_radii_m)
        shown &= dist - w.cull_radii_m <= w.cull_max_range_m
        w.model.geom_group[w.cull_geom_ids] = np.where(shown, GROUP_VISIBLE, GROUP_HIDDEN)
        t = w.terrain
        groups = np.full(w.terrain_geom_ids.shape, GROUP_HIDDEN)
        tiles = np.flatnonzero(self._in_view(p_w, forward_w, *box_sphere(t.box_lo_m, t.box_hi_m))[0])
        groups[tiles, t.levels_for(p_w, self.cam_cfg.fx_px, cfg.terrain_lod_error_px)[tiles]] = GROUP_VISIBLE
        w.model.geom_group[w.terrain_geom_ids] = groups

    def _submit(self, p_w: np.ndarray, R_wb: np.ndarray) -> np.ndarray:
        """Pose the rig and queue the draw of both eyes, which GL's threads rasterise from here on (glFlush)
        until the pixels are read. Returns R_wc of the left camera."""
        from OpenGL import GL

        if self._in_flight:
            raise RuntimeError("StereoRenderer: a render_frames sequence is in progress; finish or close it first")
        R_wc = self._pose_rig(np.asarray(p_w, float), np.asarray(R_wb, float))
        self._gl.make_current()
        m, d = self.world.model, self.world.data
        mujoco.mjv_updateScene(m, d, self._opt, self._pert, self._cam, mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        mujoco.mjr_render(self._rect, self._scene, self._ctx)
        GL.glFlush()
        return R_wc

    def _collect(self, R_wc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The submitted draw as noise-free (left, right) uint8 images with the sky filled in.

        Reads the red channel only (the world is grey, R = G = B): a third of MuJoCo's RGB read-back.
        """
        from OpenGL import GL

        self._gl.make_current()
        H, W2 = self._grey.shape
        GL.glReadPixels(0, 0, W2, H, GL.GL_RED, GL.GL_UNSIGNED_BYTE, self._grey.ctypes.data_as(ctypes.c_void_p))
        img = cv2.flip(self._grey, 0)  # GL rows run bottom-up
        W = self.cam_cfg.width_px
        return self._sky.fill((img[:, :W], img[:, W:]), R_wc)

    def render_clean(self, p_w: np.ndarray, R_wb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Noise-free (left, right) uint8 images with the sky filled in."""
        return self._collect(self._submit(p_w, R_wb))

    def render_frames(
        self,
        times_s: np.ndarray,
        p_w: np.ndarray,
        R_wb: np.ndarray,
        v_w_m_s: np.ndarray | None = None,
        omega_b_rad_s: np.ndarray | None = None,
    ) -> Iterator[StereoFrame]:
        """The frames ``render`` gives at ``times_s`` (N,) for poses p_w (N, 3), R_wb (N, 3, 3), same bytes.

        Pipelined: frame k+1 is drawn before frame k gets its noise and is yielded, so GL's rasteriser
        threads work while this thread (and the consumer) do. The renderer is busy until the sequence ends
        or the generator is closed. With motion blur on (several draws per frame) frames are drawn in turn.
        """
        times_s = np.asarray(times_s, float)
        n = len(times_s)
        p_w, R_wb = np.asarray(p_w, float).reshape(n, 3), np.asarray(R_wb, float).reshape(n, 3, 3)
        if self.cam_cfg.blur_exposure_s > 0.0:
            for k in range(n):
                motion = [None if a is None else a[k] for a in (v_w_m_s, omega_b_rad_s)]
                yield self.render(float(times_s[k]), p_w[k], R_wb[k], *motion)
            return
        if n == 0:
            return
        R_wc = self._submit(p_w[0], R_wb[0])
        try:
            for k in range(n):
                self._in_flight = False
                clean = self._collect(R_wc)
                if k + 1 < n:
                    R_wc = self._submit(p_w[k + 1], R_wb[k + 1])
                    self._in_flight = True
                yield self.expose(float(times_s[k]), *clean)
        finally:
            self._in_flight = False

    def render(
        self,
        t_s: float,
        p_w: np.ndarray,
        R_wb: np.ndarray,
        v_w_m_s: np.ndarray | None = None,
        omega_b_rad_s: np.ndarray | None = None,
    ) -> StereoFrame:
        """The noisy stereo pair at camera time ``t_s`` for IMU pose (p_w, R_wb) (world ENU, body FRD).

        With motion blur on (``blur_exposure_s`` > 0), the velocity and body rate are required: the image is
        the mean of ``blur_samples`` renders over the exposure centred on ``t_s``.
        """
        cam = self.cam_cfg
        if cam.blur_exposure_s > 0.0:
            if v_w_m_s is None or omega_b_rad_s is None:
                raise ValueError("motion blur (blur_exposure_s > 0) needs v_w_m_s and omega_b_rad_s")
            offsets = (np.arange(cam.blur_samples) + 0.5) / cam.blur_samples - 0.5
            acc = [np.zeros((cam.height_px, cam.width_px), np.float32) for _ in range(2)]
            for dt in offsets * cam.blur_exposure_s:
                pair = self.render_clean(p_w + dt * np.asarray(v_w_m_s), R_wb @ so3_exp(dt * np.asarray(omega_b_rad_s)))
                for a, img in zip(acc, pair, strict=True):
                    a += img
            clean = [a / cam.blur_samples for a in acc]
        else:
            clean = list(self.render_clean(p_w, R_wb))
        return self.expose(t_s, clean[0], clean[1])

    def expose(self, t_s: float, left_clean: np.ndarray, right_clean: np.ndarray) -> StereoFrame:
        """The noisy frame at ``t_s`` from clean images (from ``render_clean`` or a cache of them)."""
        rng = frame_rng(self.seed, t_s)
        left, right = (expose(img, self.cam_cfg, rng) for img in (left_clean, right_clean))
        return StereoFrame(t_s=float(t_s), left=left, right=right, calib=self.calib)

    def depth(self, p_w: np.ndarray, R_wb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) depth along each camera's optical axis z_c in metres; inf where nothing was drawn."""
        self._submit(p_w, R_wb)
        mujoco.mjr_readPixels(None, self._depth, self._rect, self._ctx)
        n, f = ZNEAR_M, ZFAR_M
        d = self._depth[::-1].astype(np.float64)
        z = (f * n / (f - n)) / (d + 0.5 * (f + n) / (f - n) - 0.5)  # reversed-Z buffer (1 = near, 0 = far)
        z[d <= 0.0] = np.inf
        W = self.cam_cfg.width_px
        return z[:, :W], z[:, W:]

    def close(self) -> None:
        """Free the GL resources (also done when the renderer is garbage-collected)."""
        if self._ctx is not None:
            self._gl.make_current()
            self._ctx.free()
            self._ctx = None
            self._gl.free()

    def __enter__(self) -> StereoRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
