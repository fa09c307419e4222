"""Independent, named random streams: each noise source draws from its own generator.

``stream(seed, "imu")`` is the same generator for the same (seed, name) whatever else is drawn, so adding a
sensor or drawing more from one never changes another's noise.
"""

from __future__ import annotations

import zlib

import numpy as np


def stream(seed: int, name: str) -> np.random.Generator:
    """Generator for noise source ``name`` under scenario ``seed`` (PCG64 on a SeedSequence)."""
    key = zlib.crc32(name.encode("utf-8"))
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence([int(seed), key])))
