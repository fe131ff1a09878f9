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
- PAUSED holds the pose at the moment the pause began (bitbots replays the start of the previous
  half step), and walking resumes with a fresh half step from that pose.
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

import math
import warnings
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from qwalk.errors import ParameterError
from qwalk.gait.params import WalkParams
from qwalk.gait.splines import MIN_INTERVAL, PoseSpline

__all__ = ["WalkEngine", "WalkOutput", "WalkPlan", "WalkState"]

ZERO_DT = 1e-4
"""Time step [s] used when ``update`` is called with ``dt == 0`` (as bitbots does)."""

State6 = tuple[tuple[float, float, float], ...]
"""Six ``(pos, vel, acc)`` triples in the axis order x, y, z, roll, pitch, yaw."""

Footstep = tuple[float, float, float, float]
"""A foot pose ``(x [m], y [m], z [m], yaw [rad])`` relative to the support sole."""

_Knots = list[list[tuple[float, ...]]]
"""Six knot lists (x, y, z, roll, pitch, yaw) of a :class:`~qwalk.gait.splines.PoseSpline`."""


class WalkState(IntEnum):
    """States of the walk state machine (numbers as in bitbots)."""

    IDLE = 0
    """Standing still; a command without ``stop`` starts walking."""
    START_MOVEMENT = 1
    """A half step in double support in which only the trunk shifts over the support foot."""
    START_STEP = 2
    """The first real step (first-step trunk phase and swing factor)."""
    WALKING = 3
    """Normal steps."""
    PAUSED = 4
    """Holding the pose for ``pause_duration`` after a pause request."""
    KICK = 5
    """A step in which the flying foot kicks forward by ``kick_length``."""
    STOP_STEP = 6
    """The flying foot steps next to the support foot."""
    STOP_MOVEMENT = 7
    """Both feet down; the trunk returns to the standing pose."""


@dataclass(frozen=True, kw_only=True, slots=True)
class WalkOutput:
    """What the engine returns at each tick. Poses are in the current support-sole frame.

    Attributes:
        state: the state of the state machine.
        phase: walk phase in [0, 1); left support while < 0.5.
        half_step_time: time since the start of the current half step [s].
        left_support: whether the left foot is the support foot.
        double_support: whether both feet are on the ground.
        support_to_trunk: (4, 4) pose of the trunk in the support-sole frame [m].
        support_to_flying: (4, 4) pose of the flying sole in the support-sole frame [m].
        trunk_xyzrpy: the trunk pose as ``(x, y, z [m], roll, pitch, yaw [rad])``, support frame.
        flying_xyzrpy: the flying-sole pose likewise. Rotations are Rz(yaw)·Ry(pitch)·Rx(roll).
    """

    state: WalkState
    phase: float
    half_step_time: float
    left_support: bool
    double_support: bool
    support_to_trunk: np.ndarray
    support_to_flying: np.ndarray
    trunk_xyzrpy: tuple[float, float, float, float, float, float]
    flying_xyzrpy: tuple[float, float, float, float, float, float]

    @property
    def step_fraction(self) -> float:
        """How far the current half step is, by phase, in [0, 1)."""
        return (self.phase % 0.5) / 0.5

    def trunk_to_soles(self) -> tuple[np.ndarray, np.ndarray]:
        """The (4, 4) poses of the left and the right sole in the trunk frame (the IK targets).

        ``trunk_to_support = support_to_trunk⁻¹`` and
        ``trunk_to_flying = support_to_trunk⁻¹ · support_to_flying``.
        """
        rotation = self.support_to_trunk[:3, :3]
        trunk_to_support = np.eye(4)
        trunk_to_support[:3, :3] = rotation.T
        trunk_to_support[:3, 3] = -rotation.T @ self.support_to_trunk[:3, 3]
        trunk_to_flying = trunk_to_support @ self.support_to_flying
        if self.left_support:
            return trunk_to_support, trunk_to_flying
        return trunk_to_flying, trunk_to_support


@dataclass(frozen=True, kw_only=True)
class WalkPlan:
    """The poses of ``n`` consecutive ticks (:meth:`WalkEngine.plan`), in the support frames.

    Attributes:
        trunk_xyzrpy: (n, 6) trunk poses as in :attr:`WalkOutput.trunk_xyzrpy`.
        flying_xyzrpy: (n, 6) flying-sole poses likewise.
        left_support: (n,) whether the left foot is the support foot.
    """

    trunk_xyzrpy: np.ndarray
    flying_xyzrpy: np.ndarray
    left_support: np.ndarray

    def trunk_to_soles(self) -> tuple[np.ndarray, np.ndarray]:
        """(n, 4, 4) poses of the left and the right sole in the trunk frame, per tick."""
        support_to_trunk = _pose_matrices(self.trunk_xyzrpy)
        support_to_flying = _pose_matrices(self.flying_xyzrpy)
        rotation_t = np.swapaxes(support_to_trunk[:, :3, :3], 1, 2)
        trunk_to_support = np.zeros_like(support_to_trunk)
        trunk_to_support[:, :3, :3] = rotation_t
        position = support_to_trunk[:, :3, 3]
        trunk_to_support[:, :3, 3] = -np.einsum("nij,nj->ni", rotation_t, position)
        trunk_to_support[:, 3, 3] = 1.0
        trunk_to_flying = trunk_to_support @ support_to_flying
        left = self.left_support[:, None, None]
        return (
            np.where(left, trunk_to_support, trunk_to_flying),
            np.where(left, trunk_to_flying, trunk_to_support),
        )


def _pose_matrices(xyzrpy: np.ndarray) -> np.ndarray:
    """(n, 4, 4) transforms of (n, 6) positions and RPY angles, as `_pose_matrix` per row."""
    x, y, z, roll, pitch, yaw = xyzrpy.T
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    out = np.zeros((len(xyzrpy), 4, 4))
    out[:, 0] = np.stack((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, x), axis=-1)
    out[:, 1] = np.stack((sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, y), axis=-1)
    out[:, 2] = np.stack((-sp, cp * sr, cp * cr, z), axis=-1)
    out[:, 3, 3] = 1.0
    return out


def _pose_matrix(x: float, y: float, z: float, roll: float, pitch: float, yaw: float) -> np.ndarray:
    """(4, 4) homogeneous transform of a position and RPY angles, R = Rz(yaw)·Ry(pitch)·Rx(roll)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        (
            (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, x),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, y),
            (-sp, cp * sr, cp * cr, z),
            (0.0, 0.0, 0.0, 1.0),
        )
    )


def _wrap(angle: float) -> float:
    """``angle`` [rad] wrapped to [-π, π)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _clamp(value: float, limit: float) -> float:
    """``value`` clamped to [-limit, limit]."""
    return max(-limit, min(limit, value))


def _reexpress(state: State6, x: float, y: float, z: float, yaw: float) -> State6:
    """A pose state (pos, vel, acc per axis) in the frame of the flat pose (x, y, z, yaw).

    Positions are moved and rotated by the inverse transform, linear velocities and
    accelerations rotated by the inverse rotation Rz(-yaw). For a yaw-only frame change,
    Rz(-yaw)·Rz(ψ)·Ry(θ)·Rx(φ) = Rz(ψ - yaw)·Ry(θ)·Rx(φ): roll and pitch and every Euler rate
    stay, the yaw angle loses ``yaw``.
    """
    (px, vx, ax), (py, vy, ay), (pz, vz, az), roll, pitch, (pyaw, vyaw, ayaw) = state
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = px - x, py - y
    return (
        (c * dx + s * dy, c * vx + s * vy, c * ax + s * ay),
        (-s * dx + c * dy, -s * vx + c * vy, -s * ax + c * ay),
        (pz - z, vz, az),
        roll,
        pitch,
        (pyaw - yaw, vyaw, ayaw),
    )


def _standing(p: WalkParams, support_sign: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Standing trunk and flying-foot poses (x, y, z, roll, pitch, yaw) in the support frame.

    ``support_sign`` is +1 for left support (the other foot lies at y = -foot_distance).
    """
    trunk = (
        p.trunk_x_offset,
        -support_sign * 0.5 * p.foot_distance + p.trunk_y_offset,
        p.trunk_height,
        0.0,
        p.trunk_pitch,
        0.0,
    )
    foot = (0.0, -support_sign * p.foot_distance, 0.0, 0.0, 0.0, 0.0)
    return trunk, foot


@dataclass(frozen=True, slots=True)
class _StepPlan:
    """What a stepping half step was built from, kept so that it can be built again for
    another footstep (:meth:`WalkEngine.replan_step`)."""

    params: WalkParams
    state: WalkState
    trunk_state: State6
    foot_state: State6
    last: Footstep


def _put_down_time(p: WalkParams, ds: float) -> float:
    """When the flying foot is put down in a half step whose double support lasts ``ds`` [s]."""
    return ds + (0.5 / p.freq - ds) * p.foot_put_down_phase


def _join(knots: _Knots, t: float, state: State6) -> PoseSpline:
    """The pose spline that starts at time ``t`` [s] from ``state`` (pos, vel, acc per axis) and
    then follows the knots after ``t``: continuous up to the acceleration at ``t``."""
    return PoseSpline.from_knots(
        [
            [(t, *start), *(knot for knot in axis if knot[0] > t + MIN_INTERVAL)]
            for axis, start in zip(knots, state, strict=True)
        ]
    )


_STEP_STATES = (
    WalkState.START_MOVEMENT,
    WalkState.START_STEP,
    WalkState.WALKING,
    WalkState.KICK,
    WalkState.STOP_STEP,
)
"""States whose half step is built from footstep knots (the others hold or return to standing)."""


class WalkEngine:
    """Omnidirectional quintic-spline walk: ``update(dt, cmd, stop)`` once per control tick.

    Args:
        params: the walk parameters (defaults: :class:`~qwalk.gait.params.WalkParams`).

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

    def __init__(self, params: WalkParams | None = None) -> None:
        self._params = WalkParams() if params is None else self._checked(params)
        self._pending: WalkParams | None = None
        self.reset()

    @staticmethod
    def _checked(params: object) -> WalkParams:
        if not isinstance(params, WalkParams):
            raise ParameterError(f"params must be a WalkParams, got {type(params).__name__}")
        return params

    @property
    def params(self) -> WalkParams:
        """The latest parameters set; a new value takes effect at the next half step (or reset)."""
        return self._params if self._pending is None else self._pending

    @params.setter
    def params(self, params: WalkParams) -> None:
        self._pending = self._checked(params)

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
        wx, wy, _, wyaw = self._world_support
        tx, ty, _, _, _, tyaw = self._output.trunk_xyzrpy
        c, s = math.cos(wyaw), math.sin(wyaw)
        return (wx + c * tx - s * ty, wy + s * tx + c * ty, _wrap(wyaw + tyaw))

    @property
    def start_to_support(self) -> np.ndarray:
        """(4, 4) pose of the current support sole in the start frame (see :attr:`odometry`)."""
        x, y, z, yaw = self._world_support
        return _pose_matrix(x, y, z, 0.0, 0.0, yaw)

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
        self._single_step = False
        self._single_step_stop = False
        self._kick_left = False
        self._kick_right = False
        self._pause_requested = False
        self._time_paused = 0.0
        self._phase_rest = False
        self._step_plan: _StepPlan | None = None
        trunk, foot = _standing(p, 1.0)
        self._hold(trunk, foot)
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
            self._kick_left = True
        else:
            self._kick_right = True

    def request_pause(self) -> None:
        """Pause at the end of the current half step in WALKING, holding the pose for
        ``pause_duration`` seconds (a new request during the pause restarts the timer)."""
        self._pause_requested = True

    def request_single_step(self) -> None:
        """Make one step with the command of the next ``update``, then stop.

        From IDLE: a start movement, one step (of the right foot if the command's step_y < 0,
        else of the left foot), a stop step and a stop movement, whatever ``stop`` says. While
        walking, the request ends the walk like ``stop``.
        """
        self._single_step = True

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
        :class:`qwalk.control.stabilizer.FootstepConfig`).

        Only in WALKING, after the double support and before the foot is put down; elsewhere
        nothing changes. Returns whether the step was replanned.
        """
        plan = self._step_plan
        if self._state is not WalkState.WALKING or plan is None or self._t < self._ds_end:
            return False
        p = plan.params
        if self._t >= _put_down_time(p, self._ds_end):
            return False
        step = self._step_orders(p, (float(cmd[0]), float(cmd[1]), float(cmd[2])))
        foot, trunk = self._step_knots(plan, self._footstep(p, step))
        self._foot = _join(foot, self._t, self._foot.state(self._t))
        self._trunk = _join(trunk, self._t, self._trunk.state(self._t))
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
        segments: list[tuple[int, PoseSpline, PoseSpline]] = []
        for i in range(n):
            self._advance(dt, cmd, stop)
            if not segments or segments[-1][1:] != (self._trunk, self._foot):
                segments.append((i, self._trunk, self._foot))
            times[i] = self._t
            left[i] = self._left_support
        trunk, foot = np.empty((n, 6)), np.empty((n, 6))
        bounds = [start for start, _, _ in segments[1:]] + [n]
        for (start, trunk_spline, foot_spline), end in zip(segments, bounds, strict=True):
            trunk[start:end] = trunk_spline(times[start:end])
            foot[start:end] = foot_spline(times[start:end])
        self._output = self._evaluate()
        return WalkPlan(trunk_xyzrpy=trunk, flying_xyzrpy=foot, left_support=left)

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
        state = self._state
        if state is WalkState.IDLE:
            if self._stop and not self._single_step:
                return False
            if self._single_step:
                self._single_step_stop = True
                # Start with the support that lets the first real step go outwards.
                goes_right = self._step_orders(self._params, self._cmd)[1] < 0.0
                self._phase = 0.5 if goes_right else 0.0
                if (self._phase < 0.5) != self._left_support:
                    self._transition(WalkState.IDLE, self._t)
            self._transition(WalkState.START_MOVEMENT, self._t)
        elif state is WalkState.PAUSED:
            self._time_paused += dt
            if self._time_paused < self._params.pause_duration:
                return False
            if self._pause_requested:
                self._pause_requested = False
                self._time_paused = 0.0
                return False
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
                overshoot = 0.0  # the pause holds the pose from the exact end of the step
            freq = self._params.freq
            phase = self._phase + overshoot * freq
        self._phase = phase
        self._t = (phase - 0.5 if phase >= 0.5 else phase) / freq
        return True

    # -- state machine ---------------------------------------------------------------------

    def _finish_half_step(self, t_save: float) -> None:
        """Leave the current half step (its trajectories evaluated at ``t_save`` [s]) for the
        next state. ``self._phase`` is already at the start of the new half step."""
        state = self._state
        stop = self._stop or self._single_step_stop
        if state is WalkState.START_MOVEMENT:
            nxt = (
                WalkState.STOP_MOVEMENT if stop and not self._single_step else WalkState.START_STEP
            )
        elif state is WalkState.START_STEP:
            nxt = WalkState.STOP_STEP if stop or self._single_step else WalkState.WALKING
            self._single_step = False
        elif state is WalkState.WALKING:
            left_flies = self._phase >= 0.5
            if self._pause_requested:
                self._pause_requested = False
                self._time_paused = 0.0
                nxt = WalkState.PAUSED
            elif (self._kick_left and left_flies) or (self._kick_right and not left_flies):
                self._kick_left = self._kick_right = False
                nxt = WalkState.KICK
            elif stop or self._single_step:
                self._single_step = False
                nxt = WalkState.STOP_STEP
            else:
                nxt = WalkState.WALKING
        elif state is WalkState.KICK:
            nxt = WalkState.WALKING
        elif state is WalkState.STOP_STEP:
            nxt = WalkState.STOP_MOVEMENT
        else:
            nxt = WalkState.IDLE
            self._single_step_stop = False
        self._transition(nxt, t_save)

    def _transition(self, state: WalkState, t_save: float) -> None:
        """Enter ``state`` and build its half step from the poses at ``t_save`` [s] of the
        current trajectories, changing the support frame if the phase changed its half."""
        trunk_state = self._trunk.state(t_save)
        foot_state = self._foot.state(t_save)
        if self._pending is not None:
            self._params, self._pending = self._pending, None
        p = self._params
        left_support = self._phase < 0.5
        if left_support != self._left_support:
            # The flying foot lands and becomes the support; the old support foot flies.
            fx, fy, fz, fyaw = (
                foot_state[0][0],
                foot_state[1][0],
                foot_state[2][0],
                foot_state[5][0],
            )
            trunk_state = _reexpress(trunk_state, fx, fy, fz, fyaw)
            c, s = math.cos(fyaw), math.sin(fyaw)
            last = (-(c * fx + s * fy), s * fx - c * fy, -fz, -fyaw)
            foot_state = (
                (last[0], 0.0, 0.0),
                (last[1], 0.0, 0.0),
                (last[2], 0.0, 0.0),
                (0.0, 0.0, 0.0),
                (0.0, 0.0, 0.0),
                (last[3], 0.0, 0.0),
            )
            wx, wy, wz, wyaw = self._world_support
            wc, ws = math.cos(wyaw), math.sin(wyaw)
            self._world_support = (
                wx + wc * fx - ws * fy,
                wy + ws * fx + wc * fy,
                wz + fz,
                _wrap(wyaw + fyaw),
            )
            self._left_support = left_support
        else:
            last = (foot_state[0][0], foot_state[1][0], foot_state[2][0], foot_state[5][0])
        self._state = state
        if state in _STEP_STATES:
            self._build_step(p, state, trunk_state, foot_state, last)
        elif state is WalkState.STOP_MOVEMENT:
            self._build_stop_movement(p, trunk_state, foot_state)
        else:
            self._hold(tuple(a[0] for a in trunk_state), tuple(a[0] for a in foot_state))

    # -- trajectories ----------------------------------------------------------------------

    def _hold(self, trunk: tuple[float, ...], foot: tuple[float, ...]) -> None:
        """Constant trajectories at the given poses, both feet down (IDLE, PAUSED)."""
        self._trunk = PoseSpline.from_knots([[(0.0, v)] for v in trunk])
        self._foot = PoseSpline.from_knots([[(0.0, v)] for v in foot])
        self._ds_end = math.inf

    def _build_stop_movement(self, p: WalkParams, trunk_state: State6, foot_state: State6) -> None:
        """Both feet down; the foot (if displaced) and the trunk go to standing, reached at H."""
        half = 0.5 / p.freq
        trunk, foot = _standing(p, 1.0 if self._left_support else -1.0)
        self._trunk = PoseSpline.from_knots(
            [[(0.0, *s), (half, v)] for s, v in zip(trunk_state, trunk, strict=True)]
        )
        self._foot = PoseSpline.from_knots(
            [[(0.0, *s), (half, v)] for s, v in zip(foot_state, foot, strict=True)]
        )
        self._ds_end = math.inf

    @staticmethod
    def _step_orders(p: WalkParams, cmd: tuple[float, float, float]) -> tuple[float, float, float]:
        """The step ``(step_x [m], step_y [m], step_yaw [rad])`` of one half step for ``cmd``."""
        vx, vy, wz = cmd
        half = 0.5 / p.freq
        step_x = _clamp(vx * half * p.x_speed_multiplier + p.x_bias, p.max_step_x)
        step_y = _clamp(2.0 * vy * half * p.y_speed_multiplier + p.y_bias, p.max_step_y)
        step_yaw = _clamp(wz * half * p.yaw_speed_multiplier + p.yaw_bias, p.max_step_angular)
        if p.max_step_xy > 0.0:
            norm = math.hypot(step_x, step_y)
            if norm > p.max_step_xy:
                step_x *= p.max_step_xy / norm
                step_y *= p.max_step_xy / norm
        return step_x, step_y, step_yaw

    def _footstep(self, p: WalkParams, step: tuple[float, float, float]) -> Footstep:
        """Target of the flying foot relative to the support foot for ``step`` (x, y, yaw).

        The feet pivot about their midpoint: the foot lands on the line through the support
        foot perpendicular to the mean heading yaw/2. Lateral steps are added only outwards.
        """
        step_x, step_y, step_yaw = step
        side = -1.0 if self._left_support else 1.0  # +1: the left foot flies
        x = step_x - side * math.sin(0.5 * step_yaw) * p.foot_distance
        y = side * math.cos(0.5 * step_yaw) * p.foot_distance
        if side * step_y > 0.0:
            y += step_y
        return x, y, 0.0, step_yaw

    def _build_step(
        self,
        p: WalkParams,
        state: WalkState,
        trunk_state: State6,
        foot_state: State6,
        last: Footstep,
    ) -> None:
        """The trajectories of a stepping half step towards the footstep of the command."""
        in_place = state is WalkState.START_MOVEMENT or state is WalkState.STOP_STEP
        step = (0.0, 0.0, 0.0) if in_place else self._step_orders(p, self._cmd)
        plan = _StepPlan(p, state, trunk_state, foot_state, last)
        foot, trunk = self._step_knots(plan, self._footstep(p, step))
        self._foot = PoseSpline.from_knots(foot)
        self._trunk = PoseSpline.from_knots(trunk)
        ds = p.double_support_ratio * 0.5 / p.freq
        self._ds_end = math.inf if state is WalkState.START_MOVEMENT else ds
        self._step_plan = plan

    @staticmethod
    def _step_knots(plan: _StepPlan, target: Footstep) -> tuple[_Knots, _Knots]:
        """Foot and trunk knots (six lists each) of a stepping half step that starts from
        ``plan`` and puts the flying foot down at ``target`` (reference §2.3 and §2.4)."""
        p, state = plan.params, plan.state
        half = 0.5 / p.freq
        period = 2.0 * half
        ds = p.double_support_ratio * half
        ss = half - ds
        start = state is WalkState.START_MOVEMENT or state is WalkState.START_STEP
        trunk_phase = p.first_step_trunk_phase if start else p.trunk_phase
        time_shift = -0.5 * half + 0.5 * ds + trunk_phase * half
        nx, ny, nz, nyaw = target
        lx, ly, _, lyaw = plan.last
        if state is WalkState.START_MOVEMENT:
            # Double support for the whole half step: the foot stays, only the trunk shifts.
            ds, ss = half, 0.0

        # Flying foot.
        fx, fy, fz, froll, fpitch, fyaw = plan.foot_state
        t_down = _put_down_time(p, ds)
        t_over = ds + ss * p.foot_put_down_phase * p.foot_overshoot_phase
        t_apex = ds + ss * p.foot_apex_phase
        kick = state is WalkState.KICK
        foot_x = [(0.0, *fx), (ds, fx[0])]
        if kick:
            foot_x.append((ds + ss * p.kick_phase, nx + p.kick_length, p.kick_vel, 0.0))
            foot_x.append((ds + ss * p.kick_put_down_phase, nx))
        else:
            foot_x.append((t_over, nx + nx * p.foot_overshoot_ratio))
        foot_x += [(t_down, nx), (half, nx)]
        foot_y = [
            (0.0, *fy),
            (ds, fy[0]),
            (t_over, ny + (ny - ly) * p.foot_overshoot_ratio),
            (t_down, ny),
            (half, ny),
        ]
        rise = p.foot_rise * (p.kick_rise_factor if kick else 1.0)
        z_pause = 0.5 * p.foot_z_pause * ss
        foot_z = [
            (0.0, *fz),
            (ds, fz[0]),
            (t_apex - z_pause, rise),
            (t_apex + z_pause, rise),
            (t_down, p.foot_put_down_z_offset + nz),
            (half, nz),
        ]
        foot_roll = [(0.0, *froll), (ds + 0.1 * ss, 0.0), (t_down, 0.0), (half, 0.0)]
        foot_pitch = [(0.0, *fpitch), (half, 0.0)]
        if state is not WalkState.START_MOVEMENT:
            foot_pitch.insert(1, (t_apex, p.foot_apex_pitch))
        foot_yaw = [(0.0, *fyaw), (ds, lyaw), (t_down, nyaw), (half, nyaw)]
        foot = [foot_x, foot_y, foot_z, foot_roll, foot_pitch, foot_yaw]

        # Trunk: apexes over the support foot at half+time_shift and over the next foot a
        # period later; the spline spans a full period but only [0, half] is used.
        tx, ty, tz, troll, tpitch, tyaw = plan.trunk_state
        turn = abs(nyaw)
        support_x = (
            p.trunk_x_offset
            + p.trunk_x_offset_p_coef_forward * nx
            + p.trunk_x_offset_p_coef_turn * turn
        )
        support_y = p.trunk_y_offset
        mid_x = 0.5 * (support_x + nx + support_x)
        mid_y = 0.5 * (support_y + ny + support_y)
        swing_x = support_x - mid_x
        swing_y = (support_y - mid_y) * p.trunk_swing
        if start:
            swing_y *= p.first_step_swing_factor
        t_support = half + time_shift
        t_next = period + time_shift
        trunk_x = [(0.0, *tx)]
        if not start:
            trunk_x.append((t_support, mid_x + swing_x, (nx - lx) / period, 0.0))
        trunk_x.append((t_next, mid_x - swing_x, nx / half, 0.0))
        pause = 0.5 * p.trunk_pause * half
        trunk_y = [(0.0, *ty)]
        if state is not WalkState.START_MOVEMENT:
            # The start movement shifts the standing trunk straight towards the next support
            # foot: its support apex would lie at 0.5·DS after the start with the usual
            # first_step_trunk_phase of -0.5, a jump of trunk_swing·foot_distance/2.
            trunk_y += [(t_support - pause, mid_y + swing_y), (t_support + pause, mid_y + swing_y)]
        trunk_y += [(t_next - pause, mid_y - swing_y), (t_next + pause, mid_y - swing_y)]
        height = p.trunk_height + min(0.0, nz)
        trunk_z = [(0.0, *tz), (0.5 * ds, height)]
        if state is not WalkState.START_MOVEMENT:
            up = height + p.trunk_z_movement
            trunk_z += [(ds + 0.5 * ss, up), (half + 0.5 * ds, height), (half + ds + 0.5 * ss, up)]
        trunk_z.append((period + 0.5 * ds, height))
        pitch = p.trunk_pitch + p.trunk_pitch_p_coef_forward * nx + p.trunk_pitch_p_coef_turn * turn
        yaw_rate = _wrap(nyaw - lyaw) / period
        trunk_roll = [(0.0, *troll)]
        trunk_pitch = [(0.0, *tpitch)]
        trunk_yaw = [(0.0, *tyaw)]
        if not start:
            # Like x, the orientation of the start movement and the first step has no support
            # apex: with first_step_trunk_phase = -0.5 it would lie 0.5·DS after the start and
            # turn the trunk by half the first step's yaw (and its pitch change) at once.
            trunk_roll.append((t_support, 0.0))
            trunk_pitch.append((t_support, pitch))
            trunk_yaw.append((t_support, 0.5 * (lyaw + nyaw), yaw_rate, 0.0))
        trunk_roll.append((t_next, 0.0))
        trunk_pitch.append((t_next, pitch))
        trunk_yaw.append((t_next, nyaw, yaw_rate, 0.0))
        return foot, [trunk_x, trunk_y, trunk_z, trunk_roll, trunk_pitch, trunk_yaw]

    # -- output ----------------------------------------------------------------------------

    def _evaluate(self) -> WalkOutput:
        """The output at the current phase and trajectory time."""
        t = self._t
        trunk = self._trunk.pose(t)
        foot = self._foot.pose(t)
        return WalkOutput(
            state=self._state,
            phase=self._phase,
            half_step_time=t,
            left_support=self._left_support,
            double_support=t < self._ds_end,
            support_to_trunk=_pose_matrix(*trunk),
            support_to_flying=_pose_matrix(*foot),
            trunk_xyzrpy=trunk,
            flying_xyzrpy=foot,
        )
