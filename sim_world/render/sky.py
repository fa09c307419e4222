"""The sky: the grey of the pixels the renderer left empty, part of the clean image (``sky.SkyFill``)."""

from __future__ import annotations

import cv2
import numpy as np

from sim_world.render.config import RenderWorldConfig


class SkyFill:
    """Sky grey for the pixels the renderer left empty, from each pixel ray's elevation.

    The gradient is smooth, so it is evaluated on a coarse grid of precomputed rays and resized up.
    """

    _STEP_PX = 8

    def __init__(self, world: RenderWorldConfig, K: np.ndarray, width_px: int, height_px: int) -> None:
        st = self._STEP_PX
        u, v = np.meshgrid(np.arange(0, width_px + st, st), np.arange(0, height_px + st, st))
        x = ((u - K[0, 2]) / K[0, 0]).astype(np.float32)
        y = ((v - K[1, 2]) / K[1, 1]).astype(np.float32)
        inv_n = 1.0 / np.sqrt(x * x + y * y + 1.0)
        self._rays_c = np.stack([x * inv_n, y * inv_n, inv_n])  # (3, h, w) unit rays in the camera frame
        self._size = (width_px, height_px)
        self._zenith, self._horizon = world.sky_zenith_dn, world.sky_horizon_dn

    def sky_dn(self, R_wc: np.ndarray) -> np.ndarray:
        """(H, W) uint8 sky grey for camera orientation R_wc (world ENU, z up)."""
        sin_el = np.tensordot(R_wc[2, :].astype(np.float32), self._rays_c, axes=1)
        coarse = self._horizon + (self._zenith - self._horizon) * np.sqrt(np.clip(sin_el, 0.0, 1.0))
        st = self._STEP_PX
        big = cv2.resize(coarse, (coarse.shape[1] * st, coarse.shape[0] * st), interpolation=cv2.INTER_LINEAR)
        return big[: self._size[1], : self._size[0]].astype(np.uint8)

    def fill(self, images: tuple[np.ndarray, ...], R_wc: np.ndarray) -> tuple[np.ndarray, ...]:
        """Replace empty (0) pixels of uint8 images of one orientation by the sky."""
        sky = self.sky_dn(R_wc)
        # Drawn pixels are > 0, empty ones 0: max(img, sky where empty) fills the sky in three cheap passes.
        return tuple(cv2.max(img, cv2.bitwise_and(sky, cv2.compare(img, 0, cv2.CMP_EQ))) for img in images)
