"""The simulation of protocol runs: one env and one controller per parameter set, reused.

:class:`TrialRunner` drives one run (a ramped command, or the standing test) and judges falls
after every tick; :class:`ProtocolConfig` holds the protocol's numbers. Open loop, a run is
planned in chunks and simulated with ``mujoco.rollout``; with a stabilizer it steps tick by tick.
Either way the plausibility sensors' row of every tick is kept
(:mod:`qwalk.evaluation.plausibility`), so each run carries its plausibility figures. A run is a
generator of simulation steps (:mod:`qwalk.evaluation.lockstep`): one runner or several step it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import mujoco
import numpy as np
from mujoco import rollout

from qwalk.control import StabilizerConfig, WalkController
from qwalk.envs import FALL_HEIGHT_RATIO, FALL_TILT, FallRule
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.evaluation.lockstep import Physics, SharedPlans, Steps, drive
from qwalk.evaluation.plausibility import Plausibility, RunRows
from qwalk.gait import WalkParams
from qwalk.geometry import rotation_z, wrap_angle, yaws
from qwalk.robots import Robot
from qwalk.robots.perturb import ImuError
from qwalk.robots.sensors import PlausibilitySensors

PLAN_CHUNK = 750
"""Most ticks the open-loop controller plans at once: 6 s at 125 Hz, the longest segment of a
run, so each segment is one batch. A batch has a fixed cost; 1 s chunks made a good fast trial
9 % slower (4.24 s against 3.87 s). A robot that falls early wastes at most the rest of its
segment's planning, and the first segments of a run last 1 s."""

AIR_COMMAND = (0.1, 0.0, 0.0)
"""Walk command of the steps in the air of a re-initialisation (vx [m/s], vy, wz)."""
AIR_HEIGHT = 1.0
"""Trunk height of the steps in the air [m]: far from the floor for any robot here."""
MIN_JUDGED_SHARE = 0.05
"""A support phase is judged for skating only if it covers this share of the run's ticks [-]: a
standing robot dropped onto the grass lands on one foot for a tick or two, fast, and that is not
single support worth the name."""
RESET_HEIGHT_OFFSET = 0.005
"""Drop height of a reset [m]: the soles start just above the grass instead of inside it."""


@dataclass(frozen=True, kw_only=True)
class Shortcuts:
    """How a run of the ``fast`` ladder ends as soon as its verdict is known (issue 16).

    A run is checked between pieces of at most :attr:`piece_seconds` of its ramp. A verdict that
    the rest of the run cannot change ends it at once: a leg joint past the overdrive limit (the
    peak only grows), and, at the end of the ramp, slip above a skating limit (the stop after the
    ramp is not judged for slip). Slip above ``early_skating_margin`` times a skating limit ends
    it from ``early_skating_after`` seconds into the ramp on: the rest of the ramp could still
    bring the mean under the limit, so this one is a bet, measured with the ladder by ``qwalk
    bench --section agreement``. The ``paper`` protocol takes none of them. (Both protocols
    re-initialise after a fall only when another run follows: the same runs, without the last
    re-initialisation.)
    """

    piece_seconds: float = 2.0
    end_overdriven: bool = True
    end_skating_at_ramp_end: bool = True
    early_skating_after: float | None = 4.0
    """Ramp seconds after which a run that slips ``early_skating_margin`` times the limit ends;
    None: never."""
    early_skating_margin: float = 1.5
    plan_air_steps: bool = True
    """Re-initialise with the air steps planned and simulated in one rollout per cycle instead of
    tick by tick through ``env.step`` (the same targets within the IK's tolerance; 16 ms against
    27 ms for Wolfgang: a fall costs a re-initialisation, and most runs of a strict trial are
    falls)."""


NO_SHORTCUTS = Shortcuts(
    piece_seconds=float("inf"),
    end_overdriven=False,
    end_skating_at_ramp_end=False,
    early_skating_after=None,
    plan_air_steps=False,
)
"""The paper's runs: every run goes to its end."""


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
    skating_slip_single: float = 0.02
    """A run whose load-weighted slip in single support (:attr:`Plausibility.slip_single`, over
    the ramp) is above this does not count as walking: it scores as a fall, reason "skating"
    [m/s]. The one stance foot carries the robot, so its slip adds to the walking speed one to
    one; the default gait slips 0.005 m/s at 0.2 m/s on the grass, a box pushed at 0.8 μ·N
    creeps 0.14 mm/s."""
    skating_slip_double: float = 0.05
    """The same limit for double support (:attr:`Plausibility.slip_double`) [m/s]: two feet that
    push each other across the grass, a landing foot that arrives with speed. Double support is
    short (a fifth of a fast walk's stance), so a stance average would barely see it: the
    committed Wolfgang walk of the old contact model slid 0.15 m/s in double support at 0.45 m/s
    with a stance slip of 0.04."""
    overdrive_ratio: float = 1.05
    """A run whose fastest leg joint exceeds this multiple of its rated (no-load) speed
    (:attr:`Plausibility.peak_speed_ratio`) scores as a fall, reason "overdriving": its servos
    could not run it. 5 % above the figure leaves room for the back-driven overshoot of a foot
    strike; the old model's knees reached twice their rating."""

    shortcuts: Shortcuts = field(default_factory=Shortcuts)
    """What the ``fast`` ladder may cut short."""

    @property
    def distance_factor(self) -> float:
        """Integral of the ramp fractions [s]: 7.5 s for the paper's ramp."""
        return sum(duration * fraction for duration, fraction in self.ramp)

    @property
    def ramp_seconds(self) -> float:
        return sum(duration for duration, _ in self.ramp)

    def verdict(
        self, figures: Plausibility, *, slip_margin: float = 1.0, standing: bool = False
    ) -> str:
        """Why a real robot could not walk a run with these figures ("" if it could): feet that
        slip above ``slip_margin`` times a skating limit, or a leg joint beyond its rated speed.
        The standing test is judged for slip only: its fastest joints are those of the drop onto
        the grass, which no servo drives."""
        if reason := self.skating(figures, slip_margin=slip_margin):
            return reason
        return "" if standing else self.overdriving(figures)

    def skating(self, figures: Plausibility, *, slip_margin: float = 1.0) -> str:
        """Why feet that slip above ``slip_margin`` times a skating limit are skating ("" if
        they are not); a support phase under :data:`MIN_JUDGED_SHARE` of the ticks is not judged."""
        single_share = 1.0 - figures.double_share - figures.flight_share
        if (
            single_share >= MIN_JUDGED_SHARE
            and figures.slip_single > slip_margin * self.skating_slip_single
        ):
            return _slip_reason("single", figures.slip_single, self.skating_slip_single)
        if (
            figures.double_share >= MIN_JUDGED_SHARE
            and figures.slip_double > slip_margin * self.skating_slip_double
        ):
            return _slip_reason("double", figures.slip_double, self.skating_slip_double)
        return ""

    def overdriving(self, figures: Plausibility) -> str:
        """Why a leg joint beyond the overdrive limit overdrives its servo ("" if none does)."""
        if figures.peak_speed_ratio <= self.overdrive_ratio:
            return ""
        return (
            f"overdriving: leg joint at {figures.peak_speed_ratio:.2f} x its rated speed, "
            f"above {self.overdrive_ratio:g}"
        )


def _slip_reason(support: str, slip: float, limit: float) -> str:
    return f"skating: {support}-support slip {slip:.3f} m/s above {limit:g} m/s"


class TrialRunner:
    """The simulation of one parameter set: one env and one controller, reused for every run."""

    def __init__(
        self,
        robot: Robot,
        params: WalkParams,
        config: ProtocolConfig,
        seed: int,
        stabilizer: StabilizerConfig | None = None,
        shortcuts: Shortcuts = NO_SHORTCUTS,
        *,
        model: mujoco.MjModel | None = None,
        plans: SharedPlans | None = None,
        imu: ImuError | None = None,
    ) -> None:
        """``model`` replaces ``robot.make_model()`` (a perturbed robot); ``plans`` shares the
        open-loop plans with runners in lockstep (:class:`SharedPlans`); ``imu`` corrupts what
        the closed loop senses (seeded by ``seed``)."""
        self.robot = robot
        self.shortcuts = shortcuts
        self.params = params
        self.config = config
        self.env = QuinticWalkEnv(robot=robot, control_hz=config.control_hz, model=model)
        self.controller = WalkController(
            robot, params, control_dt=self.env.dt, stabilizer=stabilizer
        )
        self.seed = seed
        self._plans = plans
        self._imu = imu
        self._imu_rng = np.random.default_rng(seed)
        self.sim_seconds = 0.0
        self.engine_us = self.ik_us = self.physics_us = 0.0
        """Wall time of the engine, of the IK and of the physics over all runs so far [µs]."""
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
        self._rows = RunRows(PlausibilitySensors.from_model(model), self.env.dt)
        """The plausibility sensors' rows of the current run (while :attr:`_recording`)."""
        self._recording = False
        self._fallen = False
        """A fall awaits its re-initialisation (done before the next run, none after the last)."""

    def fell(self) -> None:
        """Note a fall: the robot is re-initialised before whatever comes next."""
        self._fallen = True

    def reinitialise(self) -> None:
        """:meth:`reinitialise_steps` with this runner's own physics."""
        drive(self, self.reinitialise_steps())

    def reinitialise_steps(self) -> Steps[None]:
        """Step in the air without gravity, then put the robot down in the pose of the params.

        The air steps bring the joints into the walk's own posture for this parameter set, so the
        first run starts as every later one does (the reference's initialisation).
        """
        self._fallen = False
        env, model = self.env, self.env.model
        obs, _ = env.reset(seed=self.seed, options={"params": self.params})
        self.controller.reset()
        if self._plans is not None:
            self._plans.release(self)
        model.opt.gravity[:] = 0.0
        env.place_base(height=AIR_HEIGHT, pitch=self.params.trunk_pitch)
        steps_per_cycle = max(1, round(1.0 / (self.params.freq * env.dt)))
        planned = self.shortcuts.plan_air_steps and self.controller.stabilizer is None
        for cycle in range(self.config.air_cycles):
            env.set_command(*AIR_COMMAND)
            self.controller.stop = cycle == self.config.air_cycles - 1
            if planned:
                yield self._plan(steps_per_cycle, AIR_COMMAND)[0]
                continue
            for _ in range(steps_per_cycle):
                obs, *_ = env.step(self.controller.act(obs))
        self.controller.stop = True
        model.opt.gravity[:] = self._gravity
        yield from self.reset_pose_steps()

    def reset_pose(self) -> None:
        """:meth:`reset_pose_steps` with this runner's own physics."""
        drive(self, self.reset_pose_steps())

    def reset_pose_steps(self) -> Steps[None]:
        """Put the trunk at (0, 0, trunk_height + drop) pitched by trunk_pitch; keep the joints
        (after a fall: re-initialise instead)."""
        if self._fallen:
            yield from self.reinitialise_steps()
            return
        height = self.params.trunk_height + RESET_HEIGHT_OFFSET
        self.env.place_base(height=height, pitch=self.params.trunk_pitch)

    def run(self, command: tuple[float, float, float]) -> _RunOutcome:
        """:meth:`run_steps` with this runner's own physics."""
        return drive(self, self.run_steps(command))

    def run_steps(self, command: tuple[float, float, float]) -> Steps[_RunOutcome]:
        """Drive one ramped run (or, with a zero command, the standing test).

        The loop talks to MuJoCo directly instead of through ``env.step``: the open-loop
        controller needs only the command, and building observations and infos every tick would
        cost as much as the controller itself. Open loop, the controller plans a chunk of ticks
        at once (:meth:`WalkController.plan`) and the physics then steps through it; with a
        stabilizer it acts per tick on the observation. Falls are judged from the trunk's free
        joint after every tick. The plausibility figures cover the ramp (the standing test:
        all of it), not the stop after it.
        """
        if self._fallen:
            yield from self.reinitialise_steps()
        env, config = self.env, self.config
        data, root = env.data, self._root
        standing = not any(command)
        schedule = (
            [(config.standing_seconds, 0.0)]
            if standing
            else [*self._pieces(config.ramp), (config.stop_seconds, 0.0)]
        )
        self.controller.stop = standing
        start_pos = data.qpos[root : root + 3].copy()
        self._last_yaw = start_yaw = float(yaws(data.qpos[None, root + 3 : root + 7])[0])
        self._yaw_total = 0.0
        self._time = data.time
        self._rows.clear()
        tick, ramp_time = 0, 0.0
        for duration, fraction in schedule:
            if fraction == 0.0:
                self.controller.stop = True
            self._recording = standing or fraction != 0.0
            piece = (tuple(fraction * c for c in command), round(duration / env.dt))
            if self.controller.stabilizer:
                ticks, reason = self._step_closed_loop(*piece)
            else:
                ticks, reason = yield from self._step_open_loop(*piece)
            tick += ticks
            if not reason and not standing and fraction != 0.0:
                ramp_time += duration
                reason = self._decided(ramp_time)
            if reason:
                self.sim_seconds += tick * env.dt
                return _RunOutcome(np.zeros(3), 0.0, True, reason, self._rows.figures())
        self.sim_seconds += tick * env.dt
        travelled = data.qpos[root : root + 3] - start_pos
        heading = rotation_z(-start_yaw) @ travelled
        return _RunOutcome(heading, self._yaw_total, False, "", self._rows.figures())

    def _pieces(self, ramp: tuple[tuple[float, float], ...]) -> list[tuple[float, float]]:
        """The ramp's segments cut into pieces of at most ``shortcuts.piece_seconds``, between
        which :meth:`_decided` looks at the run (the paper's runs: the segments unchanged)."""
        longest = self.shortcuts.piece_seconds
        pieces = []
        for duration, fraction in ramp:
            count = max(1, int(np.ceil(duration / longest - 1e-9)))
            pieces += [(duration / count, fraction)] * count
        return pieces

    def _decided(self, ramp_time: float) -> str:
        """The verdict of the rows so far, where the rest of the run cannot change it (or, under
        the early-skating bet, is unlikely to): "" while the run goes on."""
        shortcuts, config = self.shortcuts, self.config
        at_end = ramp_time >= config.ramp_seconds - 1e-9
        early = shortcuts.early_skating_after
        betting = early is not None and ramp_time >= early - 1e-9 and not at_end
        if not (shortcuts.end_overdriven or betting or shortcuts.end_skating_at_ramp_end):
            return ""
        figures = self._rows.figures()
        if figures is None:
            return ""
        if shortcuts.end_overdriven and (reason := config.overdriving(figures)):
            return reason
        if at_end and shortcuts.end_skating_at_ramp_end:
            return config.verdict(figures)
        if betting:
            return config.verdict(figures, slip_margin=shortcuts.early_skating_margin)
        return ""

    def _step_open_loop(self, command: tuple[float, ...], n: int) -> Steps[tuple[int, str]]:
        """``n`` ticks at ``command``; (ticks run, reason of a fall or "").

        Each chunk is planned at once, then simulated by `mujoco.rollout` without a Python step
        per tick; its tick states are checked afterwards, and a fall ends the run at the tick
        where it happened.
        """
        substeps = self.env.n_substeps
        done = 0
        while done < n:
            chunk = min(PLAN_CHUNK, n - done)
            actions, ik_errors = self._plan(chunk, command)  # type: ignore[arg-type]
            states, sensordata = yield actions
            tick_states = states[0, substeps - 1 :: substeps]
            ticks, reason = self._check(tick_states, ik_errors)
            if self._recording:  # the sensors of each tick's last step (module docstring)
                self._rows.add(
                    sensordata[0, substeps - 1 :: substeps][:ticks], self._qvel(tick_states[:ticks])
                )
            done += ticks
            if reason:
                return done, reason
        return done, ""

    def _plan(self, n: int, command: tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray]:
        """The open-loop plan of the next ``n`` ticks (:meth:`WalkController.plan`), from this
        runner's controller (its wall time added to the runner's) or the shared plans (which
        keep their own)."""
        if self._plans is not None:
            return self._plans.plan(self, n, command, stop=self.controller.stop)
        actions, ik_errors = self.controller.plan(n, command)
        self.engine_us += self.controller.engine_us * n
        self.ik_us += self.controller.ik_us * n
        return actions, ik_errors

    def simulate(self, actions: np.ndarray) -> Physics:
        """Step the physics through (ticks, nu) control targets with ``mujoco.rollout``, from the
        state of ``env.data``, which holds the last one afterwards; (states, sensordata) of every
        physics step."""
        model, data, substeps = self.env.model, self.env.data, self.env.n_substeps
        mujoco.mj_getState(model, data, self._state, _STATE)
        start = time.perf_counter()
        states, sensordata = self._rollout.rollout(
            model,
            data,
            self._state[None],
            np.repeat(actions, substeps, axis=0)[None],
            initial_warmstart=data.qacc_warmstart[None],
        )
        self.physics_us += (time.perf_counter() - start) * 1e6
        return states, sensordata

    def _step_closed_loop(self, command: tuple[float, ...], n: int) -> tuple[int, str]:
        """``n`` ticks of the stabilized controller, which reads the observation every tick."""
        env, controller = self.env, self.controller
        state = self._state
        for done in range(1, n + 1):
            observation = {**env.observation(), "command": command}
            if self._imu is not None:
                observation = self._imu.corrupt(observation, self._imu_rng)
            env.data.ctrl[:] = controller.act(observation)
            self.engine_us += controller.engine_us
            self.ik_us += controller.ik_us
            mujoco.mj_step(env.model, env.data, nstep=env.n_substeps)
            mujoco.mj_getState(env.model, env.data, state, _STATE)
            if self._recording:
                self._rows.add(env.data.sensordata[None].copy(), env.data.qvel[None].copy())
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

    def _qvel(self, states: np.ndarray) -> np.ndarray:
        """(T, nv) ``qvel`` of `_STATE` rows (time, qpos, qvel, ...)."""
        start = 1 + self.env.model.nq
        return states[:, start : start + self.env.model.nv]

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
    plausibility: Plausibility | None
    """The run's figures; None when it failed before a tick was recorded."""


_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
"""The state a rollout starts from and records: time, qpos, qvel, act, mocap and plugins."""
