"""Offscreen rendering of a running simulation to PNG frames and an animated GIF, without a display.

MuJoCo renders into an EGL (or OSMesa) offscreen buffer; with Mesa's software driver this works on
a headless machine. The simulation loop only copies ``qpos`` at the frame times (microseconds); a
worker thread with its own ``MjData`` and GL context does the kinematics, the rendering and the PNG
encoding, so a slow frame delays nothing but the frames behind it. When the worker falls more than
``queue_frames`` behind, new frames are skipped and counted, never the simulation.

    frames = FrameRecorder(sim.model, RenderConfig(Path("frames")))
    while running:
        sim.step()
        frames.capture(sim.data)
    summary = frames.close()  # waits for the worker, writes frames/animation.gif
"""

from __future__ import annotations

import copy
import math
import os
import queue
import threading
from dataclasses import dataclass
from importlib import import_module
from pathlib import Path

import mujoco
import numpy as np

from .errors import SimError

BACKENDS = ("egl", "osmesa")


@dataclass(frozen=True)
class RenderConfig:
    """What to render and where.

    Attributes:
        output_dir: directory for frame_NNNNN.png and animation.gif (created)
        fps: frames per second of simulated time [Hz]
        width: image width [px]
        height: image height [px]
        track_body: the camera looks at the centre of mass of this body's subtree (the robot)
        distance: camera distance from that point [m]
        azimuth: camera azimuth [deg]; -40 looks past the robot's right shoulder at the window
        elevation: camera elevation [deg]
        gif: also write animation.gif of all frames when closing
        backend: OpenGL platform, egl or osmesa (empty: $MUJOCO_GL if it names one, else egl)
        queue_frames: frames that may wait for the worker before new ones are skipped
    """

    output_dir: Path
    fps: float = 10.0
    width: int = 640
    height: int = 480
    track_body: str = "base_link"
    distance: float = 4.2
    azimuth: float = -40.0
    elevation: float = -18.0
    gif: bool = True
    backend: str = ""
    queue_frames: int = 64

    def __post_init__(self) -> None:
        if not (math.isfinite(self.fps) and self.fps > 0.0):
            raise SimError(f"render fps must be a finite number > 0, got {self.fps!r}")
        if not (16 <= self.width <= 4096 and 16 <= self.height <= 4096):
            raise SimError(f"render size {self.width}x{self.height} px; each side must be in [16, 4096]")
        if not (math.isfinite(self.distance) and self.distance > 0.0):
            raise SimError(f"render camera distance must be > 0 m, got {self.distance!r}")
        if self.backend and self.backend not in BACKENDS:
            raise SimError(f"render backend {self.backend!r}; valid: {list(BACKENDS)}")
        if self.queue_frames < 1:
            raise SimError(f"render queue_frames must be >= 1, got {self.queue_frames!r}")

    @property
    def gl_backend(self) -> str:
        env = os.environ.get("MUJOCO_GL", "").lower()
        return self.backend or (env if env in BACKENDS else "egl")


class OffscreenRenderer:
    """Renders ``data`` of ``model`` from a tracking camera into an (height, width, 3) uint8 image.

    Owns a GL context that is current in the thread that created it: create and use it in one thread.
    """

    def __init__(self, model: mujoco.MjModel, config: RenderConfig) -> None:
        try:
            gl = import_module(f"mujoco.{config.gl_backend}")
            self._gl = gl.GLContext(config.width, config.height)
        except Exception as err:  # ImportError, EGL/OSMesa errors: no usable OpenGL platform
            raise SimError(f"offscreen rendering with {config.gl_backend!r} is not available: {err}") from err
        self._gl.make_current()
        self.model = model
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, config.width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, config.height)
        self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._viewport = mujoco.MjrRect(0, 0, config.width, config.height)
        self._scene = mujoco.MjvScene(model, maxgeom=2000)
        # Software GL (Mesa llvmpipe): shadows and floor reflections cost ~75 % of a 640x480 frame
        # (~200 ms -> ~50 ms here); the picture needs neither to show what the robot does.
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        self._scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        self._option = mujoco.MjvOption()
        self._camera = mujoco.MjvCamera()
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, config.track_body)
        if body < 0:
            raise SimError(f"render track_body {config.track_body!r} is not a body of the model")
        self._camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        self._camera.trackbodyid = body
        self._camera.distance, self._camera.azimuth, self._camera.elevation = (
            config.distance, config.azimuth, config.elevation)
        self._pixels = np.empty((config.height, config.width, 3), dtype=np.uint8)

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """The image of ``data`` (kinematics must be current), top row first; the array is reused."""
        mujoco.mjv_updateScene(self.model, data, self._option, None, self._camera,
                               mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        mujoco.mjr_render(self._viewport, self._scene, self._context)
        mujoco.mjr_readPixels(self._pixels, None, self._viewport, self._context)
        return np.flipud(self._pixels)

    def close(self) -> None:
        self._context.free()
        self._gl.free()


@dataclass
class RenderSummary:
    frames: int
    skipped: int
    output_dir: Path
    gif: Path | None
    error: str = ""

    def __str__(self) -> str:
        text = f"{self.frames} frames in {self.output_dir}"
        if self.gif is not None:
            text += f", animation {self.gif}"
        if self.skipped:
            text += f"; {self.skipped} frames skipped (renderer behind)"
        if self.error:
            text += f"; rendering stopped: {self.error}"
        return text


class FrameRecorder:
    """Captures the simulation at ``config.fps`` of sim time and renders it in a worker thread."""

    def __init__(self, model: mujoco.MjModel, config: RenderConfig) -> None:
        self.config = config
        self.output_dir = Path(config.output_dir)
        self.output_dir.mkdir(parents=True, exist_ok=True)
        self._model = copy.copy(model)  # the worker's own model: the simulator edits weld data in its model
        self._period = 1.0 / config.fps
        self._next = -math.inf
        self._queue: queue.Queue = queue.Queue(maxsize=config.queue_frames)
        self._ready = threading.Event()
        self.frames = 0
        self.skipped = 0
        self.error = ""
        self._worker = threading.Thread(target=self._work, name="render", daemon=True)
        self._worker.start()
        self._ready.wait()
        if self.error:
            raise SimError(self.error)

    def capture(self, data: mujoco.MjData, wait: bool = False) -> None:
        """Queue a frame when one is due at ``data.time`` (cheap: a copy of qpos). With ``wait``, a
        full queue makes the caller wait for the worker (lockstep: every frame; at most 5 s) instead
        of skipping the frame."""
        if data.time + 1e-9 < self._next or self.error:  # 1e-9: accumulated step round-off
            return
        self._next = (math.floor(data.time / self._period + 1e-9) + 1) * self._period
        try:
            self._queue.put(data.qpos.copy(), block=wait, timeout=5.0 if wait else None)
        except queue.Full:
            self.skipped += 1

    def _work(self) -> None:
        try:
            renderer = OffscreenRenderer(self._model, self.config)
        except SimError as err:
            self.error = str(err)
            self._ready.set()
            return
        self._ready.set()
        from PIL import Image  # Pillow: matplotlib's image backend

        data = mujoco.MjData(self._model)
        try:
            while (qpos := self._queue.get()) is not None:
                data.qpos[:] = qpos
                mujoco.mj_kinematics(self._model, data)
                mujoco.mj_comPos(self._model, data)  # subtree centres of mass for the tracking camera
                image = renderer.render(data)
                Image.fromarray(image).save(self.output_dir / f"frame_{self.frames:05d}.png", compress_level=1)
                self.frames += 1
        except Exception as err:  # a full disk, a GL error: stop rendering, keep simulating
            self.error = f"{type(err).__name__}: {err}"
        finally:
            renderer.close()

    def close(self) -> RenderSummary:
        """Render what is queued, stop the worker, write the GIF; returns what was written."""
        if self._worker.is_alive():
            self._queue.put(None)
            self._worker.join()
        gif = None
        if self.config.gif and self.frames and not self.error:
            gif = write_gif(sorted(self.output_dir.glob("frame_*.png")), self.output_dir / "animation.gif",
                            self.config.fps)
        return RenderSummary(self.frames, self.skipped, self.output_dir, gif, self.error)


def write_gif(frames: list[Path], path: Path, fps: float) -> Path:
    """An animated GIF of the PNG ``frames`` at ``fps`` (one shared palette per frame, looping)."""
    from PIL import Image

    images = [Image.open(f).convert("P", palette=Image.Palette.ADAPTIVE, colors=128) for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000.0 / fps), loop=0)
    return path
