"""``--video``: an MP4 of a simulated run, rendered offscreen while it runs.

Rendering uses MuJoCo's offscreen context; on a machine without a display set ``MUJOCO_GL=egl``
(Mesa's software EGL is enough, no GPU needed) -- :class:`VideoRecorder` sets it when unset.
Frames are taken every 1/fps of *simulated* time from a free camera looking at the robot, and
piped as raw RGB into the ffmpeg binary that the ``imageio-ffmpeg`` wheel ships (the ``video``
extra: no system package needed), encoded as H.264.
Fast-forwarded waits (see :mod:`yori.engine.runtime.executor`) produce no frames: the video shows the
motions back to back, with the simulated time in the progress line.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import Any

from yori._optional import require
from yori.exceptions import InvalidInputError, YoriError

__all__ = ["VideoError", "VideoRecorder"]


class VideoError(YoriError):
    """The run cannot be rendered (no offscreen GL)."""


class VideoRecorder:
    """An executor observer: ``recorder(rt)`` every tick; ``close()`` finishes the file."""

    def __init__(
        self, path: str | Path, fps: int = 30, width: int = 640, height: int = 480
    ) -> None:
        self.path = Path(path)
        if self.path.suffix.lower() != ".mp4":
            raise InvalidInputError(
                f"--video {self.path}: the video is written as MP4 (use a .mp4 path)"
            )
        self.fps, self.width, self.height = fps, width, height
        self.frames = 0
        self._next = 0.0
        self._renderer: Any = None
        self._writer: Any = None
        self._camera: Any = None

    def _open(self, sim: Any) -> None:
        os.environ.setdefault("MUJOCO_GL", "egl")
        mujoco = require("mujoco")
        ffmpeg = require("imageio_ffmpeg").get_ffmpeg_exe()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._renderer = mujoco.Renderer(sim.model, self.height, self.width)
        except Exception as exc:  # no GL platform: say what to set
            raise VideoError(
                f"--video: offscreen rendering failed ({exc}); set MUJOCO_GL=egl (or osmesa with "
                "libosmesa6 installed) before starting yori-cli"
            ) from exc
        cam = mujoco.MjvCamera()
        cam.lookat[:] = (0.2, 0.0, 1.0)
        cam.distance, cam.azimuth, cam.elevation = 2.6, 200.0, -30.0
        self._camera = cam
        # raw RGB frames into ffmpeg's stdin, H.264 out (closing stdin ends the file cleanly)
        self._writer = subprocess.Popen(
            [ffmpeg, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
             "-s", f"{self.width}x{self.height}", "-r", str(self.fps), "-i", "-",
             "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "23", str(self.path)],
            stdin=subprocess.PIPE,
        )  # fmt: skip

    def __call__(self, rt: Any) -> None:
        sim = rt.cell
        if sim is None or rt.t + 1e-9 < self._next:
            return
        if self._renderer is None:
            self._open(sim)
        self._renderer.update_scene(sim.data, camera=self._camera)
        stdin = self._writer.stdin
        if stdin is not None:
            stdin.write(self._renderer.render().tobytes())
        self.frames += 1
        self._next = rt.t + 1.0 / self.fps

    def close(self) -> None:
        if self._writer is not None:
            if self._writer.stdin is not None:
                self._writer.stdin.close()
            if self._writer.wait(timeout=60) != 0:
                raise VideoError(f"--video: ffmpeg failed writing {self.path}")
        if self._renderer is not None:
            self._renderer.close()
        self._writer = self._renderer = None
