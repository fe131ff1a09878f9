"""The trial protocol of the paper (section 4): standing test, then four directions at rising speed.

One *run* commands a direction at one speed for 10 s with the ramp 1/4, 1/2, full, 1/2, 1/4
(1 s, 1 s, 6 s, 1 s, 1 s), then stops for 2 s. The achieved speed is the distance travelled along
the direction divided by 7.5 s, the time integral of the ramp, so that perfect tracking scores the
commanded speed. A *direction* raises the commanded speed by its increment until the robot falls or
the achieved speed stops rising; its score is the best achieved speed.

Two searches over speeds are offered: ``paper`` (the linear ladder of the reference) and ``fast``
(a coarse-to-fine ladder that finds the same highest speed within one increment in fewer runs).

Nothing in here raises because of the simulation: a diverging run, an unreachable IK target or a
NaN counts as a fall, and its reason is recorded.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import mujoco
import numpy as np
from mujoco import rollout

from qwalk.control import StabilizerConfig, WalkController
from qwalk.envs import FALL_HEIGHT_RATIO, FALL_TILT, FallRule
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.gait import WalkParams
from qwalk.geometry import rotation_z, wrap_angle, yaws
from qwalk.robots import Robot, load_robot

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

FAST_STRIDE = 4
"""Increments per coarse step of the fast ladder: about half the paper's runs on a good walk (a
stride of 2 measured 26 runs against 21, and agreed no better with the paper's ladder)."""

PLAN_CHUNK = 750
"""Most ticks the open-loop controller plans at once: 6 s at 125 Hz, the longest segment of a
run, so each segment is one batch. A batch has a fixed cost; 1 s chunks made a good fast trial
9 % slower (4.24 s against 3.87 s). A robot that falls early wastes at most the rest of its
segment's planning, and the first segments of a run last 1 s."""

AIR_HEIGHT = 1.0
"""Trunk height of the steps in the air [m]: far from the floor for any robot here."""
RESET_HEIGHT_OFFSET = 0.005
"""Drop height of a reset [m]: the soles start just above the grass instead of inside it."""


@dataclass(frozen=True, kw_only=True)
class ProtocolConfig:
    """The numbers of the trial protocol; the defaults are the paper's."""

    increments: dict[str, float] = field(
        default_factory=lambda: {"forward": 0.05, "backward": 0.05, "sideward": 0.025, "turn": 0.25}
    )
    """Speed step per direction [m/s, m/s, m/s, rad/s]."""
    ramp: tuple[tuple[float, float], ...] = (
        (1.0, 0.25),
        (1.0, 0.5),
        (6.0, 1.0),
        (1.0, 0.5),
        (1.0, 0.25),
    )
    """(duration [s], fraction of the commanded speed) segments of one run."""
    stop_seconds: float = 2.0
    """Time after the ramp with the walk stopped; a fall then still counts [s]."""
    standing_seconds: float = 3.0
    """Length of the standing test; the stop command is held throughout [s]."""
    fall_angle: float = FALL_TILT
    """|roll| or |pitch| above this is a fall [rad]."""
    max_steps_per_direction: int = 100
    """Upper bound on the ladder length (the reference's 100 iterations)."""
    ik_error_limit: float = 0.05
    """An IK position error above this counts as a fall [m]. Smaller errors are the legs' reach
    clipping a target (as bio_ik's best effort did in the reference); the robot walks on."""
    air_cycles: int = 2
    """Full walk cycles in the air without gravity before a reset (one walking, one stopping)."""
    control_hz: float = 125.0

    @property
    def distance_factor(self) -> float:
        """Integral of the ramp fractions [s]: 7.5 s for the paper's ramp."""
        return sum(duration * fraction for duration, fraction in self.ramp)

    @property
    def ramp_seconds(self) -> float:
        return sum(duration for duration, _ in self.ramp)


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
    reason: str = ""

    @property
    def scalarized(self) -> float:
        return scalarize(self.max_speeds)

    @property
    def objectives(self) -> tuple[float, float, float, float]:
        return tuple(self.max_speeds[name] for name in DIRECTIONS)  # type: ignore[return-value]

    def to_dict(self) -> dict:
        data = asdict(self)
        data["scalarized"] = self.scalarized
        return data


def scalarize(max_speeds: dict[str, float]) -> float:
    return sum(SCALARIZATION_WEIGHTS[name] * max_speeds[name] for name in DIRECTIONS)


class TrialRunner:
    """The simulation of one parameter set: one env and one controller, reused for every run."""

    def __init__(
        self,
        robot: Robot,
        params: WalkParams,
        config: ProtocolConfig,
        seed: int,
        stabilizer: StabilizerConfig | None = None,
    ) -> None:
        self.robot = robot
        self.params = params
        self.config = config
        self.env = QuinticWalkEnv(robot=robot, control_hz=config.control_hz)
        self.controller = WalkController(
            robot, params, control_dt=self.env.dt, stabilizer=stabilizer
        )
        self.seed = seed
        self.sim_seconds = 0.0
        self.engine_us = self.ik_us = 0.0
        """Wall time of the engine and of the IK over all runs so far [µs]."""
        self._last_yaw = 0.0
        """Heading of the trunk at the last tick [rad]."""
        self._yaw_total = 0.0
        """Unwrapped heading change of the current run [rad]."""
        self._time = 0.0
        """Simulated time at the last tick [s]: a step back means MuJoCo reset a divergence."""
        self._state = np.empty(mujoco.mj_stateSize(self.env.model, _STATE))
        self._rollout = rollout.Rollout(nthread=0)
        self._gravity = self.env.model.opt.gravity.copy()
        model = self.env.model
        trunk = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, robot.trunk_body)
        self._root = int(model.jnt_qposadr[model.body_jntadr[trunk]])
        self._falls = FallRule(
            reference_height=params.trunk_height,
            tilt_limit=config.fall_angle,
            height_ratio=FALL_HEIGHT_RATIO,
        )
        """The fall rule with the trunk height of ``params`` as the reference height."""

    def reinitialise(self) -> None:
        """Step in the air without gravity, then put the robot down in the pose of the params.

        The air steps bring the joints into the walk's own posture for this parameter set, so the
        first run starts as every later one does (the reference's initialisation).
        """
        env, model = self.env, self.env.model
        obs, _ = env.reset(seed=self.seed, options={"params": self.params})
        self.controller.reset()
        model.opt.gravity[:] = 0.0
        env.place_base(height=AIR_HEIGHT, pitch=self.params.trunk_pitch)
        steps_per_cycle = max(1, round(1.0 / (self.params.freq * env.dt)))
        for cycle in range(self.config.air_cycles):
            env.set_command(0.1, 0.0, 0.0)
            self.controller.stop = cycle == self.config.air_cycles - 1
            for _ in range(steps_per_cycle):
                obs, *_ = env.step(self.controller.act(obs))
        self.controller.stop = True
        model.opt.gravity[:] = self._gravity
        self.reset_pose()

    def reset_pose(self) -> None:
        """Put the trunk at (0, 0, trunk_height + drop) pitched by trunk_pitch; keep the joints."""
        height = self.params.trunk_height + RESET_HEIGHT_OFFSET
        self.env.place_base(height=height, pitch=self.params.trunk_pitch)

    def run(self, command: tuple[float, float, float]) -> _RunOutcome:
        """Drive one ramped run (or, with a zero command, the standing test).

        The loop talks to MuJoCo directly instead of through ``env.step``: the open-loop
        controller needs only the command, and building observations and infos every tick would
        cost as much as the controller itself. Open loop, the controller plans a chunk of ticks
        at once (:meth:`WalkController.plan`) and the physics then steps through it; with a
        stabilizer it acts per tick on the observation. Falls are judged from the trunk's free
        joint after every tick.
        """
        env, config = self.env, self.config
        data, root = env.data, self._root
        standing = not any(command)
        schedule = (
            [(config.standing_seconds, 0.0)]
            if standing
            else [*config.ramp, (config.stop_seconds, 0.0)]
        )
        self.controller.stop = standing
        start_pos = data.qpos[root : root + 3].copy()
        self._last_yaw = start_yaw = float(yaws(data.qpos[None, root + 3 : root + 7])[0])
        self._yaw_total = 0.0
        self._time = data.time
        step = self._step_closed_loop if self.controller.stabilizer else self._step_open_loop
        tick = 0
        for duration, fraction in schedule:
            if fraction == 0.0:
                self.controller.stop = True
            ticks, reason = step(tuple(fraction * c for c in command), round(duration / env.dt))
            tick += ticks
            if reason:
                self.sim_seconds += tick * env.dt
                return _RunOutcome(np.zeros(3), 0.0, True, reason)
        self.sim_seconds += tick * env.dt
        travelled = data.qpos[root : root + 3] - start_pos
        heading = rotation_z(-start_yaw) @ travelled
        return _RunOutcome(heading, self._yaw_total, False, "")

    def _step_open_loop(self, command: tuple[float, ...], n: int) -> tuple[int, str]:
        """``n`` ticks at ``command``; (ticks run, reason of a fall or "").

        Each chunk is planned at once, then simulated by `mujoco.rollout` without a Python step
        per tick; its tick states are checked afterwards, and a fall ends the run at the tick
        where it happened.
        """
        model, data, substeps = self.env.model, self.env.data, self.env.n_substeps
        done = 0
        while done < n:
            chunk = min(PLAN_CHUNK, n - done)
            actions, ik_errors = self.controller.plan(chunk, command)  # type: ignore[arg-type]
            self.engine_us += self.controller.engine_us * chunk
            self.ik_us += self.controller.ik_us * chunk
            mujoco.mj_getState(model, data, self._state, _STATE)
            states, _ = self._rollout.rollout(
                model,
                data,
                self._state[None],
                np.repeat(actions, substeps, axis=0)[None],
                initial_warmstart=data.qacc_warmstart[None],
            )
            ticks, reason = self._check(states[0, substeps - 1 :: substeps], ik_errors)
            done += ticks
            if reason:
                return done, reason
        return done, ""

    def _step_closed_loop(self, command: tuple[float, ...], n: int) -> tuple[int, str]:
        """``n`` ticks of the stabilized controller, which reads the observation every tick."""
        env, controller = self.env, self.controller
        state = self._state
        for done in range(1, n + 1):
            observation = {**env.observation(), "command": command}
            env.data.ctrl[:] = controller.act(observation)
            self.engine_us += controller.engine_us
            self.ik_us += controller.ik_us
            mujoco.mj_step(env.model, env.data, nstep=env.n_substeps)
            mujoco.mj_getState(env.model, env.data, state, _STATE)
            ik_error = np.array([controller.last_ik.position_error])  # type: ignore[union-attr]
            _, reason = self._check(state[None], ik_error)
            if reason:
                return done, reason
        return n, ""

    def _check(self, states: np.ndarray, ik_errors: np.ndarray) -> tuple[int, str]:
        """Judge consecutive tick states (rows of `_STATE`): (ticks up to a fall, its reason).

        Without a fall: (all rows, ""), and the heading change is added to the run's total.
        A diverging step makes MuJoCo reset the data, which shows as the time going back.
        """
        root = 1 + self._root  # the state row starts with the time
        times, height = states[:, 0], states[:, root + 2]
        quats = states[:, root + 3 : root + 7]
        diverged = ~np.isfinite(height) | (np.diff(times, prepend=self._time) <= 0.0)
        tests = (
            (diverged, "diverged: MuJoCo instability warning"),
            (ik_errors > self.config.ik_error_limit, "IK failed: sole error {ik:.3f} m"),
            *self._falls.checks(quats, height),
        )
        failed = np.logical_or.reduce([mask for mask, _ in tests])
        if failed.any():
            tick = int(np.argmax(failed))
            reason = next(text for mask, text in tests if mask[tick])
            return tick + 1, reason.format(ik=ik_errors[tick])
        headings = yaws(quats)
        self._yaw_total += float(np.sum(wrap_angle(np.diff(headings, prepend=self._last_yaw))))
        self._last_yaw, self._time = float(headings[-1]), float(times[-1])
        return len(states), ""

    def close(self) -> None:
        self._rollout.close()
        self.env.close()


@dataclass(frozen=True)
class _RunOutcome:
    translation: np.ndarray
    """Travelled (x, y, z) in the start heading frame [m]."""
    yaw: float
    """Unwrapped heading change [rad]."""
    fell: bool
    reason: str


_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
"""The state a rollout starts from and records: time, qpos, qvel, act, mocap and plugins."""


def measure_run(trial: TrialRunner, name: str, speed: float) -> RunRecord:
    """One run of direction ``name`` at ``speed``; a simulation error is a fall, never raised."""
    unit = DIRECTIONS[name]
    command = tuple(speed * u for u in unit)
    try:
        outcome = trial.run(command)  # type: ignore[arg-type]
    except (FloatingPointError, mujoco.FatalError) as error:
        outcome = _RunOutcome(np.zeros(3), 0.0, True, f"diverged: {error}")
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
    )


def _climb(
    trial: TrialRunner, name: str, steps: range, runs: list[RunRecord], best: float
) -> tuple[float, int, bool]:
    """Run ``steps`` (multiples of the increment) in order under the paper's stopping rule.

    Stops at a fall (after which the robot is re-initialised) or when the achieved speed drops
    below the best so far; equal speed goes on. Returns (best speed, its step, whether stopped).
    """
    increment = trial.config.increments[name]
    best_k = 0
    for k in steps:
        record = measure_run(trial, name, k * increment)
        runs.append(record)
        if record.fell:
            trial.reinitialise()
            return best, best_k, True
        if record.achieved < best:
            return best, best_k, True
        best, best_k = record.achieved, k
        trial.reset_pose()
    return best, best_k, False


def _ladder_paper(trial: TrialRunner, name: str, runs: list[RunRecord]) -> float:
    """The reference's linear ladder: k = 1, 2, ... increments until a fall or no speed gain."""
    best, _, _ = _climb(trial, name, range(1, trial.config.max_steps_per_direction + 1), runs, 0.0)
    return best


def _ladder_fast(trial: TrialRunner, name: str, runs: list[RunRecord]) -> float:
    """Coarse-to-fine: climb 1, 1 + FAST_STRIDE, ... increments, then refine the last stride.

    The refinement replays the paper's stopping rule inside the stride, so the result agrees with
    the linear ladder within one increment when achieved speed rises with the command.
    """
    top = trial.config.max_steps_per_direction
    # The first rung is the paper's first speed: a gait that drifts the wrong way at a slow
    # command scores 0 under the paper's rule, and the ladder must not step over that.
    coarse = range(1, top + 1, FAST_STRIDE)
    best, best_k, stopped = _climb(trial, name, coarse, runs, 0.0)
    if stopped and not runs[-1].fell:
        trial.reset_pose()  # a fall re-initialised the robot already
    fine = range(best_k + 1, min(best_k + FAST_STRIDE, top + 1))
    best, _, _ = _climb(trial, name, fine, runs, best)
    return best


_LADDERS: dict[str, Callable[[TrialRunner, str, list[RunRecord]], float]] = {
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
) -> EvaluationResult:
    """Run the trial protocol for one parameter set; the same inputs give the same numbers.

    The optimizer runs it open loop (``stabilizer=None``), as the paper did.
    """
    if protocol not in _LADDERS:
        raise ValueError(f"unknown protocol {protocol!r}; choose one of {', '.join(PROTOCOLS)}")
    robot = load_robot(robot) if isinstance(robot, str) else robot
    config = config or ProtocolConfig()
    start = time.perf_counter()
    trial = TrialRunner(robot, params, config, seed, stabilizer)
    runs: list[RunRecord] = []
    max_speeds = dict.fromkeys(DIRECTIONS, 0.0)
    try:
        trial.reinitialise()
        standing = measure_run(trial, "forward", 0.0)
        standing = RunRecord(**{**asdict(standing), "direction": "standing"})
        runs.append(standing)
        if not standing.fell:
            for name in directions:
                trial.reset_pose()
                max_speeds[name] = _LADDERS[protocol](trial, name, runs)
    finally:
        trial.close()
    return EvaluationResult(
        max_speeds=max_speeds,
        standing=not standing.fell,
        runs=tuple(runs),
        sim_seconds=trial.sim_seconds,
        wall_seconds=time.perf_counter() - start,
        engine_seconds=trial.engine_us / 1e6,
        ik_seconds=trial.ik_us / 1e6,
        reason="" if not standing.fell else f"not standing: {standing.reason}",
    )
