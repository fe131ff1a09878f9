"""Push-recovery and rough-ground benchmarks of the stabilizer, and a PID gain search.

What ``qwalk bench --push`` and ``qwalk tune-pid`` run. Each benchmark measures one figure with
the stabilizer off (the open-loop walk of the paper) and on:

- :func:`push_benchmark`: the robot walks at :data:`PUSH_COMMAND`; after :data:`WARMUP_SECONDS`
  plus a seeded random delay of up to one walk cycle (a random phase) the trunk gets a horizontal
  force for :data:`PUSH_DURATION` through ``data.xfrc_applied``, from the front (towards −x of the
  robot's heading), the back (towards +x) or the side (from the left, towards −y). A push is
  survived when the robot has not fallen :data:`OBSERVE_SECONDS` after it and walks again (is
  not standing in a stability-stop pause) by then. The figure per direction
  is the largest impulse [N·s] survived in every one of ``trials`` seeded trials, found by raising
  the impulse by :data:`GROWTH` until a trial falls and then bisecting to ``resolution``.
- :func:`rough_ground_benchmark`: the robot walks for ``seconds`` over a seeded MuJoCo height
  field of grass with bumps (:func:`grass_heightfield`); the figure is the largest bump height [m]
  walked without a fall in every trial, found the same way.
- :func:`tune_pid`: a small grid search of the P and D gains of one mode, pitch then roll, by
  push survival.

Every random choice is seeded: the same arguments give the same numbers.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import mujoco
import numpy as np

from qwalk.control.controller import WalkController
from qwalk.control.stabilizer import StabilizerConfig
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.errors import QwalkError
from qwalk.gait.engine import WalkState
from qwalk.gait.params import WalkParams
from qwalk.robots.robot import Robot, load_robot
from qwalk.terrain import GRASS, Terrain, add_to_spec

__all__ = [
    "AXIS_DIRECTIONS",
    "GAIN_GRIDS",
    "PUSH_DIRECTIONS",
    "grass_heightfield",
    "make_heightfield_model",
    "push_benchmark",
    "push_survived",
    "push_table",
    "rough_ground_benchmark",
    "rough_ground_table",
    "tune_pid",
]

PUSH_COMMAND = (0.2, 0.0, 0.0)
"""Walking command of the benchmarks (vx [m/s], vy [m/s], wz [rad/s])."""
PUSH_DIRECTIONS: dict[str, tuple[float, float]] = {
    "front": (-1.0, 0.0),
    "back": (1.0, 0.0),
    "side": (0.0, -1.0),
}
"""Unit force direction (x, y) in the robot's heading frame per push origin."""
PUSH_DURATION = 0.1
"""How long the push force acts [s]; the impulse is force × duration."""
WARMUP_SECONDS = 2.0
"""Walking before the earliest push [s]: the start-up steps are over."""
OBSERVE_SECONDS = 3.0
"""A push is survived if the robot has not fallen this long after it [s]."""
GROWTH = 1.5
"""Factor by which the impulse (bump height) rises until the first fall."""
START_IMPULSE = 1.0
"""First impulse tried [N·s] (Wolfgang, 6.1 kg: a velocity change of 0.16 m/s)."""
MAX_IMPULSE = 40.0
"""Upper bound of the impulse search [N·s]."""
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
_MODES = ("off", "on")


def _robot(robot: str | Robot) -> Robot:
    return robot if isinstance(robot, Robot) else load_robot(robot)


def _search(
    survives: Callable[[float], bool], start: float, limit: float, resolution: float
) -> float:
    """The largest value in (0, limit] for which ``survives`` holds, assuming monotonicity.

    Raises the value by :data:`GROWTH` from ``start`` until it fails, then bisects to
    ``resolution``; 0 if ``start`` already fails (then bisects below it).
    """
    lo, value = 0.0, start
    while True:
        if not survives(value):
            hi = value
            break
        lo = value
        if value >= limit:
            return lo
        value = min(limit, value * GROWTH)
    while hi - lo > resolution:
        middle = 0.5 * (lo + hi)
        if survives(middle):
            lo = middle
        else:
            hi = middle
    return lo


def _all_survive(trials: list[Callable[[float], bool]]) -> Callable[[float], bool]:
    """``value -> all(trial(value))``, trying the trial that failed last first."""

    def survives(value: float) -> bool:
        for index, trial in enumerate(trials):
            if not trial(value):
                trials.insert(0, trials.pop(index))
                return False
        return True

    return survives


def _config(stabilizer: StabilizerConfig | None, mode: str) -> StabilizerConfig | None:
    return None if mode == "off" else (stabilizer or StabilizerConfig())


# --- pushes -------------------------------------------------------------------------------------


class _PushTrial:
    """One seeded trial: walk to a random phase, push with a given impulse, watch for a fall.

    The walk up to the push is simulated again for every impulse (MuJoCo is deterministic, so
    it is the same walk): a copied controller would share state with the IK's MuJoCo data.
    """

    def __init__(
        self,
        env: QuinticWalkEnv,
        robot: Robot,
        params: WalkParams,
        stabilizer: StabilizerConfig | None,
        direction: tuple[float, float],
        seed: int,
        command: tuple[float, float, float],
    ) -> None:
        self.env, self.robot, self.params = env, robot, params
        self.stabilizer, self.direction, self.seed, self.command = (
            stabilizer,
            direction,
            seed,
            command,
        )
        delay = np.random.default_rng(seed).uniform(0.0, 1.0 / params.freq)
        self.push_tick = round((WARMUP_SECONDS + delay) / env.dt)
        self._trunk = env.model.body(robot.trunk_body).id

    def __call__(self, impulse: float) -> bool:
        """Whether the robot survives a push of ``impulse`` [N·s]."""
        env = self.env
        controller = WalkController(
            self.robot, self.params, control_dt=env.dt, stabilizer=self.stabilizer
        )
        obs, _ = env.reset(seed=self.seed, options={"command": self.command, "params": self.params})
        push_ticks = max(1, round(PUSH_DURATION / env.dt))
        force = impulse / (push_ticks * env.dt)
        end = self.push_tick + push_ticks + round(OBSERVE_SECONDS / env.dt)
        xfrc = env.data.xfrc_applied
        for tick in range(end):
            if tick == self.push_tick:
                yaw = env.base_rpy[2]
                dx, dy = self.direction
                xfrc[self._trunk, 0] = force * (math.cos(yaw) * dx - math.sin(yaw) * dy)
                xfrc[self._trunk, 1] = force * (math.sin(yaw) * dx + math.cos(yaw) * dy)
            elif tick == self.push_tick + push_ticks:
                xfrc[self._trunk, :] = 0.0
            obs, _, fell, _, _ = env.step(controller.act(obs))
            if fell or not np.isfinite(env.data.qpos).all():
                xfrc[self._trunk, :] = 0.0
                return False
        # Standing in a pause is not walking: the stability stop must have let go by now.
        return controller.engine.state is not WalkState.PAUSED


def push_survived(
    robot: str | Robot = "wolfgang",
    impulse: float = 5.0,
    direction: str = "side",
    *,
    stabilizer: StabilizerConfig | None = None,
    params: WalkParams | None = None,
    seed: int = 0,
    command: tuple[float, float, float] = PUSH_COMMAND,
) -> bool:
    """Whether one seeded push of ``impulse`` [N·s] from ``direction`` is survived."""
    robot = _robot(robot)
    if direction not in PUSH_DIRECTIONS:
        raise QwalkError(f"unknown push direction {direction!r}; valid: {list(PUSH_DIRECTIONS)}")
    params = robot.default_params if params is None else params
    env = QuinticWalkEnv(robot)
    trial = _PushTrial(env, robot, params, stabilizer, PUSH_DIRECTIONS[direction], seed, command)
    return trial(impulse)


def push_benchmark(
    robot: str | Robot = "wolfgang",
    *,
    params: WalkParams | None = None,
    stabilizer: StabilizerConfig | None = None,
    trials: int = 20,
    directions: Iterable[str] = tuple(PUSH_DIRECTIONS),
    modes: Sequence[str] = _MODES,
    seed: int = 0,
    resolution: float = 0.1,
    command: tuple[float, float, float] = PUSH_COMMAND,
    on_progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """The largest impulse survived in every trial, per direction, stabilizer off and on.

    Args:
        robot: the robot (Wolfgang by default).
        params: walk parameters (default: the robot's).
        stabilizer: the config of mode ``"on"`` (default: ``StabilizerConfig()``).
        trials: seeded trials per direction and mode (seeds ``seed .. seed + trials - 1``).
        directions: a subset of :data:`PUSH_DIRECTIONS`.
        modes: a subset of ``("off", "on")``.
        seed: first seed.
        resolution: bisection resolution [N·s].
        command: walking command during the trials.
        on_progress: called with a line of text after each direction and mode.

    Returns:
        ``{"robot", "command", "trials", "push_duration", "resolution", "wall_seconds",
        "impulse": {direction: {mode: N·s}}, "gain": {direction: on / off}}``.
    """
    robot = _robot(robot)
    params = robot.default_params if params is None else params
    directions = tuple(directions)
    for name in directions:
        if name not in PUSH_DIRECTIONS:
            raise QwalkError(f"unknown push direction {name!r}; valid: {list(PUSH_DIRECTIONS)}")
    for mode in modes:
        if mode not in _MODES:
            raise QwalkError(f"unknown mode {mode!r}; valid: {list(_MODES)}")
    if trials < 1 or resolution <= 0:
        raise QwalkError(f"need trials >= 1 and resolution > 0, got {trials}, {resolution}")
    start = time.perf_counter()
    env = QuinticWalkEnv(robot)
    table: dict[str, dict[str, float]] = {}
    for name in directions:
        table[name] = {}
        for mode in modes:
            config = _config(stabilizer, mode)
            cases: list[Callable[[float], bool]] = [
                _PushTrial(env, robot, params, config, PUSH_DIRECTIONS[name], seed + k, command)
                for k in range(trials)
            ]
            best = _search(_all_survive(cases), START_IMPULSE, MAX_IMPULSE, resolution)
            table[name][mode] = best
            if on_progress is not None:
                on_progress(f"push {name} stabilizer {mode}: {best:.2f} N·s")
    return {
        "robot": robot.name,
        "command": list(command),
        "trials": trials,
        "push_duration": PUSH_DURATION,
        "resolution": resolution,
        "wall_seconds": time.perf_counter() - start,
        "impulse": table,
        "gain": {
            name: (row["on"] / row["off"] if row.get("off") else math.inf)
            for name, row in table.items()
            if "on" in row and "off" in row
        },
    }


# --- rough ground --------------------------------------------------------------------------------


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
    robot = _robot(robot)
    spec = robot.make_spec()
    add_to_spec(spec, terrain)
    floor = spec.geom("floor")
    floor.contype = 0
    floor.conaffinity = 0
    (x0, x1), (y0, y1) = FIELD_EXTENT
    nrow, ncol = heights.shape
    spec.add_hfield(
        name="grass_field",
        size=[0.5 * (x1 - x0), 0.5 * (y1 - y0), max(bump_height, 1e-6), FIELD_BASE],
        nrow=nrow,
        ncol=ncol,
        userdata=np.asarray(heights, dtype=float).ravel().tolist(),
    )
    spec.worldbody.add_geom(
        name="grass_field",
        type=mujoco.mjtGeom.mjGEOM_HFIELD,
        hfieldname="grass_field",
        pos=[0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0],
        contype=1,
        conaffinity=3,
        condim=terrain.condim,
        priority=terrain.priority,
        friction=list(terrain.friction),
        solref=list(terrain.solref),
        solimp=list(terrain.solimp),
        material=f"{terrain.name}_material",
    )
    return spec.compile()


def _walk_survives(
    env: QuinticWalkEnv,
    robot: Robot,
    params: WalkParams,
    stabilizer: StabilizerConfig | None,
    seed: int,
    seconds: float,
    command: tuple[float, float, float],
) -> bool:
    controller = WalkController(robot, params, control_dt=env.dt, stabilizer=stabilizer)
    obs, _ = env.reset(seed=seed, options={"command": command, "params": params})
    for _ in range(round(seconds / env.dt)):
        obs, _, fell, _, _ = env.step(controller.act(obs))
        if fell or not np.isfinite(env.data.qpos).all():
            return False
    return True


def rough_ground_benchmark(
    robot: str | Robot = "wolfgang",
    *,
    params: WalkParams | None = None,
    stabilizer: StabilizerConfig | None = None,
    trials: int = 3,
    seconds: float = 10.0,
    modes: Sequence[str] = _MODES,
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
    robot = _robot(robot)
    params = robot.default_params if params is None else params
    if trials < 1 or seconds <= 0 or resolution <= 0:
        raise QwalkError(
            f"need trials >= 1, seconds > 0, resolution > 0; got {trials}, {seconds}, {resolution}"
        )
    start = time.perf_counter()
    envs = [
        QuinticWalkEnv(robot, model=make_heightfield_model(robot, grass_heightfield(seed + k), 0.0))
        for k in range(trials)
    ]
    table: dict[str, float] = {}
    for mode in modes:
        if mode not in _MODES:
            raise QwalkError(f"unknown mode {mode!r}; valid: {list(_MODES)}")
        config = _config(stabilizer, mode)

        def case(
            env: QuinticWalkEnv, k: int, config: StabilizerConfig | None = config
        ) -> Callable[[float], bool]:
            def survives(height: float) -> bool:
                env.model.hfield_size[0, 2] = max(height, 1e-6)
                return _walk_survives(env, robot, params, config, seed + k, seconds, command)

            return survives

        cases = [case(env, k) for k, env in enumerate(envs)]
        table[mode] = _search(_all_survive(cases), START_BUMP, MAX_BUMP, resolution)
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
        "gain": (table["on"] / table["off"] if table.get("off") else math.inf)
        if "on" in table and "off" in table
        else None,
    }


# --- PID tuning ----------------------------------------------------------------------------------


AXIS_DIRECTIONS: dict[str, tuple[str, ...]] = {"pitch": ("front", "back"), "roll": ("side",)}
"""The push directions that score the gains of each PID axis in :func:`tune_pid`."""
GAIN_GRIDS: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {
    "translation": ((0.0, 0.05, 0.1, 0.2), (0.0, 0.005, 0.01, 0.02)),
    "orientation": ((0.0, 0.25, 0.5, 1.0), (0.0, 0.025, 0.05, 0.1)),
}
"""Default (P values, D values) of :func:`tune_pid` per mode [m/rad, m·s/rad or rad/rad, s]."""
ORIENTATION_OUTPUT_LIMIT = 0.3
"""Output limit of :func:`tune_pid` in orientation mode without a ``base`` config [rad]."""


def tune_pid(
    robot: str | Robot = "wolfgang",
    *,
    params: WalkParams | None = None,
    base: StabilizerConfig | None = None,
    mode: str = "translation",
    p_values: Sequence[float] | None = None,
    d_values: Sequence[float] | None = None,
    trials: int = 3,
    seed: int = 100,
    resolution: float = 0.15,
    on_progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """A grid search of the P and D gains, one axis after the other, by push survival.

    First the pitch gains: every ``(p, d)`` of the grid is scored by the sum of the largest
    impulses survived from the front and the back (:data:`AXIS_DIRECTIONS`) in ``trials`` seeded
    trials; then the roll gains likewise from the side, with the best pitch gains in place. The
    seeds start at ``seed``, apart from the benchmark's, so that the benchmark is not tuned on its
    own trials. The other parts of ``base`` (phase reset, stability stop, I gains, output limit)
    stay as they are. ``p_values`` and ``d_values`` default to :data:`GAIN_GRIDS` of the mode.

    Returns:
        ``{"mode", "grid": {axis: [{"p", "d", "score", "impulse": {direction: N·s}}]},
        "best": {axis: {"p", "d", "score"}}, "config": the tuned StabilizerConfig as a dict,
        "wall_seconds"}``.
    """
    if mode not in GAIN_GRIDS:
        raise QwalkError(f"unknown PID mode {mode!r}; valid: {list(GAIN_GRIDS)}")
    if trials < 1:
        raise QwalkError(f"need trials >= 1, got {trials}")
    p_values = GAIN_GRIDS[mode][0] if p_values is None else tuple(p_values)
    d_values = GAIN_GRIDS[mode][1] if d_values is None else tuple(d_values)
    robot = _robot(robot)
    config = (base or StabilizerConfig()).replace({"pid.active": True, "pid.mode": mode})
    if mode == "orientation" and base is None:
        limit = ORIENTATION_OUTPUT_LIMIT
        config = config.replace({"pid.pitch.limit": limit, "pid.roll.limit": limit})
    start = time.perf_counter()
    grids: dict[str, list[dict[str, Any]]] = {}
    best: dict[str, dict[str, float]] = {}
    for axis, directions in AXIS_DIRECTIONS.items():
        rows = []
        for p, d in itertools.product(p_values, d_values):
            candidate = config.replace({f"pid.{axis}.p": p, f"pid.{axis}.d": d})
            result = push_benchmark(
                robot,
                params=params,
                stabilizer=candidate,
                trials=trials,
                directions=directions,
                modes=("on",),
                seed=seed,
                resolution=resolution,
            )
            impulse = {name: row["on"] for name, row in result["impulse"].items()}
            rows.append({"p": p, "d": d, "score": sum(impulse.values()), "impulse": impulse})
            if on_progress is not None:
                figures = ", ".join(f"{k} {v:.2f} N·s" for k, v in impulse.items())
                on_progress(f"{mode} {axis} p={p:g} d={d:g}: {figures}")
        top = max(rows, key=lambda row: row["score"])
        grids[axis] = rows
        best[axis] = {"p": top["p"], "d": top["d"], "score": top["score"]}
        config = config.replace({f"pid.{axis}.p": top["p"], f"pid.{axis}.d": top["d"]})
    return {
        "mode": mode,
        "grid": grids,
        "best": best,
        "config": config.to_dict(),
        "wall_seconds": time.perf_counter() - start,
    }


# --- tables --------------------------------------------------------------------------------------


def push_table(report: dict[str, Any]):  # type: ignore[no-untyped-def]
    """A ``rich`` table of a :func:`push_benchmark` report: impulse off / on and gain per
    direction."""
    from rich.table import Table

    table = Table(
        title=f"push recovery, {report['robot']} at {report['command'][0]:g} m/s "
        f"({report['trials']} trials, {report['push_duration'] * 1000:.0f} ms pushes)"
    )
    for column in ("push from", "off [N·s]", "on [N·s]", "gain"):
        table.add_column(column, justify="left" if column == "push from" else "right")
    for name, row in report["impulse"].items():
        off, on = row.get("off"), row.get("on")
        gain = report["gain"].get(name)
        table.add_row(
            name,
            "" if off is None else f"{off:.2f}",
            "" if on is None else f"{on:.2f}",
            "" if gain is None else f"{gain:.2f}x",
        )
    return table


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
