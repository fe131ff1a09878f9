"""The look of the floor: a RoboCup Humanoid KidSize field drawn into a texture.

Only the picture changes: the texture and its material are visual properties that MuJoCo's physics
never reads, so a model with the field walks bit for bit as one with a plain green floor (checked
by ``tests/test_field.py``), and the robot fingerprint, taken of the robot alone, does not see it.

The lines are those of the KidSize field of the RoboCup Humanoid League rules (2020 on; the field
of the HLVS): :data:`KIDSIZE` holds the figures. The texture covers the field and its border
strip, 11 x 8 m, centred on the world origin, so a robot starts on the centre mark facing the
+x goal; it repeats beyond that (the plane is infinite), as a row of fields would. The grass has
mown stripes 0.5 m wide across the field and a seeded grain, so that the ground moves in a
video wherever the camera looks.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import mujoco
import numpy as np

__all__ = ["KIDSIZE", "FieldLines", "add_field_material", "field_texture"]

PIXELS_PER_METRE = 50
"""Texture resolution [px/m]: a 5 cm line is 2.5 px wide, sharp from the robots' camera
distances (2 robot heights) at 640 x 480."""
STRIPE_CONTRAST = 0.08
"""Relative brightness step between neighbouring mown stripes."""
GRAIN_CONTRAST = 0.06
"""Relative brightness noise per texel (seeded): texture close to the robot's feet."""
GRAIN_SEED = 15
LINE_RGB = (0.95, 0.95, 0.95)
"""Colour of the painted lines [0-1]: near white."""


@dataclass(frozen=True, kw_only=True)
class FieldLines:
    """The figures of a field [m]; x along its length, the origin at the centre mark.

    Attributes:
        length: Between the goal lines (touch lines as long).
        width: Between the touch lines.
        border: Grass strip outside the lines, drawn on every side.
        line_width: Width of every line.
        centre_circle_diameter: Outer diameter of the centre circle.
        goal_area_length: Depth of the goal area in front of each goal line.
        goal_area_width: Its width across the field.
        penalty_area_length: Depth of the penalty area.
        penalty_area_width: Its width.
        penalty_mark_distance: From the goal line to the penalty mark.
        mark_size: Length of each bar of the cross at the centre and penalty marks.
    """

    length: float
    width: float
    border: float
    line_width: float
    centre_circle_diameter: float
    goal_area_length: float
    goal_area_width: float
    penalty_area_length: float
    penalty_area_width: float
    penalty_mark_distance: float
    mark_size: float

    @property
    def extent(self) -> tuple[float, float]:
        """(x, y) size of the texture: the field and its border strips [m]."""
        return self.length + 2.0 * self.border, self.width + 2.0 * self.border


KIDSIZE = FieldLines(
    length=9.0,
    width=6.0,
    border=1.0,
    line_width=0.05,
    centre_circle_diameter=1.5,
    goal_area_length=1.0,
    goal_area_width=3.0,
    penalty_area_length=2.0,
    penalty_area_width=5.0,
    penalty_mark_distance=1.5,
    mark_size=0.1,
)
"""The RoboCup Humanoid KidSize field (rule figures A-K; lines 5 cm)."""


def add_field_material(
    spec: mujoco.MjSpec,
    name: str,
    grass_rgb: tuple[float, float, float],
    field: FieldLines = KIDSIZE,
) -> None:
    """Add the texture of ``field`` on grass of mean colour ``grass_rgb`` [0-1] and a material
    ``name`` that lays it once per field extent.

    The material is white, so the texture's own colours show; ``texuniform`` makes the repeat
    count per length, so a plane of any size shows the field at its true scale.
    """
    pixels = field_texture(grass_rgb, field)
    height, width, _ = pixels.shape
    texture = spec.add_texture(
        name=f"{name}_texture",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        width=width,
        height=height,
        nchannel=3,
    )
    texture.data = pixels.tobytes()
    extent_x, extent_y = field.extent
    material = spec.add_material(
        name=name,
        rgba=[1.0, 1.0, 1.0, 1.0],
        reflectance=0.0,
        texuniform=True,
        # A uniform texture repeats ``texrepeat`` times per 2 m of a plane (measured: its texture
        # coordinates span half-sizes), so once per extent is 2 / extent.
        texrepeat=[2.0 / extent_x, 2.0 / extent_y],
    )
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = texture.name


@functools.cache
def field_texture(grass_rgb: tuple[float, float, float], field: FieldLines = KIDSIZE) -> np.ndarray:
    """(rows, cols, 3) uint8 texture of ``field`` on grass of mean colour ``grass_rgb`` [0-1]:
    rows along y, columns along x.

    The field's centre mark is the texture's centre, which MuJoCo lays on the plane's centre, the
    world origin. Read-only: the array is cached.
    """
    extent_x, extent_y = field.extent
    x, y = _texel_centres(extent_x), _texel_centres(extent_y)
    xx, yy = np.meshgrid(x, y)
    paint = _line_cover(field, xx, yy)
    stripes = np.where(np.floor(xx / 0.5) % 2 == 0, 1.0, 1.0 - STRIPE_CONTRAST)
    grain = 1.0 + GRAIN_CONTRAST * np.random.default_rng(GRAIN_SEED).uniform(-1, 1, xx.shape)
    grass = np.asarray(grass_rgb) * (stripes * grain)[..., None]
    rgb = grass + paint[..., None] * (np.asarray(LINE_RGB) - grass)
    pixels = np.round(255.0 * np.clip(rgb, 0.0, 1.0)).astype(np.uint8)
    pixels.flags.writeable = False
    return pixels


def _texel_centres(extent: float) -> np.ndarray:
    """Coordinates [m] of the texel centres across ``extent``, from the centre mark."""
    count = round(extent * PIXELS_PER_METRE)
    return (np.arange(count) + 0.5) * (extent / count) - 0.5 * extent


def _line_cover(field: FieldLines, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Share of paint in [0, 1] at the points (x, y) [m]: 1 on a line, 0 on grass, a one-texel
    ramp at the edges so that the lines are drawn without jagged steps. Each line is centred on
    its figure (the rules measure to the lines' outer edges; 2.5 cm is below what a video
    shows)."""
    half_x, half_y = 0.5 * field.length, 0.5 * field.width
    ax, ay = np.abs(x), np.abs(y)
    distances = [
        _box_outline(ax, ay, 0.0, half_x, half_y),  # touch and goal lines
        np.abs(x),  # halfway line, clipped to the field below
        np.abs(np.hypot(x, y) - 0.5 * field.centre_circle_diameter),
        _box_outline(ax, ay, half_x - field.goal_area_length, half_x, 0.5 * field.goal_area_width),
        _box_outline(
            ax, ay, half_x - field.penalty_area_length, half_x, 0.5 * field.penalty_area_width
        ),
        _cross(x, y, field.mark_size),
        _cross(ax - (half_x - field.penalty_mark_distance), y, field.mark_size),
    ]
    distances[1] = np.where(ay <= half_y, distances[1], np.inf)
    distance = np.minimum.reduce(distances)
    texel = 1.0 / PIXELS_PER_METRE
    return np.clip(0.5 + (0.5 * field.line_width - distance) / texel, 0.0, 1.0)


def _box_outline(ax: np.ndarray, ay: np.ndarray, x0: float, x1: float, half_y: float) -> np.ndarray:
    """Distance [m] to the outline of the box x0 <= |x| <= x1, |y| <= half_y, taken in the first
    quadrant (``ax``, ``ay`` are |x|, |y|); without the end at |x| = 0 when ``x0`` is 0."""
    inside_y = ay <= half_y
    inside_x = (ax >= x0) & (ax <= x1)
    to_ends = [np.abs(ax - x0), np.abs(ax - x1)] if x0 > 0 else [np.abs(ax - x1)]
    to_sides = np.where(inside_x, np.abs(ay - half_y), np.inf)
    to_ends_clipped = np.where(inside_y, np.minimum.reduce(to_ends), np.inf)
    return np.minimum(to_sides, to_ends_clipped)


def _cross(x: np.ndarray, y: np.ndarray, size: float) -> np.ndarray:
    """Distance [m] to a cross of two bars of length ``size`` centred on (0, 0)."""
    half = 0.5 * size
    along_x = np.where(np.abs(x) <= half, np.abs(y), np.inf)
    along_y = np.where(np.abs(y) <= half, np.abs(x), np.inf)
    return np.minimum(along_x, along_y)
