"""Rough-ground benchmark of the stabilizer (part of ``qwalk bench --push``).

:func:`rough_ground_benchmark`: the robot walks for ``seconds`` over a seeded MuJoCo height field
of grass with bumps (:func:`grass_heightfield`); the figure is the largest bump height [m] walked
without a fall in every trial, found the same way as the push figure (raised by
:data:`~qwalk.evaluation.search.GROWTH` until a fall, then bisected), stabilizer off and on.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import mujoco
import numpy as np

import qwalk.evaluation.search as search
from qwalk.control import StabilizerConfig
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.errors import QwalkError
from qwalk.evaluation.push import PUSH_COMMAND
from qwalk.gait import WalkParams
from qwalk.robots import Robot
from qwalk.robots.sensors import add_plausibility_sensors
from qwalk.terrain import GRASS, MIN_FIELD_HEIGHT, Terrain, add_heightfield, add_to_spec

__all__ = [
    "FIELD_EXTENT",
    "FIELD_RESOLUTION",
    "FLAT_START",
    "grass_heightfield",
    "make_heightfield_model",
    "rough_ground_benchmark",
    "rough_ground_table",
]

START_BUMP = 0.005
"""First bump height tried [m]."""
MAX_BUMP = 0.15
"""Upper bound of the bump-height search [m]."""
FIELD_EXTENT = ((-1.0, 3.5), (-1.0, 1.0))
"""(x, y) ranges of the height field [m]; the robot starts at the origin heading along +x."""
FIELD_RESOLUTION = 0.04
"""Cell size of the height field [m]."""
FLAT_START = (0.25, 0.45)
"""The field is flat for x below the first value and reaches full height at the second [m]."""
BUMP_DENSITY = 20.0
"""Bumps per square metre."""
BUMP_RADIUS = (0.05, 0.1)
"""Range of the bumps' Gaussian radius (standard deviation) [m]."""
GRASS_ROUGHNESS = 0.15
"""Amplitude of the per-cell grass noise relative to the bump height."""
FIELD_BASE = 0.05
"""Thickness of the height field below z = 0 [m]."""


def grass_heightfield(seed: int = 0) -> np.ndarray:
    """(nrow, ncol) heights in [0, 1] of seeded grass with bumps over :data:`FIELD_EXTENT`.

    :data:`BUMP_DENSITY` Gaussian bumps per m² of radius in :data:`BUMP_RADIUS` and random
    amplitude, plus per-cell grass noise of :data:`GRASS_ROUGHNESS`, normalised to a maximum of 1
    and faded to 0 over :data:`FLAT_START` so that the robot starts on flat ground. Rows run
    along y, columns along x (MuJoCo's layout).
    """
    rng = np.random.default_rng(seed)
    (x0, x1), (y0, y1) = FIELD_EXTENT
    xs = np.arange(x0, x1 + 0.5 * FIELD_RESOLUTION, FIELD_RESOLUTION)
    ys = np.arange(y0, y1 + 0.5 * FIELD_RESOLUTION, FIELD_RESOLUTION)
    gx, gy = np.meshgrid(xs, ys)
    heights = np.zeros_like(gx)
    count = rng.poisson(BUMP_DENSITY * (x1 - x0) * (y1 - y0))
    centres_x = rng.uniform(x0, x1, count)
    centres_y = rng.uniform(y0, y1, count)
    radii = rng.uniform(*BUMP_RADIUS, count)
    amplitudes = rng.uniform(0.3, 1.0, count)
    for cx, cy, radius, amplitude in zip(centres_x, centres_y, radii, amplitudes, strict=True):
        near = (np.abs(gx - cx) < 3 * radius) & (np.abs(gy - cy) < 3 * radius)
        blob = amplitude * np.exp(-((gx[near] - cx) ** 2 + (gy[near] - cy) ** 2) / (2 * radius**2))
        heights[near] = np.maximum(heights[near], blob)
    heights += GRASS_ROUGHNESS * rng.uniform(0.0, 1.0, heights.shape)
    fade = np.clip((gx - FLAT_START[0]) / (FLAT_START[1] - FLAT_START[0]), 0.0, 1.0)
    heights *= fade
    return heights / heights.max()


def make_heightfield_model(
    robot: str | Robot, heights: np.ndarray, bump_height: float, terrain: Terrain = GRASS
) -> mujoco.MjModel:
    """The robot on a height field over :data:`FIELD_EXTENT` instead of the flat grass.

    ``heights`` (nrow, ncol) in [0, 1] is scaled to ``bump_height`` [m] (change it later through
    ``model.hfield_size[0, 2]``). The field has the grass's contact parameters; the flat floor
    stays visible but no longer collides.
    """
    robot = search.as_robot(robot)
    spec = robot.make_spec()
    add_to_spec(spec, terrain)
    add_heightfield(
        spec, heights, extent=FIELD_EXTENT, height=bump_height, base=FIELD_BASE, terrain=terrain
    )
    add_plausibility_sensors(spec, robot.sole_sites, robot.leg_joints)
    return spec.compile()


class _FieldTrial:
    """One seeded trial: walk ``seconds`` over the height field of the trial's env."""

    def __init__(self, walk: search.WalkTrial, seconds: float) -> None:
        self.walk, self.seconds = walk, seconds

    def __call__(self, height: float) -> bool:
        """Whether the robot walks over the field with bumps of ``height`` [m] without a fall."""
        env = self.walk.env
        env.model.hfield_size[0, 2] = max(height, MIN_FIELD_HEIGHT)
        controller, obs = self.walk.start()
        for _ in range(round(self.seconds / env.dt)):
            obs, down = self.walk.step(controller, obs)
            if down:
                return False
        return True


def rough_ground_benchmark(
    robot: str | Robot = "wolfgang",
    *,
    params: WalkParams | None = None,
    stabilizer: StabilizerConfig | None = None,
    trials: int = 3,
    seconds: float = 10.0,
    modes: Sequence[str] = search.MODES,
    seed: int = 0,
    resolution: float = 0.002,
    command: tuple[float, float, float] = PUSH_COMMAND,
    on_progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """The largest bump height [m] walked ``seconds`` without a fall in every trial, off and on.

    Trial ``k`` walks over the field :func:`grass_heightfield` ``(seed + k)``.

    Returns:
        ``{"robot", "command", "trials", "seconds", "resolution", "wall_seconds",
        "bump_height": {mode: m}, "gain": on / off}``.
    """
    robot, params = search.robot_and_params(robot, params)
    if trials < 1 or seconds <= 0 or resolution <= 0:
        raise QwalkError(
            f"need trials >= 1, seconds > 0, resolution > 0; got {trials}, {seconds}, {resolution}"
        )
    configs = search.mode_configs(stabilizer, modes, robot)
    start = time.perf_counter()
    envs = [
        QuinticWalkEnv(robot, model=make_heightfield_model(robot, grass_heightfield(seed + k), 0.0))
        for k in range(trials)
    ]
    table: dict[str, float] = {}
    for mode, config in configs:
        walks = search.walk_trials(envs, robot, params, config, seed, command)
        cases: list[Callable[[float], bool]] = [_FieldTrial(walk, seconds) for walk in walks]
        table[mode] = search.largest_survived(cases, START_BUMP, MAX_BUMP, resolution)
        if on_progress is not None:
            on_progress(f"rough ground stabilizer {mode}: {table[mode] * 1000:.1f} mm")
    return {
        "robot": robot.name,
        "command": list(command),
        "trials": trials,
        "seconds": seconds,
        "resolution": resolution,
        "wall_seconds": time.perf_counter() - start,
        "bump_height": table,
        "gain": search.gain(table),
    }


def rough_ground_table(report: dict[str, Any]):  # type: ignore[no-untyped-def]
    """A ``rich`` table of a :func:`rough_ground_benchmark` report."""
    from rich.table import Table

    table = Table(
        title=f"rough ground, {report['robot']} at {report['command'][0]:g} m/s "
        f"({report['trials']} fields, {report['seconds']:g} s)"
    )
    for column in ("stabilizer", "largest bump [mm]"):
        table.add_column(column)
    for mode, height in report["bump_height"].items():
        table.add_row(mode, f"{height * 1000:.1f}")
    if report.get("gain") is not None:
        table.add_row("gain", f"{report['gain']:.2f}x")
    return table
