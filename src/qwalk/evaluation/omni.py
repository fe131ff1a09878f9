"""Combined commands: seeded random (vx, vy, wz) sequences, walked open loop and stabilized.

What ``qwalk bench --omni`` runs. The paper optimized four pure directions; a robot on a field walks
diagonally while turning. :func:`omni_benchmark` tests whether the pure-direction limits carry over.

Commands. A robot's limits are its four measured speeds (:class:`OmniLimits`: forward, backward,
sideward [m/s], turn [rad/s]). A command is drawn uniformly from the diamond
``|vx| / vx_max + |vy| / vy_max + |wz| / wz_max <= margin`` (``vx_max`` is the forward or the
backward limit by the sign of vx; ``margin`` :data:`OMNI_MARGIN`), so it is one the pure-direction
limits suggest the robot can walk: the diamond's corners are the pure directions at ``margin`` of
their limit, and every point inside mixes all three. Each command is held for a seeded
2-4 s (:data:`SEGMENT_SECONDS`) and then replaced, as a user would send it: no smoothing is
added. The engine's own limits apply: it reads the command at the start of each half step and
clamps the footstep to ``max_step_*``, and its splines join the old step to the new one
C2-continuously.

Walk. Each sequence is one ``QuinticWalkEnv`` episode under a :class:`~qwalk.control.WalkController`
ticked once per control step (:class:`~qwalk.evaluation.search.WalkTrial`, what the push benchmark
walks), without a stabilizer ("off", the paper's open loop) and with one ("on"). A fall ends it.

Tracking. The achieved velocity of a command segment is the mean of the trunk's velocity in its
own heading frame over the whole walk cycles (start of left support to the next) that begin at
least :data:`SETTLE_SECONDS` after the change (the transient of the change, and of the first
segment's start from standing) and end inside the segment: each tick's displacement rotated by the
tick's mean yaw, and the unwrapped yaw change, summed over those ticks and divided by their time.
Whole cycles, because the trunk's sway and the one-sided lateral steps cancel only over a cycle:
over a 1-3 s window cut anywhere, a steady walk's lateral velocity scattered by 0.011-0.018 m/s
(Wolfgang, OP3), the size of the error being measured. A segment is scored if it holds a whole
cycle so and the robot did not fall in it; the scored segments of a sequence that fell later
count. The errors are ``achieved - commanded`` per scored segment; the report gives their RMS per
axis (vx, vy [m/s], wz [rad/s]), each segment weighing the same, and two relative figures: the RMS
of the planar error vector over the RMS commanded planar speed, and the RMS turn error over the
RMS commanded turn rate.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

import qwalk.evaluation.search as search
from qwalk.control import StabilizerConfig
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.errors import QwalkError
from qwalk.evaluation.protocol import DIRECTIONS, evaluate
from qwalk.gait import WalkParams
from qwalk.geometry import to_heading
from qwalk.robots import Robot

__all__ = [
    "GOAL_RELATIVE_ERROR",
    "GOAL_SURVIVAL",
    "OMNI_MARGIN",
    "SEGMENT_SECONDS",
    "SETTLE_SECONDS",
    "CommandSegment",
    "ModeReport",
    "OmniLimits",
    "OmniReport",
    "SegmentResult",
    "SequenceResult",
    "command_sequence",
    "measured_limits",
    "omni_benchmark",
    "walk_sequence",
]

OMNI_MARGIN = 0.8
"""Share of the diamond of the pure-direction limits that commands are drawn from."""
SEGMENT_SECONDS = (2.0, 4.0)
"""Range of the seeded duration of one command [s]."""
SETTLE_SECONDS = 1.0
"""Time after a command change before the first walk cycle its achieved velocity is measured over
[s]: about two steps, the transient of the change."""
GOAL_SURVIVAL = 0.9
"""Issue 15's goal: share of the sequences walked without a fall with the stabilizer on."""
GOAL_RELATIVE_ERROR = 0.25
"""Issue 15's goal: tracking error under this share of the commanded speed."""


@dataclass(frozen=True, kw_only=True)
class OmniLimits:
    """A robot's four pure-direction limits: forward, backward, sideward [m/s] and turn [rad/s],
    each a non-negative magnitude (the keys of :data:`~qwalk.evaluation.protocol.DIRECTIONS`)."""

    forward: float
    backward: float
    sideward: float
    turn: float

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if not (math.isfinite(value) and value >= 0.0):
                raise QwalkError(f"limit {name} must be finite and >= 0, got {value}")

    @classmethod
    def from_speeds(cls, speeds: Mapping[str, float]) -> OmniLimits:
        """From a dict of the four max speeds (``EvaluationResult.max_speeds``, summary.yaml)."""
        missing = [name for name in DIRECTIONS if name not in speeds]
        if missing:
            raise QwalkError(f"max speeds lack {missing}; need {list(DIRECTIONS)}")
        return cls(**{name: float(speeds[name]) for name in DIRECTIONS})

    def diamond_norm(self, command: Sequence[float]) -> float:
        """``|vx| / vx_max + |vy| / vy_max + |wz| / wz_max`` of ``command`` (inf off a zero
        limit's axis)."""
        vx, vy, wz = command
        scales = (self.forward if vx >= 0.0 else self.backward, self.sideward, self.turn)
        return sum(_ratio(abs(c), limit) for c, limit in zip((vx, vy, wz), scales, strict=True))


def _ratio(value: float, limit: float) -> float:
    if limit > 0.0:
        return value / limit
    return 0.0 if value == 0.0 else math.inf


@dataclass(frozen=True, kw_only=True)
class CommandSegment:
    """One command of a sequence: (vx [m/s], vy [m/s], wz [rad/s]) from ``start`` for
    ``duration`` [s]."""

    start: float
    duration: float
    command: tuple[float, float, float]

    @property
    def end(self) -> float:
        return self.start + self.duration


def command_sequence(
    limits: OmniLimits, seconds: float, seed: int, margin: float = OMNI_MARGIN
) -> tuple[CommandSegment, ...]:
    """The seeded commands of one sequence of ``seconds`` [s] (module docstring); the last segment
    is cut at ``seconds``."""
    _check_positive(seconds=seconds, margin=margin)
    rng = np.random.default_rng(seed)
    segments: list[CommandSegment] = []
    start = 0.0
    while start < seconds:
        duration = min(float(rng.uniform(*SEGMENT_SECONDS)), seconds - start)
        segments.append(
            CommandSegment(start=start, duration=duration, command=_draw(rng, limits, margin))
        )
        start += duration
    return tuple(segments)


def _draw(
    rng: np.random.Generator, limits: OmniLimits, margin: float
) -> tuple[float, float, float]:
    """A point uniform in the diamond of ``margin`` times the limits.

    The first three of four Dirichlet(1, 1, 1, 1) shares are uniform in the simplex
    ``a >= 0, sum(a) <= 1`` (the fourth is the slack); random signs make it the whole diamond.
    """
    shares = rng.dirichlet(np.ones(4))[:3] * margin
    signs = rng.choice((-1.0, 1.0), size=3)
    vx_limit = limits.forward if signs[0] > 0 else limits.backward
    scales = (vx_limit, limits.sideward, limits.turn)
    vx, vy, wz = (float(s * a * limit) for s, a, limit in zip(signs, shares, scales, strict=True))
    return vx, vy, wz


@dataclass(frozen=True, kw_only=True)
class SegmentResult:
    """One command segment as walked: ``achieved`` (vx, vy [m/s], wz [rad/s]) in the trunk's
    heading frame after the settling time, or None if the segment was not scored (module
    docstring)."""

    segment: CommandSegment
    achieved: tuple[float, float, float] | None

    @property
    def error(self) -> tuple[float, float, float] | None:
        """``achieved - commanded`` per axis, or None if not scored."""
        if self.achieved is None:
            return None
        vx, vy, wz = (a - c for a, c in zip(self.achieved, self.segment.command, strict=True))
        return vx, vy, wz


@dataclass(frozen=True, kw_only=True)
class SequenceResult:
    """One seeded sequence as walked: its segments, whether it fell and when [s]."""

    seed: int
    segments: tuple[SegmentResult, ...]
    fell: bool
    sim_time: float
    """Simulated time walked [s]: the fall's time, or the sequence's length."""


def walk_sequence(
    env: QuinticWalkEnv,
    robot: Robot,
    params: WalkParams,
    segments: Sequence[CommandSegment],
    *,
    stabilizer: StabilizerConfig | None = None,
    seed: int = 0,
) -> SequenceResult:
    """Walk ``segments`` (contiguous from 0 s, as :func:`command_sequence` makes them) in ``env``
    from a reset with ``seed``, until the last ends or a fall."""
    if not segments:
        raise QwalkError("a command sequence needs at least one segment")
    walk = search.WalkTrial(
        env=env,
        robot=robot,
        params=params,
        stabilizer=stabilizer,
        seed=seed,
        command=segments[0].command,
    )
    controller, obs = walk.start()
    meter = _Meter(env)
    done: list[SegmentResult] = []
    for segment in segments:
        env.set_command(*segment.command)
        # The controller reads the command from the observation, which still holds the old one.
        obs = {**obs, "command": np.asarray(segment.command, dtype=float)}
        first, last = round(segment.start / env.dt), round(segment.end / env.dt)
        settle = first + round(SETTLE_SECONDS / env.dt)
        meter.restart()
        for tick in range(first, last):
            obs, down = walk.step(controller, obs)
            if down:
                # The tipping over is no walk at the command: the segment of a fall is unscored.
                done.append(SegmentResult(segment=segment, achieved=None))
                fell_at = (tick + 1) * env.dt
                return SequenceResult(seed=seed, segments=tuple(done), fell=True, sim_time=fell_at)
            meter.tick(measure=tick >= settle, left_support=controller.engine.output.left_support)
        done.append(SegmentResult(segment=segment, achieved=meter.velocity()))
    return SequenceResult(seed=seed, segments=tuple(done), fell=False, sim_time=segments[-1].end)


class _Meter:
    """The mean velocity of the trunk in its own heading frame over the whole walk cycles measured.

    A cycle runs from one start of left support to the next (two half steps). Only whole cycles
    count: the trunk's lateral sway and the one-sided lateral steps (a sideways command moves a foot
    outwards only every second half step) cancel over a cycle, but over a part of one they leave up
    to half a step's sway in the mean, which over a 1-3 s window is an error of the size of the
    commands themselves.
    """

    def __init__(self, env: QuinticWalkEnv) -> None:
        self.env = env
        self._pos, self._yaw = env.base_pos[:2], float(env.base_rpy[2])
        self._left_support = True
        self.restart()

    def restart(self) -> None:
        self._sum = np.zeros(3)
        self._open = np.zeros(3)
        self._ticks = self._open_ticks = 0
        self._measuring = False

    def tick(self, *, measure: bool, left_support: bool) -> None:
        """After a tick: add its displacement to the open cycle if ``measure``, close the cycle when
        left support starts (``left_support``, the engine's after the tick); always move the
        reference pose."""
        pos, yaw = self.env.base_pos[:2], float(self.env.base_rpy[2])
        cycle_start = left_support and not self._left_support
        self._left_support = left_support
        if cycle_start and self._measuring:
            self._sum += self._open
            self._ticks += self._open_ticks
        if cycle_start:
            self._open[:] = 0.0
            self._open_ticks = 0
            self._measuring = measure
        if self._measuring and measure:
            turn = math.remainder(yaw - self._yaw, 2.0 * math.pi)
            dx, dy = pos - self._pos
            self._open += (*to_heading(dx, dy, self._yaw + 0.5 * turn), turn)
            self._open_ticks += 1
        self._pos, self._yaw = pos, yaw

    def velocity(self) -> tuple[float, float, float] | None:
        """(vx, vy, wz) over the whole cycles measured since :meth:`restart`; None before one."""
        if self._ticks == 0:
            return None
        vx, vy, wz = (float(v) for v in self._sum / (self._ticks * self.env.dt))
        return vx, vy, wz


@dataclass(frozen=True, kw_only=True)
class ModeReport:
    """The figures of one stabilizer mode over every sequence.

    Attributes:
        mode: ``"off"`` (open loop) or ``"on"``.
        sequences: every sequence walked, in seed order.
        wall_seconds: wall time of the mode's walks [s].
    """

    mode: str
    sequences: tuple[SequenceResult, ...]
    wall_seconds: float

    def _scored(self) -> list[SegmentResult]:
        return [s for seq in self.sequences for s in seq.segments if s.achieved is not None]

    @property
    def survived(self) -> float:
        """Share of the sequences walked to their end without a fall, in [0, 1]."""
        return sum(not seq.fell for seq in self.sequences) / len(self.sequences)

    @property
    def scored_segments(self) -> int:
        return len(self._scored())

    @property
    def sim_seconds(self) -> float:
        return sum(seq.sim_time for seq in self.sequences)

    def rms_error(self) -> tuple[float, float, float] | None:
        """RMS of ``achieved - commanded`` per axis (vx, vy [m/s], wz [rad/s]) over the scored
        segments; None if none was scored."""
        errors = np.array([s.error for s in self._scored()])
        if not len(errors):
            return None
        vx, vy, wz = (float(v) for v in np.sqrt(np.mean(errors**2, axis=0)))
        return vx, vy, wz

    def relative_error(self) -> tuple[float | None, float | None] | None:
        """(planar, turn): RMS of the planar error vector over the RMS commanded planar speed,
        and RMS turn error over the RMS commanded turn rate (None where nothing was commanded);
        None if no segment was scored."""
        scored = self._scored()
        if not scored:
            return None
        errors = np.array([s.error for s in scored])
        commands = np.array([s.segment.command for s in scored])
        planar = _rms_ratio(
            np.hypot(errors[:, 0], errors[:, 1]), np.hypot(commands[:, 0], commands[:, 1])
        )
        return planar, _rms_ratio(errors[:, 2], commands[:, 2])

    def to_dict(self) -> dict[str, Any]:
        relative = self.relative_error()
        return {
            "survived": self.survived,
            "falls": sum(seq.fell for seq in self.sequences),
            "scored_segments": self.scored_segments,
            "rms_error": self.rms_error(),
            "relative_error": None
            if relative is None
            else {"planar": relative[0], "turn": relative[1]},
            "sim_seconds": self.sim_seconds,
            "wall_seconds": self.wall_seconds,
            "sequences": [asdict(seq) for seq in self.sequences],
        }


def _rms_ratio(values: np.ndarray, reference: np.ndarray) -> float | None:
    """RMS of ``values`` over RMS of ``reference``; None if the reference is all zero."""
    scale = math.sqrt(float(np.mean(reference**2)))
    return math.sqrt(float(np.mean(values**2))) / scale if scale > 0.0 else None


@dataclass(frozen=True, kw_only=True)
class OmniReport:
    """What :func:`omni_benchmark` measured: the limits used and the figures per mode."""

    robot: str
    limits: OmniLimits
    limits_source: str
    """Where the limits came from (a summary.yaml, or an evaluation)."""
    margin: float
    seeds: int
    seconds: float
    modes: dict[str, ModeReport]

    def goal_met(self) -> bool | None:
        """Issue 15's goal with the stabilizer on: at least :data:`GOAL_SURVIVAL` of the
        sequences without a fall and both relative errors under :data:`GOAL_RELATIVE_ERROR`
        (None without mode ``"on"``)."""
        on = self.modes.get("on")
        if on is None:
            return None
        relative = on.relative_error()
        tracks = relative is not None and all(
            ratio < GOAL_RELATIVE_ERROR for ratio in relative if ratio is not None
        )
        return on.survived >= GOAL_SURVIVAL and tracks

    def to_dict(self) -> dict[str, Any]:
        return {
            "robot": self.robot,
            "limits": asdict(self.limits),
            "limits_source": self.limits_source,
            "margin": self.margin,
            "seeds": self.seeds,
            "seconds": self.seconds,
            "settle_seconds": SETTLE_SECONDS,
            "segment_seconds": list(SEGMENT_SECONDS),
            "goal_met": self.goal_met(),
            "modes": {mode: report.to_dict() for mode, report in self.modes.items()},
        }


def measured_limits(robot: Robot, params: WalkParams) -> OmniLimits:
    """The four max speeds of ``params`` under the fast protocol, open loop."""
    return OmniLimits.from_speeds(evaluate(robot, params, protocol="fast").max_speeds)


def omni_benchmark(
    robot: str | Robot,
    limits: OmniLimits | None = None,
    *,
    params: WalkParams | None = None,
    stabilizer: StabilizerConfig | None = None,
    seeds: int = 20,
    seconds: float = 30.0,
    seed: int = 0,
    margin: float = OMNI_MARGIN,
    modes: Iterable[str] = search.MODES,
    limits_source: str = "given",
    on_progress: Callable[[str], None] | None = None,
) -> OmniReport:
    """Sequences ``seed .. seed + seeds - 1`` of ``seconds`` each, per mode (module docstring).

    Args:
        robot: the robot.
        limits: its pure-direction limits, which the commands stay inside (None: those of
            ``params`` under the fast protocol, :func:`measured_limits`).
        params: walk parameters (default: the robot's).
        stabilizer: the config of mode ``"on"`` (default: the robot's,
            :meth:`StabilizerConfig.for_robot`).
        seeds: how many sequences per mode; every mode walks the same ones.
        seconds: length of each sequence [s].
        seed: first seed (of the commands and of the reset noise).
        margin: share of the limits' diamond the commands are drawn from.
        modes: a subset of ``("off", "on")``.
        limits_source: where ``limits`` came from, for the report.
        on_progress: called with a line of text after each mode.
    """
    if seeds < 1:
        raise QwalkError(f"seeds must be at least 1, got {seeds}")
    _check_positive(seconds=seconds, margin=margin)
    robot, params = search.robot_and_params(robot, params)
    configs = search.mode_configs(stabilizer, tuple(modes), robot)
    if limits is None:
        limits, limits_source = measured_limits(robot, params), "fast protocol evaluation"
    plans = [(k, command_sequence(limits, seconds, k, margin)) for k in range(seed, seed + seeds)]
    env = QuinticWalkEnv(robot)
    reports: dict[str, ModeReport] = {}
    try:
        for mode, config in configs:
            reports[mode] = report = _walk_mode(env, robot, params, plans, mode, config)
            if on_progress is not None:
                on_progress(
                    f"omni stabilizer {mode}: {report.survived:.0%} without a fall, "
                    f"{report.sim_seconds:.0f} s simulated in {report.wall_seconds:.0f} s"
                )
    finally:
        env.close()
    return OmniReport(
        robot=robot.name,
        limits=limits,
        limits_source=limits_source,
        margin=margin,
        seeds=seeds,
        seconds=seconds,
        modes=reports,
    )


def _walk_mode(
    env: QuinticWalkEnv,
    robot: Robot,
    params: WalkParams,
    plans: list[tuple[int, tuple[CommandSegment, ...]]],
    mode: str,
    stabilizer: StabilizerConfig | None,
) -> ModeReport:
    """Every (seed, sequence) of ``plans`` walked in ``env`` under one mode, timed."""
    start = time.perf_counter()
    walked = tuple(
        walk_sequence(env, robot, params, segments, stabilizer=stabilizer, seed=k)
        for k, segments in plans
    )
    return ModeReport(mode=mode, sequences=walked, wall_seconds=time.perf_counter() - start)


def _check_positive(**values: float) -> None:
    for name, value in values.items():
        if not value > 0:
            raise QwalkError(f"{name} must be positive, got {value}")
