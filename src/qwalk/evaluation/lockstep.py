"""Simulation as generators: one runner's physics (:func:`drive`), several runners in lockstep
(:func:`run_lockstep`), and the open-loop plans that runners in lockstep share
(:class:`SharedPlans`).

A protocol run is written as a generator (:data:`Steps`) that yields each chunk's control
targets and is sent that chunk's physics, so the same protocol code steps one model on its own
or K perturbed models side by side, one chunk each per round (:mod:`qwalk.evaluation.robust`).
"""

from __future__ import annotations

import copy
from collections.abc import Generator, Sequence
from typing import Protocol, TypeVar

import mujoco
import numpy as np

from qwalk.control import WalkController

__all__ = [
    "SIMULATION_ERRORS",
    "Physics",
    "SharedPlans",
    "Simulated",
    "Steps",
    "drive",
    "run_lockstep",
]

Physics = tuple[np.ndarray, np.ndarray]
"""(states, sensordata) of every physics step of a chunk, as ``mujoco.rollout`` returns them
(batch axis of length 1)."""
T = TypeVar("T")
Steps = Generator[np.ndarray, Physics, T]
"""Simulation as a generator: it yields a chunk's (ticks, nu) control targets, is sent the
chunk's :data:`Physics`, and returns its result. :func:`drive` steps one runner's
physics through it; a robust evaluation steps several runners' generators in lockstep."""
SIMULATION_ERRORS = (FloatingPointError, mujoco.FatalError)
"""What a diverging simulation raises; a run that meets one is a fall."""


class Simulated(Protocol):
    """A runner whose physics steps a chunk at a time (a
    :class:`~qwalk.evaluation.runner.TrialRunner`)."""

    controller: WalkController
    """Its own controller: the state a shared history starts from after a reset."""

    def simulate(self, actions: np.ndarray) -> Physics: ...


def drive(runner: Simulated, steps: Steps[T]) -> T:
    """Run ``steps`` (a generator of ``runner``'s) with ``runner``'s own physics; a simulation
    error is thrown into the generator, where a run turns it into a fall."""
    try:
        actions = next(steps)
        while True:
            try:
                physics = runner.simulate(actions)
            except SIMULATION_ERRORS as error:
                actions = steps.throw(error)
            else:
                actions = steps.send(physics)
    except StopIteration as done:
        return done.value


def run_lockstep(
    runners: Sequence[Simulated], steps: Sequence[Steps[T]], plans: SharedPlans | None
) -> list[T]:
    """Step every runner's generator to its end, one chunk per runner per round; their results
    in runner order."""
    results: dict[int, T] = {}
    pending: dict[int, np.ndarray] = {}

    def advance(index: int, outcome: Physics | Exception | None) -> None:
        """Send the chunk's physics (or throw its error) and note the next chunk or the end."""
        generator = steps[index]
        try:
            if outcome is None:
                pending[index] = next(generator)
            elif isinstance(outcome, Exception):
                pending[index] = generator.throw(outcome)
            else:
                pending[index] = generator.send(outcome)
        except StopIteration as done:
            results[index] = done.value
            pending.pop(index, None)
            if plans is not None:
                plans.release(runners[index])

    for index in range(len(runners)):
        advance(index, None)
    while pending:
        outcomes: dict[int, Physics | Exception] = {}
        for index, actions in pending.items():
            try:
                outcomes[index] = runners[index].simulate(actions)
            except SIMULATION_ERRORS as error:
                outcomes[index] = error
        if plans is not None:
            plans.next_round()
        for index, outcome in outcomes.items():
            advance(index, outcome)
    return [results[index] for index in range(len(runners))]


PlanKey = tuple[int, tuple[float, ...], bool]
"""One open-loop plan: (ticks, command, stop)."""


class SharedPlans:
    """The open-loop plans of runners stepped in lockstep, each computed once.

    Open loop, a runner's joint targets depend only on what its controller did since its last
    reset, not on its model: runners of one history (the same plans in the same rounds, say K
    perturbed models on the same rung) share one controller, and a plan is computed once for
    all of them. A controller is copied only where their histories part (one runner's next plan
    differs from another's). A history is an integer key. A runner whose controller was reset
    (:meth:`release`) brings its own controller's state to its next plan; the runners that do so
    in one round share it (their controllers did the same since the reset: nothing, or the air
    steps stepped tick by tick). Lockstep is what makes this sound: every runner plans once per
    round (:meth:`next_round` between rounds), so all runners of a history plan in the same
    round, and a shared plan is never asked for after its controller moved on.
    """

    def __init__(self) -> None:
        self._history: dict[Simulated, int] = {}
        self._members: dict[int, int] = {}
        self._controllers: dict[int, WalkController] = {}
        self._computed: dict[tuple[int, PlanKey], tuple[np.ndarray, np.ndarray, int]] = {}
        self._fresh: int | None = None
        """The history of the runners that bring their own controller's state in this round."""
        self._keys = 0
        self.engine_us = self.ik_us = 0.0
        """Wall time of the plans computed so far [µs]."""
        self.plans = self.shared = 0
        """Plans asked for, and how many of them were another runner's."""

    def plan(
        self, runner: Simulated, n: int, command: tuple[float, float, float], *, stop: bool
    ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`WalkController.plan` of ``n`` ticks at ``command`` for ``runner``'s history."""
        if runner not in self._history:
            self._adopt(runner)
        key = self._history[runner]
        wanted = (n, command, stop)
        self.plans += 1
        done = self._computed.get((key, wanted))
        if done is None:
            # Runners may still bring their state to this round's fresh history after this one.
            others = self._members[key] > 1 or key == self._fresh
            controller = self._controllers[key]
            if others:  # they keep this one; their plans may differ
                controller = _copy(controller)
            else:
                del self._controllers[key]
            controller.stop = stop
            actions, ik_errors = controller.plan(n, command)
            self.engine_us += controller.engine_us * n
            self.ik_us += controller.ik_us * n
            done = (actions, ik_errors, self._new_key())
            self._controllers[done[2]] = controller
            if others:
                self._computed[(key, wanted)] = done
        else:
            self.shared += 1
        self._leave(runner)
        self._join(runner, done[2])
        return done[0], done[1]

    def next_round(self) -> None:
        """Every runner has planned once since the last call."""
        if self._fresh is not None and not self._members.get(self._fresh):
            self._drop(self._fresh)
        self._fresh = None

    def release(self, runner: Simulated) -> None:
        """``runner`` leaves its history (its controller was reset, or its protocol is done)."""
        if runner in self._history:
            self._leave(runner)

    def _adopt(self, runner: Simulated) -> None:
        if self._fresh is None:
            self._fresh = self._new_key()
            self._controllers[self._fresh] = _copy(runner.controller)
        self._join(runner, self._fresh)

    def _new_key(self) -> int:
        self._keys += 1
        return self._keys

    def _join(self, runner: Simulated, key: int) -> None:
        self._history[runner] = key
        self._members[key] = self._members.get(key, 0) + 1

    def _leave(self, runner: Simulated) -> None:
        key = self._history.pop(runner)
        self._members[key] -= 1
        if not self._members[key] and key != self._fresh:
            self._drop(key)

    def _drop(self, key: int) -> None:
        """Forget a history no runner has any more."""
        self._members.pop(key, None)
        self._controllers.pop(key, None)
        for done in [done for done in self._computed if done[0] == key]:
            del self._computed[done]


def _copy(controller: WalkController) -> WalkController:
    """An independent copy of ``controller``'s state (its robot shared, not copied)."""
    return copy.deepcopy(controller, {id(controller.robot): controller.robot})
