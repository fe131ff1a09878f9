"""The field on the floor: its lines in the texture, and a physics untouched by it."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from qwalk.field import KIDSIZE, PIXELS_PER_METRE, field_texture
from qwalk.robots import load_robot
from qwalk.robots.build import compile_spec
from qwalk.terrain import GRASS, add_to_spec

NEAR_WHITE = 220
"""Every channel of a line texel is above this; grass stays far below it in red and blue."""
VISUAL_PREFIXES = ("tex_", "mat_", "name_", "names", "ntex", "nmat", "nnames", "npaths")
"""Model arrays the field may change: textures, materials and the name tables."""
STEPS = 500
"""Physics steps compared bit for bit (1 s: the robot, dropped from 0.5 m without control, lands
on the floor and falls over)."""


def _texel(x: float, y: float) -> np.ndarray:
    """The texel at (x, y) [m] from the centre mark."""
    pixels = field_texture(GRASS.rgba[:3])
    extent_x, extent_y = KIDSIZE.extent
    col = int((x + 0.5 * extent_x) * PIXELS_PER_METRE)
    row = int((y + 0.5 * extent_y) * PIXELS_PER_METRE)
    return pixels[row, col]


def test_the_texture_covers_the_field_and_its_border_at_its_resolution() -> None:
    pixels = field_texture(GRASS.rgba[:3])
    assert pixels.shape == (8 * PIXELS_PER_METRE, 11 * PIXELS_PER_METRE, 3)
    assert pixels.dtype == np.uint8 and not pixels.flags.writeable


@pytest.mark.parametrize(
    "where",
    [
        (0.0, 1.0),  # halfway line
        (0.75, 0.0),  # centre circle
        (0.0, 0.0),  # centre mark
        (4.5, 1.0),  # goal line
        (1.0, 3.0),  # touch line
        (3.5, 1.0),  # goal area
        (2.5, 2.0),  # penalty area
        (3.0, 0.0),  # penalty mark
    ],
)
def test_the_lines_are_white(where: tuple[float, float]) -> None:
    assert (_texel(*where) > NEAR_WHITE).all()


@pytest.mark.parametrize("where", [(0.4, 0.4), (2.0, -2.0), (-4.0, 2.0), (5.0, 3.5)])
def test_the_grass_is_green(where: tuple[float, float]) -> None:
    red, green, blue = _texel(*where).astype(int)
    assert green > red + 50 and green > blue + 50


def _plain_floor_model() -> mujoco.MjModel:
    """Wolfgang on the grass as before the field: the floor's material plain green, no texture."""
    robot = load_robot("wolfgang")
    spec = add_to_spec(robot.make_spec())
    material = spec.material(f"{GRASS.name}_material")
    spec.delete(spec.texture(material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB]))
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = ""
    material.rgba = list(GRASS.rgba)
    return compile_spec(spec, robot.name)


def _physics_arrays(model: mujoco.MjModel) -> dict[str, np.ndarray]:
    return {
        name: getattr(model, name)
        for name in dir(model)
        if not name.startswith(("_", *VISUAL_PREFIXES))
        and isinstance(getattr(model, name), np.ndarray)
    }


def test_the_field_changes_no_physics_array_and_no_step() -> None:
    robot = load_robot("wolfgang")
    spec = add_to_spec(robot.make_spec())
    field, plain = compile_spec(spec, robot.name), _plain_floor_model()
    assert field.ntex == plain.ntex + 1
    plain_arrays = _physics_arrays(plain)
    for name, array in _physics_arrays(field).items():
        assert np.array_equal(array, plain_arrays[name]), name
    runs = []
    for model in (field, plain):
        data = mujoco.MjData(model)
        data.qpos[2] = 0.5
        mujoco.mj_step(model, data, nstep=STEPS)
        assert data.ncon > 0  # on the floor
        runs.append(data.qpos.copy())
    assert runs[0].tobytes() == runs[1].tobytes()
