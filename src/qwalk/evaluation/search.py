"""What the stabilizer benchmarks share: the trial walk, the search for the largest value survived,
and the modes.

What ``qwalk bench --push`` and ``qwalk tune-pid`` run (:mod:`qwalk.evaluation.push`,
:mod:`qwalk.evaluation.rough_ground`, :mod:`qwalk.evaluation.tuning`). Each benchmark measures one
figure with the stabilizer off (the open-loop walk of the paper) and on. Every random choice is
seeded: the same arguments give the same numbers.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from qwalk.control import StabilizerConfig, WalkController
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.errors import QwalkError
from qwalk.gait import WalkParams
from qwalk.robots import Robot, load_robot

__all__ = [
    "GROWTH",
    "MODES",
    "WalkTrial",
    "as_robot",
    "gain",
    "largest_survived",
    "mode_configs",
    "robot_and_params",
    "walk_trials",
]

GROWTH = 1.5
"""Factor by which the impulse (bump height) rises until the first fall."""
MODES = ("off", "on")
"""The stabilizer modes a benchmark compares: off (open loop) and on."""


@dataclass(frozen=True, kw_only=True)
class WalkTrial:
    """The walk of one seeded benchmark trial: env, robot, parameters, stabilizer, seed, command.

    Every evaluation of a trial starts afresh (:meth:`start`): MuJoCo is deterministic, so it is
    the same walk each time.
    """

    env: QuinticWalkEnv
    robot: Robot
    params: WalkParams
    stabilizer: StabilizerConfig | None
    seed: int
    command: tuple[float, float, float]
    """(vx [m/s], vy [m/s], wz [rad/s]) held throughout."""

    def start(self) -> tuple[WalkController, dict[str, Any]]:
        """A new controller, and the observation of the env reset with the seed and command."""
        env, params = self.env, self.params
        controller = WalkController(
            self.robot, params, control_dt=env.dt, stabilizer=self.stabilizer
        )
        obs, _ = env.reset(seed=self.seed, options={"command": self.command, "params": params})
        return controller, obs

    def step(self, controller: WalkController, obs: dict[str, Any]) -> tuple[dict[str, Any], bool]:
        """One tick of ``controller`` from ``obs``: (new observation, fell or diverged)."""
        obs, _, fell, _, _ = self.env.step(controller.act(obs))
        return obs, fell or not np.isfinite(self.env.data.qpos).all()


def walk_trials(
    envs: Sequence[QuinticWalkEnv],
    robot: Robot,
    params: WalkParams,
    stabilizer: StabilizerConfig | None,
    seed: int,
    command: tuple[float, float, float],
) -> list[WalkTrial]:
    """One trial per env: trial ``k`` walks in ``envs[k]`` with seed ``seed + k``."""
    return [
        WalkTrial(
            env=env,
            robot=robot,
            params=params,
            stabilizer=stabilizer,
            seed=seed + k,
            command=command,
        )
        for k, env in enumerate(envs)
    ]


def as_robot(robot: str | Robot) -> Robot:
    """``robot`` itself, or the robot of a built-in name or a file path."""
    return robot if isinstance(robot, Robot) else load_robot(robot)


def robot_and_params(robot: str | Robot, params: WalkParams | None) -> tuple[Robot, WalkParams]:
    """:func:`as_robot` and ``params`` or, if None, the robot's default parameters."""
    robot = as_robot(robot)
    return robot, robot.default_params if params is None else params


def mode_configs(
    stabilizer: StabilizerConfig | None, modes: Sequence[str]
) -> list[tuple[str, StabilizerConfig | None]]:
    """(mode, config) per mode: None (open loop) for ``"off"``, ``stabilizer`` or the default
    config for ``"on"``; a QwalkError names the first mode that is not in :data:`MODES`."""
    for mode in modes:
        if mode not in MODES:
            raise QwalkError(f"unknown mode {mode!r}; valid: {list(MODES)}")
    return [(mode, None if mode == "off" else (stabilizer or StabilizerConfig())) for mode in modes]


def gain(row: dict[str, float]) -> float | None:
    """``on / off`` of a row of figures per mode (inf if off is 0; None without both modes)."""
    if "on" not in row or "off" not in row:
        return None
    return row["on"] / row["off"] if row.get("off") else math.inf


def largest_survived(
    trials: list[Callable[[float], bool]], start: float, limit: float, resolution: float
) -> float:
    """The largest value in (0, limit] that every one of ``trials`` survives, assuming monotonicity.

    Raises the value by :data:`GROWTH` from ``start`` until a trial fails, then bisects to
    ``resolution``; 0 if ``start`` already fails (then bisects below it).
    """
    survives = _all_survive(trials)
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
