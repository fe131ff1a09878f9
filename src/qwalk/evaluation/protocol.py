"""The trial protocol of the paper (section 4): standing test, then four directions at rising speed.

One *run* commands a direction at one speed for 10 s with the ramp 1/4, 1/2, full, 1/2, 1/4
(1 s, 1 s, 6 s, 1 s, 1 s), then stops for 2 s. The achieved speed is the distance travelled along
the direction divided by 7.5 s, the time integral of the ramp, so that perfect tracking scores the
commanded speed. A *direction* raises the commanded speed by its increment until the robot falls or
the achieved speed stops rising; its score is the best achieved speed.

Two searches over speeds are offered: ``paper`` (the linear ladder of the reference) and ``fast``
(a coarse-to-fine ladder that finds the same highest speed within one increment in fewer runs).
Either ladder may be capped per axis (:class:`~qwalk.evaluation.protocol_config.SpeedCap`): a capped
direction climbs no higher than its cap and scores at most the cap.

Nothing in here raises because of the simulation: a diverging run, an unreachable IK target or a
NaN counts as a fall, and its reason is recorded. So does a run that a real robot could not walk:
stance feet that slide (:attr:`ProtocolConfig.skating_slip_single` and ``skating_slip_double``,
reason "skating") or a leg joint beyond its servo's rated speed
(:attr:`ProtocolConfig.overdrive_ratio`, reason "overdriving"). Every run records its
plausibility figures (:mod:`qwalk.evaluation.plausibility`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace

import mujoco
import numpy as np

from qwalk.control import StabilizerConfig
from qwalk.evaluation.lockstep import SIMULATION_ERRORS, Steps, drive
from qwalk.evaluation.plausibility import Plausibility
from qwalk.evaluation.protocol_config import NO_SHORTCUTS, ProtocolConfig, Shortcuts, SpeedCap
from qwalk.evaluation.runner import TrialRunner, _RunOutcome
from qwalk.gait import WalkParams
from qwalk.robots import Robot, load_robot

__all__ = [
    "DIRECTIONS",
    "FAST_STRIDE",
    "PROTOCOLS",
    "PROTOCOL_VERSION",
    "SCALARIZATION_WEIGHTS",
    "EvaluationResult",
    "ProtocolConfig",
    "RunRecord",
    "SpeedCap",
    "TrialRunner",
    "evaluate",
    "measure_run",
    "scalarize",
    "versioned_config",
]

DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "forward": (1.0, 0.0, 0.0),
    "backward": (-1.0, 0.0, 0.0),
    "sideward": (0.0, 1.0, 0.0),
    "turn": (0.0, 0.0, 1.0),
}
"""Unit command per direction: (vx [m/s], vy [m/s], wz [rad/s])."""

SCALARIZATION_WEIGHTS: dict[str, float] = {
    "forward": 1.0,
    "backward": 1.0,
    "sideward": 2.0,
    "turn": 0.2,
}
"""The paper's f = f_f + f_b + 2 f_s + 0.2 f_t."""

PROTOCOLS = ("paper", "fast")

PROTOCOL_VERSION = 4
"""The version of how a trial is scored; it changes whenever the scoring of a trial changes (a
rule of a run, a fall, a ladder), so that a study never mixes trials scored two ways. 3: runs
that skate or overdrive a servo are falls, and the fast ladder ends runs by their verdict. 4: a
run whose feet slide more than :attr:`ProtocolConfig.skating_slide` per stance skates too."""

_VERSION_CHANGES: dict[int, dict[str, object]] = {3: {"skating_slide": None}, 4: {}}
"""What each version's default :class:`ProtocolConfig` changes from today's."""

FAST_STRIDE = 4
"""Increments per coarse step of the fast ladder: about half the paper's runs on a good walk (a
stride of 2 measured 26 runs against 21, and agreed no better with the paper's ladder)."""


@dataclass(frozen=True, kw_only=True)
class RunRecord:
    """One run at one commanded speed."""

    direction: str
    commanded: float
    achieved: float
    fell: bool
    sideways_drift: float
    """Distance off the commanded axis at the end [m] (for turning: the translation)."""
    yaw_drift: float
    """Unwanted heading change at the end [rad] (0 for turning runs)."""
    reason: str = ""
    plausibility: Plausibility | None = None
    """Slip, servo and flight figures of the run's ramp (None: it failed before a tick)."""
    seconds: float = 0.0
    """Simulated time of the run, to its end or its fall [s]."""


@dataclass(frozen=True, kw_only=True)
class EvaluationResult:
    """What one trial of the protocol found for one parameter set."""

    max_speeds: dict[str, float]
    """Highest achieved speed per direction [m/s; rad/s for turn]."""
    standing: bool
    runs: tuple[RunRecord, ...]
    sim_seconds: float
    wall_seconds: float
    engine_seconds: float = 0.0
    """Wall time of the walk engine (and a stabilizer) within `wall_seconds` [s]."""
    ik_seconds: float = 0.0
    """Wall time of the leg IK within `wall_seconds` [s]."""
    physics_seconds: float = 0.0
    """Wall time of the open-loop physics rollouts within `wall_seconds` [s]."""
    reason: str = ""

    @property
    def scalarized(self) -> float:
        return scalarize(self.max_speeds)

    @property
    def objectives(self) -> tuple[float, float, float, float]:
        return tuple(self.max_speeds[name] for name in DIRECTIONS)  # type: ignore[return-value]

    def best_run(self, direction: str) -> RunRecord | None:
        """The run that scored ``max_speeds[direction]`` (None if every run fell); for
        ``"standing"`` the standing test."""
        walked = [run for run in self.runs if run.direction == direction and not run.fell]
        return max(walked, key=lambda run: run.achieved, default=None)

    def to_dict(self) -> dict:
        """Everything as a JSON-ready dict, with ``scalarized`` and ``plausibility``: per
        direction (and "standing") the figures of :meth:`best_run`, or None."""
        data = asdict(self)
        data["scalarized"] = self.scalarized
        data["plausibility"] = {}
        for name in ("standing", *DIRECTIONS):
            best = self.best_run(name)
            figures = best.plausibility if best else None
            data["plausibility"][name] = figures.to_dict() if figures else None
        return data


def versioned_config(version: int, **changes: object) -> ProtocolConfig:
    """The default :class:`ProtocolConfig` of protocol ``version`` with ``changes``: a baseline
    recorded under an older version is re-checked under its own rules.

    Raises:
        ValueError: no such version.
    """
    if version not in _VERSION_CHANGES:
        known = ", ".join(map(str, _VERSION_CHANGES))
        raise ValueError(f"unknown protocol version {version}; known: {known}")
    return ProtocolConfig(**{**_VERSION_CHANGES[version], **changes})  # type: ignore[arg-type]


def scalarize(max_speeds: dict[str, float]) -> float:
    return sum(SCALARIZATION_WEIGHTS[name] * max_speeds[name] for name in DIRECTIONS)


def measure_run(trial: TrialRunner, name: str, speed: float) -> RunRecord:
    """One run of direction ``name`` at ``speed``; a simulation error is a fall, never raised."""
    return drive(trial, _measure(trial, name, speed))


def _measure(trial: TrialRunner, name: str, speed: float) -> Steps[RunRecord]:
    """:func:`measure_run` as simulation steps (:data:`~qwalk.evaluation.runner.Steps`)."""
    unit = DIRECTIONS[name]
    command = tuple(speed * u for u in unit)
    before = trial.sim_seconds
    try:
        outcome = yield from trial.run_steps(command)  # type: ignore[arg-type]
    except SIMULATION_ERRORS as error:
        outcome = _RunOutcome(np.zeros(3), 0.0, True, f"diverged: {error}", None)
    outcome = _judge_plausibility(outcome, trial.config, standing=speed == 0.0)
    factor = trial.config.distance_factor
    if name == "turn":
        achieved, side, yaw_drift = (
            outcome.yaw / factor,
            float(np.linalg.norm(outcome.translation[:2])),
            0.0,
        )
    else:
        along = np.array(unit[:2])
        achieved = float(outcome.translation[:2] @ along) / factor
        side = float(abs(outcome.translation[:2] @ np.array([-along[1], along[0]])))
        yaw_drift = float(outcome.yaw)
    return RunRecord(
        direction=name,
        commanded=speed,
        achieved=0.0 if outcome.fell else achieved,
        fell=outcome.fell,
        sideways_drift=side,
        yaw_drift=yaw_drift,
        reason=outcome.reason,
        plausibility=outcome.plausibility,
        seconds=round(trial.sim_seconds - before, 6),
    )


def _judge_plausibility(
    outcome: _RunOutcome, config: ProtocolConfig, *, standing: bool
) -> _RunOutcome:
    """``outcome`` as a fall if a real robot could not walk it (:meth:`ProtocolConfig.verdict`)."""
    figures = outcome.plausibility
    if outcome.fell or figures is None:
        return outcome
    reason = config.verdict(figures, standing=standing)
    return replace(outcome, fell=True, reason=reason) if reason else outcome


def _climb(
    trial: TrialRunner, name: str, steps: range, runs: list[RunRecord], best: float
) -> Steps[tuple[float, int, bool]]:
    """Run ``steps`` (multiples of the increment) in order under the paper's stopping rule.

    Stops at a fall (after which the robot is re-initialised) or when the achieved speed drops
    below the best so far; equal speed goes on. Returns (best speed, its step, whether stopped).
    """
    best_k = 0
    for k in steps:
        record = yield from _measure(trial, name, trial.config.rung(name, k))
        runs.append(record)
        if record.fell:
            trial.fell()
            return best, best_k, True
        if record.achieved < best:
            return best, best_k, True
        best, best_k = record.achieved, k
        yield from trial.reset_pose_steps()
    return best, best_k, False


def _ladder_paper(trial: TrialRunner, name: str, runs: list[RunRecord]) -> Steps[float]:
    """The reference's linear ladder: k = 1, 2, ... increments until a fall or no speed gain."""
    top = trial.config.top_rung(name)
    best, _, _ = yield from _climb(trial, name, range(1, top + 1), runs, 0.0)
    return best


def _ladder_fast(trial: TrialRunner, name: str, runs: list[RunRecord]) -> Steps[float]:
    """Coarse-to-fine: climb 1, 1 + FAST_STRIDE, ... increments, then refine the last stride.

    The refinement replays the paper's stopping rule inside the stride, so the result agrees with
    the linear ladder within one increment when achieved speed rises with the command.
    """
    top = trial.config.top_rung(name)
    # The first rung is the paper's first speed: a gait that drifts the wrong way at a slow
    # command scores 0 under the paper's rule, and the ladder must not step over that.
    coarse = range(1, top + 1, FAST_STRIDE)
    best, best_k, stopped = yield from _climb(trial, name, coarse, runs, 0.0)
    if stopped and not runs[-1].fell:
        yield from trial.reset_pose_steps()  # after a fall the next run re-initialises the robot
    # The rungs between the best coarse one and the one that stopped the climb; none if the
    # first rung stopped it (running it again would repeat the same run).
    end = (best_k + FAST_STRIDE if best_k else 1) if stopped else top + 1
    best, _, _ = yield from _climb(trial, name, range(best_k + 1, min(end, top + 1)), runs, best)
    return best


_LADDERS: dict[str, Callable[[TrialRunner, str, list[RunRecord]], Steps[float]]] = {
    "paper": _ladder_paper,
    "fast": _ladder_fast,
}


def evaluate(
    robot: Robot | str,
    params: WalkParams,
    *,
    protocol: str = "paper",
    config: ProtocolConfig | None = None,
    seed: int = 0,
    directions: tuple[str, ...] = tuple(DIRECTIONS),
    stabilizer: StabilizerConfig | None = None,
    model: mujoco.MjModel | None = None,
) -> EvaluationResult:
    """Run the trial protocol for one parameter set; the same inputs give the same numbers.

    The optimizer runs it open loop (``stabilizer=None``), as the paper did. ``model`` replaces
    ``robot.make_model()`` (a perturbed robot, :meth:`~qwalk.robots.perturb.Perturbation.apply`).
    """
    check_protocol(protocol)
    robot = load_robot(robot) if isinstance(robot, str) else robot
    config = config or ProtocolConfig()
    start = time.perf_counter()
    shortcuts = shortcuts_of(protocol, config)
    trial = TrialRunner(robot, params, config, seed, stabilizer, shortcuts, model=model)
    try:
        return drive(trial, protocol_steps(trial, protocol, directions, start))
    finally:
        trial.close()


def check_protocol(protocol: str) -> None:
    if protocol not in _LADDERS:
        raise ValueError(f"unknown protocol {protocol!r}; choose one of {', '.join(PROTOCOLS)}")


def shortcuts_of(protocol: str, config: ProtocolConfig) -> Shortcuts:
    """What runs of ``protocol`` may cut short: the fast ladder's shortcuts, or none."""
    return config.shortcuts if protocol == "fast" else NO_SHORTCUTS


def protocol_steps(
    trial: TrialRunner, protocol: str, directions: tuple[str, ...], start: float
) -> Steps[EvaluationResult]:
    """The whole protocol on ``trial`` as simulation steps; ``start`` is its wall clock's start
    (``time.perf_counter``)."""
    runs: list[RunRecord] = []
    max_speeds = dict.fromkeys(DIRECTIONS, 0.0)
    yield from trial.reinitialise_steps()
    standing = yield from _measure(trial, "forward", 0.0)
    standing = replace(standing, direction="standing")
    runs.append(standing)
    if not standing.fell:
        for name in directions:
            yield from trial.reset_pose_steps()
            best = yield from _LADDERS[protocol](trial, name, runs)
            max_speeds[name] = trial.config.capped(name, best)
    return EvaluationResult(
        max_speeds=max_speeds,
        standing=not standing.fell,
        runs=tuple(runs),
        sim_seconds=trial.sim_seconds,
        wall_seconds=time.perf_counter() - start,
        engine_seconds=trial.engine_us / 1e6,
        ik_seconds=trial.ik_us / 1e6,
        physics_seconds=trial.physics_us / 1e6,
        reason="" if not standing.fell else f"not standing: {standing.reason}",
    )
