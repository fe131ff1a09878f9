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

That figure rests on the one trial that falls first, on a boundary that is chaotic. With
``curve_step`` the benchmark also measures the survival curve: every trial at every impulse of the
grid ``curve_step, 2 curve_step, ...`` until no trial survives, and the share surviving each. The
all-survive figure then comes from the same runs (bisected inside the grid step where the share
first drops below 1), so the two agree; the half-survive figure is the largest impulse measured
that at least half the trials survive (never below the all-survive one). The grid costs more runs
than the search alone (the report counts them: ``runs``).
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
    "push_curve_table",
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
HALF = 0.5
"""Share of surviving trials of the second figure of a curve (the median trial's impulse)."""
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
        self.runs = 0
        """Pushes simulated so far (the benchmark's cost)."""

    def __call__(self, impulse: float) -> bool:
        """Whether the robot survives a push of ``impulse`` [N·s]."""
        self.runs += 1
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
    curve_step: float | None = None,
    command: tuple[float, float, float] = PUSH_COMMAND,
    on_progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """The largest impulse survived in every trial, per direction, stabilizer off and on; with
    ``curve_step`` also the survival curves (module docstring).

    Args:
        robot: the robot (Wolfgang by default).
        params: walk parameters (default: the robot's).
        stabilizer: the config of mode ``"on"`` (default: the robot's,
            ``StabilizerConfig.for_robot``).
        trials: seeded trials per direction and mode (seeds ``seed .. seed + trials - 1``).
        directions: a subset of :data:`PUSH_DIRECTIONS`.
        modes: a subset of ``("off", "on")``.
        seed: first seed.
        resolution: bisection resolution [N·s].
        curve_step: step of the survival curves' impulse grid [N·s] (None: no curves).
        command: walking command during the trials.
        on_progress: called with a line of text after each direction and mode.

    Returns:
        ``{"robot", "command", "trials", "push_duration", "resolution", "wall_seconds",
        "impulse": {direction: {mode: N·s}}, "gain": {direction: on / off},
        "runs": {direction: {mode: pushes simulated}}}``; with ``curve_step`` also
        ``"curve_step"``, ``"curves": {direction: {mode: {"values": [N·s], "survived": [share]}}}``
        and ``"half": {direction: {mode: N·s}}`` (the largest impulse measured that at least
        :data:`HALF` of the trials survive: a grid value, or the all-survive impulse if that is
        larger).
    """
    robot, params = search.robot_and_params(robot, params)
    directions = tuple(directions)
    _check_directions(directions)
    configs = search.mode_configs(stabilizer, modes, robot)
    if trials < 1 or resolution <= 0:
        raise QwalkError(f"need trials >= 1 and resolution > 0, got {trials}, {resolution}")
    if curve_step is not None and curve_step <= 0:
        raise QwalkError(f"curve_step must be positive, got {curve_step}")
    start = time.perf_counter()
    env = QuinticWalkEnv(robot)
    figures: dict[str, dict[str, dict[str, Any]]] = {name: {} for name in directions}
    for name in directions:
        for mode, config in configs:
            walks = search.walk_trials([env] * trials, robot, params, config, seed, command)
            cases = [_PushTrial(w, PUSH_DIRECTIONS[name]) for w in walks]
            figures[name][mode] = found = _measure(cases, resolution, curve_step)
            if on_progress is not None:
                on_progress(f"push {name} stabilizer {mode}: {_progress(found)}")
    return _report(robot, command, trials, resolution, curve_step, figures, start)


def _measure(
    cases: list[_PushTrial], resolution: float, curve_step: float | None
) -> dict[str, Any]:
    """The figures of one direction and mode: ``impulse`` and ``runs``, with ``curve_step``
    also ``curve`` (a :class:`~qwalk.evaluation.search.SurvivalCurve`)."""
    trials: list[Callable[[float], bool]] = list(cases)
    if curve_step is None:
        best = search.largest_survived(trials, START_IMPULSE, MAX_IMPULSE, resolution)
        return {"impulse": best, "runs": sum(case.runs for case in cases)}
    curve = search.survival_curve(trials, curve_step, MAX_IMPULSE)
    best = search.largest_survived_on_grid(curve, trials, resolution)
    # The all-survive impulse is a measured point too, bisected past the grid's last whole value.
    half = max(curve.largest_at_least(HALF), best)
    runs = sum(case.runs for case in cases)
    return {"impulse": best, "runs": runs, "curve": curve, "half": half}


def _progress(found: dict[str, Any]) -> str:
    text = f"{found['impulse']:.2f} N·s ({found['runs']} pushes)"
    if "curve" in found:
        text += f", half survive {found['half']:.2f} N·s"
    return text


def _report(
    robot: Robot,
    command: tuple[float, float, float],
    trials: int,
    resolution: float,
    curve_step: float | None,
    figures: dict[str, dict[str, dict[str, Any]]],
    start: float,
) -> dict[str, Any]:
    """The JSON-ready report of :func:`push_benchmark` from the figures per direction and mode."""

    def per_mode(key: Callable[[dict[str, Any]], Any]) -> dict[str, dict[str, Any]]:
        return {name: {mode: key(f) for mode, f in row.items()} for name, row in figures.items()}

    table = per_mode(lambda found: found["impulse"])
    gains = {name: search.gain(row) for name, row in table.items()}
    report = {
        "robot": robot.name,
        "command": list(command),
        "trials": trials,
        "push_duration": PUSH_DURATION,
        "resolution": resolution,
        "wall_seconds": time.perf_counter() - start,
        "impulse": table,
        "gain": {name: ratio for name, ratio in gains.items() if ratio is not None},
        "runs": per_mode(lambda found: found["runs"]),
    }
    if curve_step is not None:
        report["curve_step"] = curve_step
        report["curves"] = per_mode(lambda found: found["curve"].to_dict())
        report["half"] = per_mode(lambda found: found["half"])
    return report


def push_table(report: dict[str, Any]):  # type: ignore[no-untyped-def]
    """A ``rich`` table of a :func:`push_benchmark` report: per direction the impulse all trials
    survive off / on, beside it (with curves) the impulse half survive, and the gain."""
    from rich.table import Table

    table = Table(
        title=f"push recovery, {report['robot']} at {report['command'][0]:g} m/s "
        f"({report['trials']} trials, {report['push_duration'] * 1000:.0f} ms pushes)"
    )
    halves = report.get("half")
    columns = ["push from"]
    for mode in search.MODES:
        columns += [f"{mode}: all [N·s]", f"{mode}: half [N·s]"] if halves else [f"{mode} [N·s]"]
    for column in (*columns, "gain"):
        table.add_column(column, justify="left" if column == "push from" else "right")
    for name, row in report["impulse"].items():
        cells = [name]
        for mode in search.MODES:
            cells.append(_cell(row.get(mode)))
            if halves:
                cells.append(_cell(halves[name].get(mode)))
        ratio = report["gain"].get(name)
        table.add_row(*cells, "" if ratio is None else f"{ratio:.2f}x")
    return table


def push_curve_table(report: dict[str, Any]):  # type: ignore[no-untyped-def]
    """A ``rich`` table of the survival curves of a :func:`push_benchmark` report run with
    ``curve_step``: one row per impulse of the grid, the share surviving per direction and mode
    ("·" past a curve's end, where no trial survived a smaller impulse)."""
    from rich.table import Table

    curves = report["curves"]
    table = Table(title=f"push survival, share of {report['trials']} trials")
    table.add_column("impulse [N·s]", justify="right")
    keys = [(name, mode) for name, row in curves.items() for mode in row]
    for name, mode in keys:
        table.add_column(f"{name} {mode}", justify="right")
    longest = max(len(curves[name][mode]["values"]) for name, mode in keys)
    for k in range(longest):
        cells = [f"{(k + 1) * report['curve_step']:.2f}"]
        for name, mode in keys:
            survived = curves[name][mode]["survived"]
            cells.append(f"{survived[k]:.0%}" if k < len(survived) else "·")
        table.add_row(*cells)
    return table


def _cell(value: float | None) -> str:
    return "" if value is None else f"{value:.2f}"
