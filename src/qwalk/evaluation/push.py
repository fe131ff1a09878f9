"""Push-recovery benchmark of the stabilizer (part of ``qwalk bench --push``).

:func:`push_benchmark`: the robot walks at :data:`PUSH_COMMAND`; after :data:`WARMUP_SECONDS`
plus a seeded random delay of up to one walk cycle (a random phase) the trunk gets a horizontal
force for :data:`PUSH_DURATION` through ``data.xfrc_applied``, from the front (towards −x of the
robot's heading), the back (towards +x) or the side (from the left, towards −y). A push is
survived when the robot has not fallen :data:`OBSERVE_SECONDS` after it and walks again (is
not standing in a stability-stop pause) by then. The figure per direction
is the largest impulse [N·s] survived in every one of ``trials`` seeded trials, found by raising
the impulse by :data:`~qwalk.evaluation.search.GROWTH` until a trial falls and then bisecting to
``resolution``; with the stabilizer off (the open-loop walk of the paper) and on.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np

import qwalk.evaluation.search as search
from qwalk.control import StabilizerConfig
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.errors import QwalkError
from qwalk.gait import WalkParams, WalkState
from qwalk.robots import Robot

__all__ = [
    "PUSH_COMMAND",
    "PUSH_DIRECTIONS",
    "PUSH_DURATION",
    "push_benchmark",
    "push_survived",
    "push_table",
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
START_IMPULSE = 1.0
"""First impulse tried [N·s] (Wolfgang, 6.1 kg: a velocity change of 0.16 m/s)."""
MAX_IMPULSE = 40.0
"""Upper bound of the impulse search [N·s]."""


class _PushTrial:
    """One seeded trial: walk to a random phase, push with a given impulse, watch for a fall.

    The walk up to the push is simulated again for every impulse (MuJoCo is deterministic, so
    it is the same walk): a copied controller would share state with the IK's MuJoCo data.
    """

    def __init__(self, walk: search.WalkTrial, direction: tuple[float, float]) -> None:
        self.walk, self.direction = walk, direction
        delay = np.random.default_rng(walk.seed).uniform(0.0, 1.0 / walk.params.freq)
        self.push_tick = round((WARMUP_SECONDS + delay) / walk.env.dt)
        self._trunk = walk.env.model.body(walk.robot.trunk_body).id

    def __call__(self, impulse: float) -> bool:
        """Whether the robot survives a push of ``impulse`` [N·s]."""
        env = self.walk.env
        controller, obs = self.walk.start()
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
            obs, down = self.walk.step(controller, obs)
            if down:
                xfrc[self._trunk, :] = 0.0
                return False
        # Standing in a pause is not walking: the stability stop must have let go by now.
        return controller.engine.state is not WalkState.PAUSED


def _check_directions(directions: Iterable[str]) -> None:
    for name in directions:
        if name not in PUSH_DIRECTIONS:
            raise QwalkError(f"unknown push direction {name!r}; valid: {list(PUSH_DIRECTIONS)}")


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
    robot, params = search.robot_and_params(robot, params)
    _check_directions((direction,))
    env = QuinticWalkEnv(robot)
    (walk,) = search.walk_trials([env], robot, params, stabilizer, seed, command)
    return _PushTrial(walk, PUSH_DIRECTIONS[direction])(impulse)


def push_benchmark(
    robot: str | Robot = "wolfgang",
    *,
    params: WalkParams | None = None,
    stabilizer: StabilizerConfig | None = None,
    trials: int = 20,
    directions: Iterable[str] = tuple(PUSH_DIRECTIONS),
    modes: Sequence[str] = search.MODES,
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
    robot, params = search.robot_and_params(robot, params)
    directions = tuple(directions)
    _check_directions(directions)
    configs = search.mode_configs(stabilizer, modes)
    if trials < 1 or resolution <= 0:
        raise QwalkError(f"need trials >= 1 and resolution > 0, got {trials}, {resolution}")
    start = time.perf_counter()
    env = QuinticWalkEnv(robot)
    table: dict[str, dict[str, float]] = {name: {} for name in directions}
    for name in directions:
        for mode, config in configs:
            walks = search.walk_trials([env] * trials, robot, params, config, seed, command)
            direction = PUSH_DIRECTIONS[name]
            cases: list[Callable[[float], bool]] = [_PushTrial(w, direction) for w in walks]
            best = search.largest_survived(cases, START_IMPULSE, MAX_IMPULSE, resolution)
            table[name][mode] = best
            if on_progress is not None:
                on_progress(f"push {name} stabilizer {mode}: {best:.2f} N·s")
    gains = {name: search.gain(row) for name, row in table.items()}
    return {
        "robot": robot.name,
        "command": list(command),
        "trials": trials,
        "push_duration": PUSH_DURATION,
        "resolution": resolution,
        "wall_seconds": time.perf_counter() - start,
        "impulse": table,
        "gain": {name: ratio for name, ratio in gains.items() if ratio is not None},
    }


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
        ratio = report["gain"].get(name)
        table.add_row(
            name,
            "" if off is None else f"{off:.2f}",
            "" if on is None else f"{on:.2f}",
            "" if ratio is None else f"{ratio:.2f}x",
        )
    return table
