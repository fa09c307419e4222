"""Feature detection spread by a grid, and guided KLT tracking (paper Sec. 3.5: the IMU prediction
gives the initial flow and bounds the search)."""

from __future__ import annotations

import cv2
import numpy as np


def detect_grid(
    image: np.ndarray,
    occupied_uv: np.ndarray,
    grid_cols: int,
    grid_rows: int,
    per_cell: int,
    fast_threshold: int,
    border_px: int,
) -> np.ndarray:
    """FAST corners, the strongest ``per_cell`` in each grid cell not yet holding a tracked feature.

    ``occupied_uv`` (K, 2) pixels of features already tracked. Returns (M, 2) float pixels.
    """
    h, w = image.shape
    keypoints = cv2.FastFeatureDetector_create(threshold=fast_threshold, nonmaxSuppression=True).detect(image)
    if not keypoints:
        return np.zeros((0, 2))
    uv = cv2.KeyPoint_convert(keypoints).astype(float)  # the float32 pixels of k.pt, without a tuple per corner
    response = np.array([k.response for k in keypoints])
    inside = (uv[:, 0] >= border_px) & (uv[:, 0] < w - border_px) & (uv[:, 1] >= border_px) & (uv[:, 1] < h - border_px)
    uv, response = uv[inside], response[inside]
    cell = _cell_index(uv, w, h, grid_cols, grid_rows)
    occupied = np.bincount(_cell_index(occupied_uv, w, h, grid_cols, grid_rows), minlength=grid_cols * grid_rows)
    order = np.lexsort((-response, cell))
    cell_sorted = cell[order]
    first = np.searchsorted(cell_sorted, cell_sorted, side="left")
    rank = np.arange(len(order)) - first
    keep = rank < np.maximum(per_cell - occupied[cell_sorted], 0)
    return uv[order[keep]]


def _cell_index(uv: np.ndarray, w: int, h: int, cols: int, rows: int) -> np.ndarray:
    if len(uv) == 0:
        return np.zeros(0, dtype=int)
    c = np.clip((uv[:, 0] * cols / w).astype(int), 0, cols - 1)
    r = np.clip((uv[:, 1] * rows / h).astype(int), 0, rows - 1)
    return r * cols + c


def track_klt(
    prev: np.ndarray,
    cur: np.ndarray,
    uv_prev: np.ndarray,
    uv_pred: np.ndarray,
    window_px: int,
    levels: int,
    max_offset_px: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Pyramidal KLT from ``uv_prev`` in ``prev`` to ``cur``, starting at the predicted ``uv_pred``.

    A track is kept only within ``max_offset_px`` of its prediction (the guided search window) and
    inside the image. Returns (N, 2) pixels and an (N,) bool mask.
    """
    n = len(uv_prev)
    if n == 0:
        return np.zeros((0, 2)), np.zeros(0, dtype=bool)
    p0 = uv_prev.astype(np.float32).reshape(-1, 1, 2)
    p1 = uv_pred.astype(np.float32).reshape(-1, 1, 2).copy()
    criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 20, 0.01)
    p1, status, _ = cv2.calcOpticalFlowPyrLK(
        prev, cur, p0, p1, winSize=(window_px, window_px), maxLevel=levels, criteria=criteria,
        flags=cv2.OPTFLOW_USE_INITIAL_FLOW,
    )  # fmt: skip
    uv = p1.reshape(-1, 2).astype(float)
    h, w = cur.shape
    ok = status.ravel().astype(bool)
    ok &= np.linalg.norm(uv - uv_pred, axis=1) < max_offset_px
    ok &= (uv[:, 0] >= 2) & (uv[:, 0] < w - 3) & (uv[:, 1] >= 2) & (uv[:, 1] < h - 3)
    return uv, ok
