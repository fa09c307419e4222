"""Sliding-window local map: landmarks (map points and inverse-depth candidates) and keyframes.

Landmarks live in fixed-capacity arrays (bounded memory); a landmark exists while it is tracked.
Keyframes keep their pose and the stereo observations of the landmarks they saw, for the local BA; only
the last ``window`` keyframes are kept.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class Keyframe:
    kf_id: int
    T_mc: np.ndarray  # (4, 4) left camera in the map frame
    cov_X: np.ndarray  # noqa: N815  (6, 6) tracking covariance, Eq. 14 chart of the camera-from-map pose
    uids: np.ndarray  # (K,) landmark ids observed
    obs: np.ndarray  # (K, 3) (u_l, v_l, u_r)
    has_right: np.ndarray  # (K,)


class LocalMap:
    """Struct-of-arrays landmark table plus the keyframe window."""

    def __init__(self, capacity: int, window: int) -> None:
        self.capacity = capacity
        self.keyframes: deque[Keyframe] = deque(maxlen=window)
        self.alive = np.zeros(capacity, dtype=bool)
        self.uid = np.full(capacity, -1, dtype=np.int64)
        self.is_map = np.zeros(capacity, dtype=bool)  # False: inverse-depth candidate (Sec. 3.3)
        self.P_m = np.zeros((capacity, 3))
        self.cov_m = np.zeros((capacity, 3, 3))
        self.uv = np.zeros((capacity, 2))  # left pixel in the last tracked frame
        self.T_mk = np.tile(np.eye(4), (capacity, 1, 1))  # anchor keyframe pose
        self.anchor_cov_X = np.zeros((capacity, 6, 6))  # and its tracking covariance
        self.anchor_kf = np.full(capacity, -1, dtype=np.int64)
        self.P0 = np.zeros((capacity, 3))  # anchor bearing (x0, y0, 1)
        self.anchor_obs = np.zeros((capacity, 3))  # (u_l, v_l, u_r) in the anchor keyframe
        self.rho = np.zeros(capacity)  # anchor inverse depth, 1/m
        self.var_rho = np.zeros(capacity)
        self._next_uid = 0

    @property
    def slots(self) -> np.ndarray:
        return np.flatnonzero(self.alive)

    def free_count(self) -> int:
        return int(self.capacity - self.alive.sum())

    def add(self, n: int) -> np.ndarray:
        """Reserve ``n`` free slots with fresh ids (callers fill the arrays)."""
        slots = np.flatnonzero(~self.alive)[:n]
        self.alive[slots] = True
        self.uid[slots] = np.arange(self._next_uid, self._next_uid + len(slots))
        self._next_uid += len(slots)
        return slots

    def remove(self, slots: np.ndarray) -> None:
        self.alive[slots] = False
        self.is_map[slots] = False

    def clear(self) -> None:
        self.alive[:] = False
        self.is_map[:] = False
        self.keyframes.clear()

    def slots_of(self, uids: np.ndarray) -> np.ndarray:
        """Slots of landmark ids (-1 where the landmark is gone)."""
        alive = self.slots
        order = np.argsort(self.uid[alive])
        sorted_uids = self.uid[alive][order]
        pos = np.clip(np.searchsorted(sorted_uids, uids), 0, max(len(sorted_uids) - 1, 0))
        if len(sorted_uids) == 0:
            return np.full(len(uids), -1)
        found = sorted_uids[pos] == uids
        return np.where(found, alive[order][pos], -1)
