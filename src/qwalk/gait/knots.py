"""The knot tables of a stepping half step: the flying foot's and the trunk's quintic splines.

A stepping half step (START_MOVEMENT, START_STEP, WALKING, KICK, STOP_STEP) starts from the poses,
velocities and accelerations the previous half step ended with, in the new support frame, and puts
the flying foot down at its footstep target (reference §2.3 and §2.4). Knots are
``(t [s], pos)`` or ``(t, pos, vel, acc)`` with t from the start of the half step; six lists per
pose, in the axis order x, y, z, roll, pitch, yaw.
"""

from __future__ import annotations

from dataclasses import dataclass

from qwalk.gait.footsteps import Footstep
from qwalk.gait.output import WalkState
from qwalk.gait.params import WalkParams
from qwalk.gait.splines import MIN_INTERVAL, PoseSpline, State6
from qwalk.geometry import wrap_angle

__all__ = ["Knots", "StepPlan", "join", "put_down_time", "standing", "step_knots"]

Knots = list[list[tuple[float, ...]]]
"""Six knot lists (x, y, z, roll, pitch, yaw) of a :class:`~qwalk.gait.splines.PoseSpline`."""


@dataclass(frozen=True, slots=True)
class StepPlan:
    """What a stepping half step was built from, kept so that it can be built again for
    another footstep (:meth:`WalkEngine.replan_step`).

    Attributes:
        params: the walk parameters of the half step.
        state: its state (one of the stepping states).
        trunk_state: the trunk's pose state at its start, support frame.
        foot_state: the flying foot's pose state at its start, support frame.
        last: the flying foot's flat pose at its start, support frame.
        left_support: whether the left foot is the support foot.
        foot_reach: the footstep's clearance reach [m] (:func:`~qwalk.gait.footsteps.footstep`).
    """

    params: WalkParams
    state: WalkState
    trunk_state: State6
    foot_state: State6
    last: Footstep
    left_support: bool
    foot_reach: float = 0.0


def put_down_time(p: WalkParams, ds: float) -> float:
    """When the flying foot is put down in a half step whose double support lasts ``ds`` [s]."""
    return ds + (0.5 / p.freq - ds) * p.foot_put_down_phase


def join(knots: Knots, t: float, state: State6) -> PoseSpline:
    """The pose spline that starts at time ``t`` [s] from ``state`` (pos, vel, acc per axis) and
    then follows the knots after ``t``: continuous up to the acceleration at ``t``."""
    return PoseSpline.from_knots(
        [
            [(t, *start), *(knot for knot in axis if knot[0] > t + MIN_INTERVAL)]
            for axis, start in zip(knots, state, strict=True)
        ]
    )


def standing(p: WalkParams, support_sign: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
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
class _Timing:
    """The times [s] of a stepping half step, from its start.

    The trunk has apexes over the support foot at ``t_support`` (half + time shift) and over the
    next foot a period later (``t_next``); its spline spans a full period but only [0, half] is
    used.
    """

    half: float
    period: float
    ds: float
    """Double support (the whole half step in START_MOVEMENT)."""
    ss: float
    """Single support (none in START_MOVEMENT)."""
    start: bool
    """START_MOVEMENT or START_STEP: first-step trunk phase and swing factor, no support apex."""
    t_support: float
    t_next: float
    t_down: float
    """The flying foot is put down."""
    t_over: float
    """The flying foot overshoots its target."""
    t_apex: float
    """The flying foot is highest."""


def _timing(p: WalkParams, state: WalkState) -> _Timing:
    """The times of a stepping half step of ``state``."""
    half = 0.5 / p.freq
    period = 2.0 * half
    ds = p.double_support_ratio * half
    ss = half - ds
    start = state is WalkState.START_MOVEMENT or state is WalkState.START_STEP
    trunk_phase = p.first_step_trunk_phase if start else p.trunk_phase
    time_shift = -0.5 * half + 0.5 * ds + trunk_phase * half
    if state is WalkState.START_MOVEMENT:
        # Double support for the whole half step: the foot stays, only the trunk shifts.
        ds, ss = half, 0.0
    return _Timing(
        half=half,
        period=period,
        ds=ds,
        ss=ss,
        start=start,
        t_support=half + time_shift,
        t_next=period + time_shift,
        t_down=put_down_time(p, ds),
        t_over=ds + ss * p.foot_put_down_phase * p.foot_overshoot_phase,
        t_apex=ds + ss * p.foot_apex_phase,
    )


def step_knots(plan: StepPlan, target: Footstep) -> tuple[Knots, Knots]:
    """Foot and trunk knots (six lists each) of a stepping half step that starts from
    ``plan`` and puts the flying foot down at ``target`` (reference §2.3 and §2.4)."""
    tm = _timing(plan.params, plan.state)
    foot = _foot_position_knots(plan, target, tm) + _foot_orientation_knots(plan, target, tm)
    trunk = (
        _trunk_xy_knots(plan, target, tm)
        + _trunk_z_knots(plan, target, tm)
        + _trunk_orientation_knots(plan, target, tm)
    )
    return foot, trunk


def _foot_position_knots(plan: StepPlan, target: Footstep, tm: _Timing) -> Knots:
    """x, y, z of the flying foot: lift off after the double support, overshoot (or kick),
    apex, put down at ``target``."""
    p = plan.params
    nx, ny, nz, _ = target
    ly = plan.last[1]
    fx, fy, fz = plan.foot_state[:3]
    ds, ss = tm.ds, tm.ss
    kick = plan.state is WalkState.KICK
    foot_x = [(0.0, *fx), (ds, fx[0])]
    if kick:
        foot_x.append((ds + ss * p.kick_phase, nx + p.kick_length, p.kick_vel, 0.0))
        foot_x.append((ds + ss * p.kick_put_down_phase, nx))
    else:
        foot_x.append((tm.t_over, nx + nx * p.foot_overshoot_ratio))
    foot_x += [(tm.t_down, nx), (tm.half, nx)]
    foot_y = [
        (0.0, *fy),
        (ds, fy[0]),
        (tm.t_over, ny + (ny - ly) * p.foot_overshoot_ratio),
        (tm.t_down, ny),
        (tm.half, ny),
    ]
    rise = p.foot_rise * (p.kick_rise_factor if kick else 1.0)
    z_pause = 0.5 * p.foot_z_pause * ss
    foot_z = [
        (0.0, *fz),
        (ds, fz[0]),
        (tm.t_apex - z_pause, rise),
        (tm.t_apex + z_pause, rise),
        (tm.t_down, p.foot_put_down_z_offset + nz),
        (tm.half, nz),
    ]
    return [foot_x, foot_y, foot_z]


def _foot_orientation_knots(plan: StepPlan, target: Footstep, tm: _Timing) -> Knots:
    """roll, pitch, yaw of the flying foot: level, pitched at the apex, turned to ``target``."""
    froll, fpitch, fyaw = plan.foot_state[3:]
    nyaw, lyaw = target[3], plan.last[3]
    foot_roll = [(0.0, *froll), (tm.ds + 0.1 * tm.ss, 0.0), (tm.t_down, 0.0), (tm.half, 0.0)]
    foot_pitch = [(0.0, *fpitch), (tm.half, 0.0)]
    if plan.state is not WalkState.START_MOVEMENT:
        foot_pitch.insert(1, (tm.t_apex, plan.params.foot_apex_pitch))
    foot_yaw = [(0.0, *fyaw), (tm.ds, lyaw), (tm.t_down, nyaw), (tm.half, nyaw)]
    return [foot_roll, foot_pitch, foot_yaw]


def _trunk_xy_knots(plan: StepPlan, target: Footstep, tm: _Timing) -> Knots:
    """x, y of the trunk: the swing between the support foot and the next one."""
    p = plan.params
    nx, ny, _, nyaw = target
    lx = plan.last[0]
    tx, ty = plan.trunk_state[:2]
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
    if tm.start:
        swing_y *= p.first_step_swing_factor
    trunk_x = [(0.0, *tx)]
    if not tm.start:
        trunk_x.append((tm.t_support, mid_x + swing_x, (nx - lx) / tm.period, 0.0))
    trunk_x.append((tm.t_next, mid_x - swing_x, nx / tm.half, 0.0))
    pause = 0.5 * p.trunk_pause * tm.half
    trunk_y = [(0.0, *ty)]
    if plan.state is not WalkState.START_MOVEMENT:
        # The start movement shifts the standing trunk straight towards the next support
        # foot: its support apex would lie at 0.5·DS after the start with the usual
        # first_step_trunk_phase of -0.5, a jump of trunk_swing·foot_distance/2.
        t_support = tm.t_support
        trunk_y += [(t_support - pause, mid_y + swing_y), (t_support + pause, mid_y + swing_y)]
    trunk_y += [(tm.t_next - pause, mid_y - swing_y), (tm.t_next + pause, mid_y - swing_y)]
    return [trunk_x, trunk_y]


def _trunk_z_knots(plan: StepPlan, target: Footstep, tm: _Timing) -> Knots:
    """z of the trunk: its height, raised by ``trunk_z_movement`` in mid single support."""
    p = plan.params
    ds, ss, half = tm.ds, tm.ss, tm.half
    height = p.trunk_height + min(0.0, target[2])
    trunk_z = [(0.0, *plan.trunk_state[2]), (0.5 * ds, height)]
    if plan.state is not WalkState.START_MOVEMENT:
        up = height + p.trunk_z_movement
        trunk_z += [(ds + 0.5 * ss, up), (half + 0.5 * ds, height), (half + ds + 0.5 * ss, up)]
    trunk_z.append((tm.period + 0.5 * ds, height))
    return [trunk_z]


def _trunk_orientation_knots(plan: StepPlan, target: Footstep, tm: _Timing) -> Knots:
    """roll, pitch, yaw of the trunk: level, pitched by the step, turning with the feet."""
    p = plan.params
    nx, _, _, nyaw = target
    lyaw = plan.last[3]
    troll, tpitch, tyaw = plan.trunk_state[3:]
    turn = abs(nyaw)
    pitch = p.trunk_pitch + p.trunk_pitch_p_coef_forward * nx + p.trunk_pitch_p_coef_turn * turn
    yaw_rate = wrap_angle(nyaw - lyaw) / tm.period
    trunk_roll = [(0.0, *troll)]
    trunk_pitch = [(0.0, *tpitch)]
    trunk_yaw = [(0.0, *tyaw)]
    if not tm.start:
        # Like x, the orientation of the start movement and the first step has no support
        # apex: with first_step_trunk_phase = -0.5 it would lie 0.5·DS after the start and
        # turn the trunk by half the first step's yaw (and its pitch change) at once.
        trunk_roll.append((tm.t_support, 0.0))
        trunk_pitch.append((tm.t_support, pitch))
        trunk_yaw.append((tm.t_support, 0.5 * (lyaw + nyaw), yaw_rate, 0.0))
    trunk_roll.append((tm.t_next, 0.0))
    trunk_pitch.append((tm.t_next, pitch))
    trunk_yaw.append((tm.t_next, nyaw, yaw_rate, 0.0))
    return [trunk_roll, trunk_pitch, trunk_yaw]
