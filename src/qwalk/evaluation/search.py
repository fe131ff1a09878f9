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
    "SurvivalCurve",
    "WalkTrial",
    "as_robot",
    "gain",
    "largest_survived",
    "largest_survived_on_grid",
    "mode_configs",
    "robot_and_params",
    "survival_curve",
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
    stabilizer: StabilizerConfig | None, modes: Sequence[str], robot: Robot
) -> list[tuple[str, StabilizerConfig | None]]:
    """(mode, config) per mode: None (open loop) for ``"off"``, ``stabilizer`` or the robot's
    default config (:meth:`StabilizerConfig.for_robot`) for ``"on"``; a QwalkError names the
    first mode that is not in :data:`MODES`."""
    for mode in modes:
        if mode not in MODES:
            raise QwalkError(f"unknown mode {mode!r}; valid: {list(MODES)}")
    on = stabilizer or StabilizerConfig.for_robot(robot)
    return [(mode, None if mode == "off" else on) for mode in modes]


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
    return _bisect(survives, lo, hi, resolution)


def _bisect(survives: Callable[[float], bool], lo: float, hi: float, resolution: float) -> float:
    """Bisect between a value ``lo`` that survives and ``hi`` that does not, to ``resolution``."""
    while hi - lo > resolution:
        middle = 0.5 * (lo + hi)
        if survives(middle):
            lo = middle
        else:
            hi = middle
    return lo


@dataclass(frozen=True, kw_only=True)
class SurvivalCurve:
    """The share of seeded trials that survive each value of a grid (a push's impulse [N·s]).

    Attributes:
        values: (n,) the grid, ``step``, ``2 step``, ... rising.
        survived: (n,) share of the trials that survive each value, in [0, 1]. Not monotone in
            general: on the chaotic boundary a trial may fall at one value and survive a larger.
        trials: how many trials each share is of.
    """

    values: tuple[float, ...]
    survived: tuple[float, ...]
    trials: int

    def __post_init__(self) -> None:
        if len(self.values) != len(self.survived):
            raise QwalkError("a survival curve needs one share per value")

    def first_loss(self) -> int | None:
        """Index of the first value that a trial does not survive (None: every trial survives
        every value)."""
        return next((i for i, share in enumerate(self.survived) if share < 1.0), None)

    def largest_at_least(self, share: float) -> float:
        """The largest grid value that at least ``share`` of the trials survive (0: none)."""
        return max(
            (v for v, s in zip(self.values, self.survived, strict=True) if s >= share), default=0.0
        )

    def to_dict(self) -> dict[str, Any]:
        return {"values": list(self.values), "survived": list(self.survived)}


def survival_curve(
    trials: list[Callable[[float], bool]], step: float, limit: float
) -> SurvivalCurve:
    """Every trial at ``step``, ``2 step``, ... up to ``limit``: the share surviving each value.

    Stops after the first value that no trial survives: beyond it the curve is taken to stay at
    0, the one assumption of monotonicity here (a trial that survives a larger push after one
    that felled every trial is possible, and not looked for).
    """
    if step <= 0 or limit < step:
        raise QwalkError(f"need 0 < step <= limit, got step {step}, limit {limit}")
    values: list[float] = []
    survived: list[float] = []
    for k in range(1, math.floor(limit / step + 1e-9) + 1):
        value = k * step
        share = sum(trial(value) for trial in trials) / len(trials)
        values.append(value)
        survived.append(share)
        if share == 0.0:
            break
    return SurvivalCurve(values=tuple(values), survived=tuple(survived), trials=len(trials))


def largest_survived_on_grid(
    curve: SurvivalCurve, trials: list[Callable[[float], bool]], resolution: float
) -> float:
    """The largest value every trial survives, consistent with ``curve`` of the same trials.

    Below the curve's first loss every trial survived every grid value; between the value before
    it and the loss the value is bisected to ``resolution``. So the figure lies in
    [value before the first loss, first loss), and the bisection evaluates only values inside
    that one grid step. The last grid value if no trial was ever lost.
    """
    loss = curve.first_loss()
    if loss is None:
        return curve.values[-1]
    lo = curve.values[loss - 1] if loss > 0 else 0.0
    return _bisect(_all_survive(trials), lo, curve.values[loss], resolution)


def _all_survive(trials: list[Callable[[float], bool]]) -> Callable[[float], bool]:
    """``value -> all(trial(value))``, trying the trial that failed last first."""

    def survives(value: float) -> bool:
        for index, trial in enumerate(trials):
            if not trial(value):
                trials.insert(0, trials.pop(index))
                return False
        return True

    return survives
