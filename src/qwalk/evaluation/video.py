"""The video of a walk: frame size, camera, and the command and achieved speed drawn on each frame.

What ``qwalk walk --video`` writes. The frames come from ``QuinticWalkEnv.render`` (the field lines
of :mod:`qwalk.field` on the grass, the camera of :data:`~qwalk.envs.quintic_walk.CAMERAS`). The
overlay is drawn onto the numpy frame with Pillow, which the ``video`` extra brings with imageio:
the Python ``mujoco.Renderer`` reads the pixels in the same call that renders, so MuJoCo's own
``mjr_overlay`` has no place to go.
"""

from __future__ import annotations

import functools
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from qwalk.envs.quintic_walk import CAMERAS
from qwalk.errors import QwalkError
from qwalk.geometry import to_heading

__all__ = [
    "SPEED_WINDOW",
    "VIDEO_FPS",
    "SpeedMeter",
    "VideoOptions",
    "draw_overlay",
    "overlay_lines",
]

VIDEO_FPS = 25.0
"""Frame rate of the MP4 [Hz]; a frame is rendered every round(control_hz / VIDEO_FPS) ticks."""
SPEED_WINDOW = 1.0
"""Span over which the overlay's achieved speed is averaged [s]: about two steps, so that the
trunk's sway within a step averages out."""
TEXT_LINES_PER_FRAME = 24
"""Font size as a fraction of the frame height: 20 px at 480 px."""
TEXT_MARGIN = 8
"""Distance of the overlay text from the frame's top left corner [px]."""
_TEXT_RGB = (255, 255, 255)
_SHADOW_RGB = (0, 0, 0)


@dataclass(frozen=True, kw_only=True)
class VideoOptions:
    """Where and how to film a walk.

    Attributes:
        path: The MP4 to write.
        width: Frame width [px].
        height: Frame height [px].
        camera: One of :data:`~qwalk.envs.quintic_walk.CAMERAS`.
        overlay: Draw the command and the achieved speed on each frame.
    """

    path: str | Path
    width: int = 640
    height: int = 480
    camera: str = "track"
    overlay: bool = False

    def __post_init__(self) -> None:
        if self.width < 1 or self.height < 1:
            raise QwalkError(f"video size must be positive, got {self.width} x {self.height}")
        if self.camera not in CAMERAS:
            raise QwalkError(f"camera must be one of {list(CAMERAS)}, got {self.camera!r}")

    def writer(self):  # type: ignore[no-untyped-def]
        """An imageio MP4 writer at :data:`VIDEO_FPS`; a clear error without the ``video``
        extra."""
        try:
            import imageio.v2 as imageio
        except ImportError as error:
            raise QwalkError("--video needs imageio: pip install 'qwalk[video]'") from error
        return imageio.get_writer(str(self.path), fps=VIDEO_FPS, macro_block_size=1)


class SpeedMeter:
    """The trunk's achieved velocity over the last :data:`SPEED_WINDOW`, from sampled poses.

    ``add`` takes the trunk's world position and unwrapped yaw at a time; ``velocity`` is the
    displacement over the window turned into the current heading frame (x forward, y left).
    """

    def __init__(self, window: float = SPEED_WINDOW) -> None:
        self.window = window
        self._samples: deque[tuple[float, float, float, float]] = deque()

    def add(self, time: float, x: float, y: float, yaw: float) -> None:
        """A sample at ``time`` [s]: position (x, y) [m] in the world, unwrapped yaw [rad]."""
        self._samples.append((time, x, y, yaw))
        while self._samples[-1][0] - self._samples[0][0] > self.window:
            self._samples.popleft()

    def velocity(self) -> tuple[float, float, float]:
        """(vx [m/s], vy [m/s], wz [rad/s]) over the samples held; zeros before two samples."""
        if len(self._samples) < 2:
            return 0.0, 0.0, 0.0
        (t0, x0, y0, yaw0), (t1, x1, y1, yaw1) = self._samples[0], self._samples[-1]
        span = t1 - t0
        forward, left = to_heading((x1 - x0) / span, (y1 - y0) / span, yaw1)
        return forward, left, (yaw1 - yaw0) / span


def overlay_lines(
    command: np.ndarray, achieved: tuple[float, float, float], sim_time: float
) -> list[str]:
    """The overlay's text: the command (vx, vy, wz), the achieved speed and the time."""
    vx, vy, wz = (float(c) for c in command)
    ax, ay, az = achieved
    return [
        f"command  vx {vx:+.2f}  vy {vy:+.2f} m/s  wz {wz:+.2f} rad/s",
        f"achieved vx {ax:+.2f}  vy {ay:+.2f} m/s  wz {az:+.2f} rad/s",
        f"t {sim_time:5.2f} s",
    ]


def draw_overlay(frame: np.ndarray, lines: list[str]) -> np.ndarray:
    """``frame`` (height, width, 3) uint8 with ``lines`` written in its top left corner, white
    on a one-pixel black shadow so that it reads on grass and on white lines alike."""
    from PIL import Image, ImageDraw

    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    size = max(8, frame.shape[0] // TEXT_LINES_PER_FRAME)
    font = _font(size)
    text = "\n".join(lines)
    draw.multiline_text((TEXT_MARGIN + 1, TEXT_MARGIN + 1), text, fill=_SHADOW_RGB, font=font)
    draw.multiline_text((TEXT_MARGIN, TEXT_MARGIN), text, fill=_TEXT_RGB, font=font)
    return np.asarray(image)


@functools.cache
def _font(size: int) -> Any:
    """Pillow's own scalable font at ``size`` px (no font file on the system needed)."""
    from PIL import ImageFont

    return ImageFont.load_default(size=size)
