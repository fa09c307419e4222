"""Terrain geometry: one seeded height function, sampled once into the grid that is the single source
of truth for height above ground (trajectory planning) and for the MuJoCo heightfield (physics) and the render meshes.

World frame ``w`` is ENU with its origin at the take-off point, so ``height_m(0, 0) == 0``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


@dataclass(frozen=True)
class TerrainConfig:
    """Terrain parameters (all lengths in metres)."""

    seed: int = 1
    size_m: float = field(default=3200.0, metadata={"range": (500.0, 20000.0)})  # square side, centred on 0
    samples: int = field(default=129, metadata={"range": (17, 1025)})  # grid samples per side
    relief_m: float = field(default=40.0, metadata={"range": (0.0, 500.0)})  # peak-to-peak scale of hills
    min_wavelength_m: float = field(default=120.0, metadata={"range": (10.0, None)})
    max_wavelength_m: float = field(default=2500.0, metadata={"range": (50.0, None)})
    roughness: float = field(default=1.2, metadata={"range": (0.0, 3.0)})  # amplitude ~ wavelength**roughness
    flat_radius_m: float = field(default=40.0, metadata={"range": (0.0, 500.0)})  # take-off field
    components: int = field(default=48, metadata={"range": (1, 512)})
    ring_size_m: float = field(default=12000.0, metadata={"range": (0.0, 100000.0)})  # outer coarse ring
    ring_samples: int = field(default=41, metadata={"range": (5, 257)})


class Terrain:
    """Seeded fractal terrain: a sum of randomly oriented sinusoids, flattened around the take-off point."""

    def __init__(self, config: TerrainConfig | None = None) -> None:
        self.config = config or TerrainConfig()
        c = self.config
        rng = np.random.default_rng(np.random.SeedSequence([c.seed, 0x7E22]))
        lam = np.exp(rng.uniform(np.log(c.min_wavelength_m), np.log(c.max_wavelength_m), c.components))
        ang = rng.uniform(0.0, 2.0 * np.pi, c.components)
        k = 2.0 * np.pi / lam
        self._kx, self._ky = k * np.cos(ang), k * np.sin(ang)
        self._phase = rng.uniform(0.0, 2.0 * np.pi, c.components)
        amp = lam**c.roughness
        # Normalise so that the std of the field is relief_m / 4 (peak-to-peak about relief_m).
        self._amp = amp * (c.relief_m / 4.0) / np.sqrt(0.5 * np.sum(amp**2))
        self._offset = 0.0
        self._offset = float(self.continuous_height_m(np.array(0.0), np.array(0.0)))

    def continuous_height_m(self, x_e: np.ndarray, y_n: np.ndarray) -> np.ndarray:
        """The underlying smooth height function (used for sampling grids, not for queries)."""
        x = np.asarray(x_e, dtype=float)[..., None]
        y = np.asarray(y_n, dtype=float)[..., None]
        h = np.sum(self._amp * np.cos(self._kx * x + self._ky * y + self._phase), axis=-1)
        r = np.hypot(x[..., 0], y[..., 0])
        c = self.config
        if c.flat_radius_m > 0:
            # Smoothly blend to the take-off height inside the flat radius (a mown field).
            s = np.clip((r - c.flat_radius_m) / c.flat_radius_m, 0.0, 1.0)
            w = s * s * (3.0 - 2.0 * s)
            h0 = np.sum(self._amp * np.cos(self._phase))
            h = h0 + w * (h - h0)
        return h - self._offset

    @cached_property
    def grid_xy_m(self) -> np.ndarray:
        """1-D sample coordinates (same for x east and y north)."""
        half = self.config.size_m / 2.0
        return np.linspace(-half, half, self.config.samples)

    @cached_property
    def heights_m(self) -> np.ndarray:
        """(samples, samples) height grid, row index = y (north), column index = x (east)."""
        g = self.grid_xy_m
        X, Y = np.meshgrid(g, g)
        return self.continuous_height_m(X, Y)

    @cached_property
    def ring_heights_m(self) -> np.ndarray:
        """Coarse outer ring grid over ring_size_m (for the horizon); the inner square lies inside it."""
        half = self.config.ring_size_m / 2.0
        g = np.linspace(-half, half, self.config.ring_samples)
        X, Y = np.meshgrid(g, g)
        return self.continuous_height_m(X, Y)

    @property
    def min_height_m(self) -> float:
        return float(self.heights_m.min())

    @property
    def max_height_m(self) -> float:
        return float(self.heights_m.max())

    def height_m(self, x_e: np.ndarray | float, y_n: np.ndarray | float) -> np.ndarray:
        """Ground height at world (x east, y north), bilinear in the grid; clamped at the edge."""
        g = self.grid_xy_m
        d = g[1] - g[0]
        n = self.config.samples
        fx = np.clip((np.asarray(x_e, dtype=float) - g[0]) / d, 0.0, n - 1 - 1e-9)
        fy = np.clip((np.asarray(y_n, dtype=float) - g[0]) / d, 0.0, n - 1 - 1e-9)
        ix, iy = np.floor(fx).astype(int), np.floor(fy).astype(int)
        ax, ay = fx - ix, fy - iy
        H = self.heights_m
        h00, h01 = H[iy, ix], H[iy, ix + 1]
        h10, h11 = H[iy + 1, ix], H[iy + 1, ix + 1]
        return (1 - ay) * ((1 - ax) * h00 + ax * h01) + ay * ((1 - ax) * h10 + ax * h11)

    def max_height_in_disc_m(self, x_e: float, y_n: float, radius_m: float) -> float:
        """Highest ground within ``radius_m`` of a point (for clearance along a path)."""
        g = self.grid_xy_m
        X, Y = np.meshgrid(g, g)
        mask = (X - x_e) ** 2 + (Y - y_n) ** 2 <= radius_m**2
        inner = self.heights_m[mask]
        return float(max(inner.max() if inner.size else -np.inf, self.height_m(x_e, y_n)))
