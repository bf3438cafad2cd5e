"""Offscreen rendering (justin_sim.render): frames at the requested sim-time rate, images that show
the simulated motion, the GIF, configuration errors, and the node option over DDS."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from justin_sim import SimConfig, Simulator
from justin_sim.errors import SimError
from justin_sim.render import FrameRecorder, RenderConfig
from PIL import Image
from sim_helpers import GravityController, start_sim

pytestmark = pytest.mark.timeout(120)


def _frames(path: Path) -> list[np.ndarray]:
    return [np.asarray(Image.open(f)) for f in sorted(path.glob("frame_*.png"))]


def test_frames_follow_sim_time_and_show_the_base_moving(tmp_path):
    sim = Simulator(SimConfig(scene="scene"))
    frames = FrameRecorder(sim.model, RenderConfig(tmp_path, fps=10.0, width=160, height=120))
    sim.set_base_twist((0.0, 0.0, 0.0))
    for k in range(950):  # 0.95 s: still for 0.5 s, then the base turns at 1.2 rad/s
        if k == 500:
            sim.set_base_twist((0.0, 0.0, 1.2))
        sim.set_joint_torques(sim.safe_torques())
        sim.step()
        frames.capture(sim.data, wait=True)
    summary = frames.close()
    assert (summary.frames, summary.skipped, summary.error) == (10, 0, "")  # t = 0.001, 0.1, ..., 0.9
    images = _frames(tmp_path)
    assert len(images) == 10 and images[0].shape == (120, 160, 3)
    assert images[0].std() > 10.0  # a picture, not a blank buffer
    still = np.abs(images[1].astype(int) - images[3].astype(int)).mean()
    moving = np.abs(images[9].astype(int) - images[6].astype(int)).mean()
    print(f"mean pixel change: still base {still:.3f}, turning base {moving:.3f}")
    assert still < 0.05 < moving
    gif = Image.open(summary.gif)
    assert (gif.n_frames, gif.size) == (10, (160, 120))


def test_a_full_queue_skips_frames_and_counts_them(tmp_path):
    sim = Simulator(SimConfig(scene="scene"))
    frames = FrameRecorder(sim.model, RenderConfig(tmp_path, fps=1000.0, width=64, height=48, gif=False,
                                                   queue_frames=1))
    for _ in range(200):
        sim.step()
        frames.capture(sim.data)  # a frame due every step, far faster than software GL renders
    summary = frames.close()
    assert summary.skipped > 0
    assert summary.frames + summary.skipped == 200
    assert len(list(tmp_path.glob("frame_*.png"))) == summary.frames and summary.gif is None


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"fps": 0.0}, "fps must be a finite number > 0"),
        ({"fps": float("nan")}, "fps must be a finite number > 0"),
        ({"width": 8}, "render size 8x480 px"),
        ({"distance": -1.0}, "camera distance must be > 0"),
        ({"backend": "glfw"}, "render backend 'glfw'"),
        ({"queue_frames": 0}, "queue_frames must be >= 1"),
    ],
)
def test_bad_render_configuration_is_rejected(tmp_path, kwargs, message):
    with pytest.raises(SimError, match=message):
        RenderConfig(tmp_path, **kwargs)


def test_unknown_track_body_is_named(tmp_path):
    sim = Simulator(SimConfig(scene="empty"))
    with pytest.raises(SimError, match="track_body 'no_such_body'"):
        FrameRecorder(sim.model, RenderConfig(tmp_path, track_body="no_such_body"))


@pytest.mark.node
def test_sim_node_renders_frames_in_lockstep(launch, graph, tmp_path):
    out = tmp_path / "frames"
    ctrl = GravityController(graph)
    proc = start_sim(launch, graph, "--ros-args", "-p", "mode:=lockstep", "-p", "scene:=scene",
                     "-p", f"render.output_dir:={out}", "-p", "render.fps:=20.0",
                     "-p", "render.width:=160", "-p", "render.height:=120")
    graph.spin_until(lambda: len(ctrl.states) >= 1001, 90.0, "1 s of lockstep sim time")
    assert proc.stop(timeout=60.0) == 0
    log = proc.output()
    assert "justin_sim: rendered" in log, log[-2000:]
    n = len(list(out.glob("frame_*.png")))
    assert 20 <= n <= 22  # 20 frames per second of sim time; lockstep waits for each one
    assert (out / "animation.gif").is_file()
