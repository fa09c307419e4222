"""Frames from the worker process, frames on disk, and the clean-frame cache."""

import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import R_wb_heading

from sim_world.render import CameraConfig, GLUnavailableError, RenderWorldConfig, StereoRenderer
from sim_world.render import dataset as frame_dataset
from sim_world.render.dataset import CleanFrameCache, clean_image_sources, read_frame, write_frames
from sim_world.render.stream import stream_frames

pytestmark = pytest.mark.render

WORLD = RenderWorldConfig(texture_px=1024, trees=50, buildings=10, cars=4)
TIMES = np.array([0.0, 0.1, 0.2])
P_W = np.array([[0.0, 0.0, 10.0], [1.5, 0.2, 10.1], [3.0, 0.4, 10.2]])
R_WB = np.stack([R_wb_heading(80.0 + k) for k in range(3)])


@pytest.fixture(scope="module")
def small_renderer(terrain):
    with StereoRenderer(WORLD, CameraConfig(), terrain, seed=11) as r:
        yield r


def test_worker_frames_equal_in_process_frames(small_renderer, terrain):
    frames = list(stream_frames(WORLD, CameraConfig(), terrain.config, 11, TIMES, P_W, R_WB, queue_size=2))
    assert [f.t_s for f in frames] == list(TIMES)
    for f, t, p, R in zip(frames, TIMES, P_W, R_WB, strict=True):
        g = small_renderer.render(t, p, R)
        assert f.left.tobytes() == g.left.tobytes() and f.right.tobytes() == g.right.tobytes()
        np.testing.assert_array_equal(f.calib.T_bc, g.calib.T_bc)


def test_frames_through_the_shared_slots_are_never_overwritten_and_the_block_is_freed(small_renderer, terrain):
    n = 9  # three times the slots of queue_size=1, taken by a slow consumer: the worker waits for each slot
    t = np.arange(n) * 0.1
    p = P_W[0] + np.outer(np.arange(n), [2.0, 1.0, 0.5])
    R = np.tile(R_WB[0], (n, 1, 1))
    shm_before = set(Path("/dev/shm").iterdir()) if Path("/dev/shm").is_dir() else set()
    frames = []
    for f in stream_frames(WORLD, CameraConfig(), terrain.config, 11, t, p, R, queue_size=1):
        time.sleep(0.05)
        frames.append(f)
    for f, tk, pk, Rk in zip(frames, t, p, R, strict=True):
        assert f.left.tobytes() == small_renderer.render(tk, pk, Rk).left.tobytes()
    if Path("/dev/shm").is_dir():
        assert set(Path("/dev/shm").iterdir()) == shm_before  # unlinked at the end of the stream


def test_pipelined_frames_equal_frame_by_frame_and_hold_the_renderer(small_renderer):
    r = small_renderer
    gen = r.render_frames(TIMES, P_W, R_WB)
    first = next(gen)
    with pytest.raises(RuntimeError, match="render_frames sequence is in progress"):
        r.render(0.5, P_W[0], R_WB[0])  # frame 1 is being drawn
    frames = [first, *gen]
    for f, t, p, R in zip(frames, TIMES, P_W, R_WB, strict=True):
        g = r.render(t, p, R)
        assert f.t_s == t and f.left.tobytes() == g.left.tobytes() and f.right.tobytes() == g.right.tobytes()
    gen = r.render_frames(TIMES, P_W, R_WB)
    next(gen)
    gen.close()  # closing early frees the renderer
    r.render(0.0, P_W[0], R_WB[0])
    assert list(r.render_frames(TIMES[:0], P_W[:0], R_WB[:0])) == []


def test_pipelined_frames_with_motion_blur_equal_frame_by_frame(terrain):
    cam = CameraConfig(blur_exposure_s=0.01, blur_samples=2)
    v, w = np.tile([5.0, 0.0, 0.0], (3, 1)), np.tile([0.0, 0.0, 0.5], (3, 1))
    with StereoRenderer(WORLD, cam, terrain, seed=11) as r:
        frames = list(r.render_frames(TIMES, P_W, R_WB, v, w))
        for k, f in enumerate(frames):
            assert f.left.tobytes() == r.render(TIMES[k], P_W[k], R_WB[k], v[k], w[k]).left.tobytes()
        with pytest.raises(ValueError, match="needs v_w_m_s and omega_b_rad_s"):
            list(r.render_frames(TIMES, P_W, R_WB))


def test_closing_the_stream_early_stops_the_worker(terrain):
    gen = stream_frames(
        WORLD,
        CameraConfig(),
        terrain.config,
        11,
        np.arange(50) * 0.1,
        np.tile(P_W[0], (50, 1)),
        np.tile(R_WB[0], (50, 1, 1)),
        queue_size=1,
    )
    first = next(gen)
    assert first.t_s == 0.0
    gen.close()  # joins the worker; must not hang


def test_worker_without_gl_raises_the_clear_error(terrain, monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "glfw")
    with pytest.raises(GLUnavailableError, match="libegl1"):
        list(stream_frames(WORLD, CameraConfig(), terrain.config, 11, TIMES, P_W, R_WB))


def test_write_frames_euroc_layout_lossless(small_renderer, tmp_path):
    frames = [small_renderer.render(t, p, R) for t, p, R in zip(TIMES, P_W, R_WB, strict=True)]
    assert write_frames(frames, tmp_path / "mav0", rate_hz=10.0) == 3
    lines = (tmp_path / "mav0" / "cam0" / "data.csv").read_text().splitlines()
    assert lines[0] == "#timestamp [ns],filename"
    assert lines[2] == "100000000,100000000.png"
    for f in frames:
        back = read_frame(tmp_path / "mav0", f.t_s, f.calib)
        assert back.left.tobytes() == f.left.tobytes() and back.right.tobytes() == f.right.tobytes()
    meta = yaml.safe_load((tmp_path / "mav0" / "cam1" / "sensor.yaml").read_text())
    assert meta["intrinsics"] == [327.0, 327.0, 319.5, 239.5] and meta["resolution"] == [640, 480]


def test_clean_cache_reuses_renders_across_seeds(small_renderer, terrain, tmp_path):
    cache = CleanFrameCache(small_renderer, tmp_path)
    a = cache.frame(0.1, P_W[1], R_WB[1])
    b = cache.frame(0.1, P_W[1], R_WB[1])
    assert len(list(cache.dir.glob("*.npy"))) == 1
    assert a.left.tobytes() == b.left.tobytes()
    assert a.left.tobytes() == small_renderer.render(0.1, P_W[1], R_WB[1]).left.tobytes()
    small_renderer.seed, seed = 12, small_renderer.seed
    try:
        c = cache.frame(0.1, P_W[1], R_WB[1])
    finally:
        small_renderer.seed = seed
    assert len(list(cache.dir.glob("*.npy"))) == 1 and c.left.tobytes() != a.left.tobytes()


def test_clean_cache_key_covers_the_code_that_draws_and_not_the_noise(small_renderer, tmp_path, monkeypatch):
    names = {p.name for p in clean_image_sources()}
    assert {"renderer.py", "sky.py", "world.py", "objects.py", "texture.py", "terrain_mesh.py"} <= names
    assert {"terrain.py", "rng.py"} <= names and all(p.is_file() for p in clean_image_sources())
    assert not names & {"sensor.py", "stream.py"}  # noise and plumbing: a change keeps every user's cache
    extra = tmp_path / "drawing.py"
    extra.write_text("a = 1\n")
    monkeypatch.setattr(frame_dataset, "clean_image_sources", lambda: [extra])
    before = CleanFrameCache(small_renderer, tmp_path).dir
    assert CleanFrameCache(small_renderer, tmp_path).dir == before
    extra.write_text("a = 2\n")
    assert CleanFrameCache(small_renderer, tmp_path).dir != before


def test_clean_cache_key_covers_the_mujoco_version(small_renderer, tmp_path, monkeypatch):
    before = CleanFrameCache(small_renderer, tmp_path).dir
    monkeypatch.setattr(frame_dataset.mujoco, "__version__", "0.0.0")  # another MuJoCo draws other pixels
    assert CleanFrameCache(small_renderer, tmp_path).dir != before


def test_clean_cache_renders_a_damaged_pair_again(small_renderer, tmp_path):
    cache = CleanFrameCache(small_renderer, tmp_path)
    a = cache.frame(0.1, P_W[1], R_WB[1])
    (path,) = cache.dir.glob("*.npy")
    path.write_bytes(path.read_bytes()[:1000])  # a file cut short (a full disk, a killed copy)
    b = cache.frame(0.1, P_W[1], R_WB[1])
    assert b.left.tobytes() == a.left.tobytes() and path.stat().st_size > 1000


def test_worker_with_clean_cache_gives_the_same_bytes_and_fills_the_cache(terrain, tmp_path):
    plain = list(stream_frames(WORLD, CameraConfig(), terrain.config, 11, TIMES, P_W, R_WB))
    cached = [
        list(stream_frames(WORLD, CameraConfig(), terrain.config, 11, TIMES, P_W, R_WB, clean_cache_dir=str(tmp_path)))
        for _ in range(2)  # the first run renders and stores, the second reads the cache
    ]
    assert len(list(tmp_path.rglob("*.npy"))) == len(TIMES)
    for run in cached:
        for f, g in zip(run, plain, strict=True):
            assert f.left.tobytes() == g.left.tobytes() and f.right.tobytes() == g.right.tobytes()
    with pytest.raises(ValueError, match="motion-blurred"):
        next(
            stream_frames(
                WORLD,
                CameraConfig(blur_exposure_s=0.01),
                terrain.config,
                11,
                TIMES,
                P_W,
                R_WB,
                np.zeros((3, 3)),
                np.zeros((3, 3)),
                clean_cache_dir=str(tmp_path),
            )
        )
