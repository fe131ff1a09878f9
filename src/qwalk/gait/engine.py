"""The walk engine: state machine, footstep placement, quintic trajectories and odometry.

A re-implementation of the open-loop pattern generator of the Bit-Bots quintic walk (Bestmann &
Zhang, RoboCup 2022). Every tick, :meth:`WalkEngine.update` advances the walk phase and evaluates
twelve quintic splines: the pose of the trunk and of the flying foot, both in the frame of the
current support sole (x forward, y left, z up, origin on the sole plane).

Time. ``phase`` ∈ [0, 1) covers one walk cycle of two half steps and advances by ``dt·freq``. The
left foot supports while ``phase < 0.5``, the right foot while ``phase >= 0.5``. Each half step
lasts ``H = 1/(2·freq)`` and starts with ``double_support_ratio·H`` of double support. The splines
are rebuilt at the start of every half step, so commands and parameter changes take effect there;
:meth:`WalkEngine.replan_step` moves the current footstep mid-swing.

Continuity. A new half step's splines start from the old ones' position, velocity and acceleration
at the end of the old half step, re-expressed in the new support frame; the support frame is the
landed foot's pose projected flat (x, y, z, yaw). Poses are therefore C2-continuous in one world
frame (the "start frame", see :attr:`WalkEngine.odometry`).

Differences from the reference implementation (``bitbots_quintic_walk``), all deliberate:

- ``request_kick(left=True)`` makes the *left* foot kick (bitbots' ``requestKick(true)`` kicks
  with the right foot).
- PAUSED brings the pose of the end of the step to rest (bitbots replays the start of the previous
  half step): the trunk stops, the other foot is set flat on the support plane
  (:meth:`~qwalk.gait.halfstep.HalfStep.settle`), and walking resumes with a fresh half step
  from that pose.
- The end state of a half step is taken at its end ``H`` when the phase runs past it, and at the
  current trajectory time ``H·((phase mod 0.5)/0.5)`` when :meth:`WalkEngine.end_step` ends it
  early. bitbots saves at the previous tick's time (losing up to one tick of trajectory time per
  half step) and uses ``factor = last_phase`` in the second half cycle.
- Saved velocities are rotated by the inverse of the support change (bitbots' paper-era code used
  the forward rotation); Euler-angle rates are invariant under the flat (yaw-only) frame change.
- The trunk always starts from the saved state: bitbots starts the trunk x of START_MOVEMENT and
  START_STEP at 0, a jump of ``trunk_x_offset``.
- START_MOVEMENT has no lateral support apex, and START_MOVEMENT and START_STEP have no roll,
  pitch or yaw support apex (bitbots already omits it for x there): with the usual
  ``first_step_trunk_phase = -0.5`` that apex lies 0.5·DS (about 4 ms) after the start, and the
  trunk jumped sideways by ``trunk_swing·foot_distance/2`` and turned by half the first step's yaw.
- The new support frame is the landed foot's pose projected flat, and odometry integrates that
  pose (bitbots: the full pose, and the planned step); they differ only after :meth:`end_step`.
- The turn term of the trunk's support point uses ``|step yaw|`` like the next point does (bitbots
  uses ``|step z|`` there).
- A ``dt`` longer than half a step (``dt·freq > 0.5``, bitbots: 0.5001) skips the update with a
  warning, so that no half step can be skipped unseen.
"""

from __future__ import annotations

import warnings

import numpy as np

from qwalk.errors import ParameterError
from qwalk.gait.footsteps import (
    chain,
    flat_pose,
    land,
    start_to_support,
    step_orders,
    trunk_odometry,
)
from qwalk.gait.halfstep import HalfStep, plan_poses
from qwalk.gait.knots import StepPlan, standing
from qwalk.gait.output import WalkOutput, WalkPlan, WalkState
from qwalk.gait.params import WalkParams
from qwalk.gait.transitions import Requests, next_state

__all__ = ["WalkEngine"]

ZERO_DT = 1e-4
"""Time step [s] used when ``update`` is called with ``dt == 0`` (as bitbots does)."""

_STEP_STATES = (
    WalkState.START_MOVEMENT,
    WalkState.START_STEP,
    WalkState.WALKING,
    WalkState.KICK,
    WalkState.STOP_STEP,
)
"""States whose half step is built from footstep knots (the others hold or return to standing)."""


def _checked(params: object) -> WalkParams:
    """``params`` if it is a :class:`WalkParams`; else a :class:`~qwalk.errors.ParameterError`."""
    if not isinstance(params, WalkParams):
        raise ParameterError(f"params must be a WalkParams, got {type(params).__name__}")
    return params


def _checked_reach(foot_reach: float) -> float:
    """``foot_reach`` as a float if it is >= 0; else a :class:`~qwalk.errors.ParameterError`."""
    if not foot_reach >= 0.0:
        raise ParameterError(f"foot_reach must be >= 0, got {foot_reach}")
    return float(foot_reach)


class WalkEngine:
    """Omnidirectional quintic-spline walk: ``update(dt, cmd, stop)`` once per control tick.

    Args:
        params: the walk parameters (defaults: :class:`~qwalk.gait.params.WalkParams`).
        foot_reach: a turned foot's clearance reach [m] (:func:`~qwalk.gait.footsteps.footstep`).

    The command ``cmd = (vx [m/s], vy [m/s], wz [rad/s])`` is mapped to a footstep at the start of
    each half step: ``step_x = vx·H·x_speed_multiplier + x_bias``,
    ``step_y = 2·vy·H·y_speed_multiplier + y_bias`` (only every second step goes sideways),
    ``step_yaw = wz·H·yaw_speed_multiplier + yaw_bias``, each clamped to ``±max_step_*`` and
    (x, y) to the norm ``max_step_xy`` (0: no limit). The flying foot then goes to
    ``x = step_x - s·sin(step_yaw/2)·foot_distance``, ``y = s·cos(step_yaw/2)·foot_distance``
    (+ ``step_y`` only if that moves the foot outwards), ``yaw = step_yaw`` relative to the
    support foot, where s = +1 when the left foot flies. A zero command steps in place; only
    ``stop=True`` stops.
    """

    def __init__(self, params: WalkParams | None = None, *, foot_reach: float = 0.0) -> None:
        self._params = WalkParams() if params is None else _checked(params)
        self._pending: WalkParams | None = None
        self._foot_reach = _checked_reach(foot_reach)
        self.reset()

    @property
    def params(self) -> WalkParams:
        """The latest parameters set; a new value takes effect at the next half step (or reset)."""
        return self._params if self._pending is None else self._pending

    @params.setter
    def params(self, params: WalkParams) -> None:
        self._pending = _checked(params)

    @property
    def state(self) -> WalkState:
        """The current state of the state machine."""
        return self._state

    @property
    def output(self) -> WalkOutput:
        """The output of the last tick (of :meth:`update` or :meth:`plan`)."""
        return self._output

    @property
    def odometry(self) -> tuple[float, float, float]:
        """``(x [m], y [m], yaw [rad])`` of the trunk in the start frame.

        The start frame is the trunk's standing pose at :meth:`reset`, projected onto the sole
        plane. It is integrated from the footsteps: at each support change the new support sole's
        pose is the landed foot's pose in the old support frame.
        """
        return trunk_odometry(self._world_support, self._output.trunk_xyzrpy)

    @property
    def start_to_support(self) -> np.ndarray:
        """(4, 4) pose of the current support sole in the start frame (see :attr:`odometry`)."""
        return start_to_support(self._world_support)

    def reset(self) -> None:
        """Stand still in IDLE at phase 0 (left support), with odometry, requests and phase rest
        cleared.

        Pending parameters take effect now.
        """
        if self._pending is not None:
            self._params, self._pending = self._pending, None
        p = self._params
        self._state = WalkState.IDLE
        self._phase = 0.0
        self._t = 0.0
        self._left_support = True
        self._cmd = (0.0, 0.0, 0.0)
        self._stop = True
        self._requests = Requests()
        self._phase_rest = False
        trunk, foot = standing(p, 1.0)
        self._half = HalfStep.hold(trunk, foot)
        # The start frame is the standing trunk on the ground: the left sole lies at
        # -(trunk_x_offset, trunk_y_offset - foot_distance/2) in it.
        self._world_support = (-trunk[0], -trunk[1], 0.0, 0.0)
        self._output = self._evaluate()

    def request_kick(self, left: bool) -> None:
        """Kick with the left foot (``left=True``) or the right foot at its next step.

        The kick starts at the first half step in WALKING whose flying foot is that foot; the
        foot goes ``kick_length`` past its step target at ``kick_phase``. (bitbots'
        ``requestKick(true)`` kicks with the *right* foot; qwalk names the kicking foot.)
        """
        if left:
            self._requests.kick_left = True
        else:
            self._requests.kick_right = True

    def request_pause(self) -> None:
        """Pause at the end of the current half step in WALKING: stand in double support for
        ``pause_duration`` seconds, the pose brought to rest
        (:meth:`~qwalk.gait.halfstep.HalfStep.settle`); a new request during the pause restarts
        the timer."""
        self._requests.pause_requested = True

    def request_single_step(self) -> None:
        """Make one step with the command of the next ``update``, then stop.

        From IDLE: a start movement, one step (of the right foot if the command's step_y < 0,
        else of the left foot), a stop step and a stop movement, whatever ``stop`` says. While
        walking, the request ends the walk like ``stop``.
        """
        self._requests.single_step = True

    def set_phase_rest(self, on: bool) -> None:
        """Phase rest: while on, a WALKING half step does not end by time; the phase (and the
        output) stay at the last tick before the end until :meth:`end_step` is called (the foot
        has touched the ground)."""
        self._phase_rest = bool(on)

    def end_step(self) -> None:
        """End the current half step now (phase reset, e.g. on early foot contact).

        The next half step starts from the current poses at the current trajectory time. Does
        nothing in IDLE and PAUSED.
        """
        if self._state in (WalkState.IDLE, WalkState.PAUSED):
            return
        self._phase = 0.5 if self._phase < 0.5 else 0.0
        self._finish_half_step(self._t)
        self._t = 0.0
        self._output = self._evaluate()

    def replan_step(self, cmd: tuple[float, float, float]) -> bool:
        """Move the footstep of the current half step to that of ``cmd``, mid-swing.

        The half step is built again from the state it started from, towards the footstep of
        ``cmd`` (as if ``cmd`` had been given at its start), and the flying foot and the trunk
        are joined to the new knots from their current position, velocity and acceleration: no
        jump, and the foot lands on the new target at the half step's original end. So a push
        in mid-swing is answered by this step, not the next one (footstep adaptation,
        :class:`qwalk.control.FootstepConfig`).

        Only in WALKING, after the double support and before the foot is put down; elsewhere
        nothing changes. Returns whether the step was replanned.
        """
        if self._state is not WalkState.WALKING:
            return False
        half = self._half.replanned(self._t, (float(cmd[0]), float(cmd[1]), float(cmd[2])))
        if half is None:
            return False
        self._half = half
        return True

    def update(
        self,
        dt: float,
        cmd: tuple[float, float, float] = (0.0, 0.0, 0.0),
        stop: bool = False,
    ) -> WalkOutput:
        """Advance the walk by ``dt`` [s] and return the poses at the new time.

        Args:
            dt: time step [s]. 0 is taken as :data:`ZERO_DT`; a negative ``dt`` or one longer
                than half a step (``dt·freq > 0.5``, with a warning) changes nothing.
            cmd: goal velocity ``(vx [m/s], vy [m/s], wz [rad/s])``, x forward and y left;
                it shapes the footstep of the next half step.
            stop: stop walking (finish with a stop step and stop movement) or stay in IDLE.

        Returns:
            The :class:`WalkOutput` of this tick.
        """
        if self._advance(dt, cmd, stop):
            self._output = self._evaluate()
        return self._output

    def plan(
        self,
        dt: float,
        n: int,
        cmd: tuple[float, float, float] = (0.0, 0.0, 0.0),
        stop: bool = False,
    ) -> WalkPlan:
        """``n`` calls of :meth:`update` at once, the poses evaluated in bulk per half step.

        The state machine advances tick by tick exactly as in ``update``; only the spline
        evaluation, the larger part of a tick, is batched. For open-loop use, where nothing
        reacts to the poses while they are planned (the optimizer's trials).

        Returns:
            The poses of the ``n`` ticks; :attr:`odometry` and the next ``update`` continue from
            the last one.
        """
        times = np.empty(n)
        left = np.empty(n, dtype=bool)
        segments: list[tuple[int, HalfStep]] = []
        for i in range(n):
            self._advance(dt, cmd, stop)
            if not segments or segments[-1][1] is not self._half:
                segments.append((i, self._half))
            times[i] = self._t
            left[i] = self._left_support
        self._output = self._evaluate()
        return plan_poses(segments, times, left)

    def _advance(self, dt: float, cmd: tuple[float, float, float], stop: bool) -> bool:
        """The state machine part of :meth:`update`; whether the poses are to be re-evaluated."""
        vx, vy, wz = cmd
        self._cmd = (float(vx), float(vy), float(wz))
        self._stop = bool(stop)
        if dt < 0.0:
            return False
        if dt == 0.0:
            dt = ZERO_DT
        freq = self._params.freq
        if dt * freq > 0.5:
            warnings.warn(
                f"dt = {dt:g} s is longer than half a step ({0.5 / freq:g} s); update skipped",
                RuntimeWarning,
                stacklevel=2,
            )
            return False
        state, requests = self._state, self._requests
        if state is WalkState.IDLE:
            if self._stop and not requests.single_step:
                return False
            if requests.single_step:
                requests.single_step_stop = True
                # Start with the support that lets the first real step go outwards.
                goes_right = step_orders(self._params, self._cmd)[1] < 0.0
                self._phase = 0.5 if goes_right else 0.0
                if (self._phase < 0.5) != self._left_support:
                    self._transition(WalkState.IDLE, self._t)
            self._transition(WalkState.START_MOVEMENT, self._t)
        elif state is WalkState.PAUSED:
            # A request restarts the timer at once, so the pause ends pause_duration after the
            # last one (not a whole pause_duration after the first one ran out).
            requests.time_paused = dt if requests.pause_requested else requests.time_paused + dt
            requests.pause_requested = False
            if requests.time_paused < self._params.pause_duration:
                self._t += dt  # the pause settles (HalfStep.settle), then holds
                return True
            self._transition(WalkState.WALKING, self._t)
        freq = self._params.freq
        last = self._phase
        phase = last + dt * freq
        end = 0.5 if last < 0.5 else 1.0
        if phase >= end:
            if self._phase_rest and self._state is WalkState.WALKING:
                return False
            overshoot = (phase - end) / freq  # time already spent in the next half step [s]
            self._phase = end if end < 1.0 else 0.0
            self._finish_half_step(0.5 / freq)
            if self._state is WalkState.PAUSED:
                overshoot = 0.0  # the pause settles from the exact end of the step
            freq = self._params.freq
            phase = self._phase + overshoot * freq
        self._phase = phase
        self._t = (phase - 0.5 if phase >= 0.5 else phase) / freq
        return True

    # -- state machine ---------------------------------------------------------------------

    def _finish_half_step(self, t_save: float) -> None:
        """Leave the current half step (its trajectories evaluated at ``t_save`` [s]) for the
        next state. ``self._phase`` is already at the start of the new half step."""
        nxt = next_state(self._state, self._requests, self._stop, self._phase >= 0.5)
        self._transition(nxt, t_save)

    def _transition(self, state: WalkState, t_save: float) -> None:
        """Enter ``state`` and build its half step from the poses at ``t_save`` [s] of the
        current trajectories, changing the support frame if the phase changed its half."""
        trunk_state = self._half.trunk.state(t_save)
        foot_state = self._half.foot.state(t_save)
        if self._pending is not None:
            self._params, self._pending = self._pending, None
        p = self._params
        left_support = self._phase < 0.5
        if left_support != self._left_support:
            # The flying foot lands and becomes the support; the old support foot flies.
            landed = flat_pose(foot_state)
            trunk_state, foot_state, last = land(trunk_state, landed)
            self._world_support = chain(self._world_support, landed)
            self._left_support = left_support
        else:
            last = flat_pose(foot_state)
        self._state = state
        if state in _STEP_STATES:
            reach = self._foot_reach
            plan = StepPlan(p, state, trunk_state, foot_state, last, self._left_support, reach)
            self._half = HalfStep.step(plan, self._cmd)
        elif state is WalkState.STOP_MOVEMENT:
            self._half = HalfStep.stop_movement(p, trunk_state, foot_state, self._left_support)
        elif state is WalkState.PAUSED:
            self._half = HalfStep.settle(p, trunk_state, foot_state)
        else:
            trunk, foot = tuple(a[0] for a in trunk_state), tuple(a[0] for a in foot_state)
            self._half = HalfStep.hold(trunk, foot)

    # -- output ----------------------------------------------------------------------------

    def _evaluate(self) -> WalkOutput:
        """The output at the current phase and trajectory time."""
        return self._half.output(self._state, self._phase, self._t, self._left_support)
