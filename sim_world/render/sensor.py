"""Image formation after rendering: exposure variation, read plus shot noise, quantisation.

Noise per pixel (grey levels DN): x = g * s + sqrt(read_noise_dn**2 + shot_gain_dn * g * s) * n, n ~ N(0, 1),
with s the rendered radiance in DN, g the per-image exposure gain, g = 1 + exposure_jitter * N(0, 1), and n
white Gaussian (``unit_noise``); the result is rounded and saturated to 8 bits.
Each frame draws from its own generator, spawned from the "cam" stream by the frame's nanosecond time, so any
frame can be rendered alone, in any order, and repeats exactly.
"""

from __future__ import annotations

import cv2
import numpy as np

from sim_world.render.config import CameraConfig
from sim_world.rng import stream


def frame_rng(seed: int, t_s: float) -> np.random.Generator:
    """The noise generator of the frame at camera time ``t_s``."""
    base = stream(seed, "cam").bit_generator.seed_seq
    key = round(t_s * 1e9)
    if key < 0:
        raise ValueError(f"camera time must be >= 0 s, got t_s={t_s!r}")
    child = np.random.SeedSequence(entropy=base.entropy, spawn_key=(*base.spawn_key, key))
    return np.random.Generator(np.random.PCG64(child))


def unit_noise(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Zero-mean unit-variance float32 Gaussian noise from OpenCV's generator, seeded from ``rng``.

    OpenCV draws in 0.6 ms per 640x480 image what numpy's ``standard_normal`` draws in 2.8 ms; its generator
    is thread-local and re-seeded here for every image, so the noise depends on ``rng`` alone.
    """
    out = np.empty(shape, np.float32)
    cv2.setRNGSeed(int(rng.integers(1, 2**31)))
    cv2.randn(out, 0.0, 1.0)
    return out


def expose(clean: np.ndarray, cam: CameraConfig, rng: np.random.Generator) -> np.ndarray:
    """Noisy 8-bit image from a clean radiance image (uint8 or float32 DN)."""
    gain = 1.0
    if cam.exposure_jitter > 0.0:
        gain = max(0.05, 1.0 + cam.exposure_jitter * float(rng.standard_normal()))
    s = clean if gain == 1.0 else clean.astype(np.float32) * np.float32(gain)
    if cam.read_noise_dn == 0.0 and cam.shot_gain_dn == 0.0:
        return s if s.dtype == np.uint8 else cv2.add(s, 0.0, dtype=cv2.CV_8U)
    if s.dtype == np.uint8:
        lut = np.sqrt(cam.read_noise_dn**2 + cam.shot_gain_dn * np.arange(256)).astype(np.float32)
        sigma = cv2.LUT(s, lut.reshape(1, 256))
    else:
        sigma = np.sqrt(np.float32(cam.read_noise_dn**2) + np.float32(cam.shot_gain_dn) * np.maximum(s, 0.0))
    noise = cv2.multiply(sigma, unit_noise(rng, s.shape))
    return cv2.add(s.astype(np.float32), noise, dtype=cv2.CV_8U)  # rounds and saturates
