"""The procedural look: seeded, cached, non-repeating (natural) or repeating (repetitive); objects on the ground."""

import dataclasses

import numpy as np
import pytest

from sim_world.render.config import RenderWorldConfig
from sim_world.render.objects import build_objects
from sim_world.render.texture import FOREST, build_look
from sim_world.terrain import Terrain, TerrainConfig

SMALL = RenderWorldConfig(texture_px=1024, field_patches=60, roads=3, cache_dir="")


def _best_match_elsewhere(tex, r, c, n=32, stride=16):
    """Smallest mean abs difference between patch (r, c) and patches at least n texels away."""
    patch = tex[r : r + n, c : c + n].astype(np.int16)
    best = np.inf
    for i in range(0, tex.shape[0] - n, stride):
        for j in range(0, tex.shape[1] - n, stride):
            if abs(i - r) < n and abs(j - c) < n:
                continue
            best = min(best, np.abs(tex[i : i + n, j : j + n].astype(np.int16) - patch).mean())
    return best


def test_same_seed_same_texture_other_seed_other_texture():
    a = build_look(SMALL, 3200.0)
    b = build_look(SMALL, 3200.0)
    c = build_look(dataclasses.replace(SMALL, seed=2), 3200.0)
    assert a.texture.tobytes() == b.texture.tobytes()
    assert a.texture.tobytes() != c.texture.tobytes()
    assert a.texture.shape == (1024, 1024) and a.texture.dtype == np.uint8
    assert len(np.unique(a.classes)) >= 4 and len(a.roads_m) >= 1


def test_natural_texture_does_not_repeat_and_repetitive_does():
    nat = build_look(SMALL, 3200.0).texture
    rep = build_look(dataclasses.replace(SMALL, texture="repetitive", repeat_tile_px=128), 3200.0).texture
    assert rep[:128, :128].tobytes() == rep[128:256, 384:512].tobytes()
    assert _best_match_elsewhere(rep, 304, 304) < 0.5
    assert _best_match_elsewhere(nat, 304, 304) > 5.0
    assert nat.std() > 20.0


def test_cache_round_trip(tmp_path):
    cfg = dataclasses.replace(SMALL, cache_dir=str(tmp_path))
    a = build_look(cfg, 3200.0)
    assert len(list(tmp_path.glob("look_*.npz"))) == 1
    b = build_look(cfg, 3200.0)
    assert a.texture.tobytes() == b.texture.tobytes()
    assert [r.tobytes() for r in a.roads_m] == [r.tobytes() for r in b.roads_m]
    build_look(dataclasses.replace(cfg, trees=3), 3200.0)  # objects do not change the look: cache hit
    assert len(list(tmp_path.glob("look_*.npz"))) == 1


def test_objects_are_merged_and_stand_on_the_terrain():
    terrain = Terrain(TerrainConfig())
    cfg = dataclasses.replace(SMALL, trees=400, buildings=60, cars=20, object_chunks=8)
    look = build_look(cfg, terrain.config.size_m)
    meshes = build_objects(cfg, look, terrain)
    assert 8 <= len(meshes) <= 8 * 8 * 3
    foliage = [m for m in meshes if m.material == "dark"]  # crowns (and roofs)
    assert sum(len(m.faces) for m in meshes) < 30 * (400 + 60 + 20)
    for m in meshes:
        assert m.faces.max() < len(m.vertices)
        ground = terrain.height_m(m.vertices[:, 0], m.vertices[:, 1])
        assert (m.vertices[:, 2] >= ground - 1.5).all()  # nothing sinks into the ground
        assert np.linalg.norm(m.vertices - m.centre_m, axis=1).max() <= m.radius_m + 1e-9
    # trees grow in forest
    L = look.classes.shape[0]
    tops = np.vstack([m.vertices for m in foliage])
    ij = np.clip(((tops[:, :2] + 1600.0) / 3200.0 * L).astype(int), 0, L - 1)
    assert (look.classes[ij[:, 1], ij[:, 0]] == FOREST).mean() > 0.5


@pytest.mark.slow
def test_default_texture_size_and_build():
    look = build_look(RenderWorldConfig(cache_dir=""), 3200.0)
    assert look.texture.shape == (8192, 8192)
