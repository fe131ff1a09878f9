"""Footstep adaptation: the next footstep moves towards where the trunk tips (a capture-point
style rule), the step under way is replanned, and the flying foot lands level."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from qwalk.control.checks import check_flag, check_number
from qwalk.control.states import FLYING_STATES
from qwalk.gait import WalkState
from qwalk.geometry import Frame, clamp, pose_frame

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping

    import numpy as np

    from qwalk.control.fused import FusedAngles
    from qwalk.gait import WalkEngine, WalkOutput, WalkParams

__all__ = ["FootstepAdaptation", "FootstepConfig"]

Command = tuple[float, float, float]
"""(vx [m/s], vy [m/s], wz [rad/s])."""


@dataclass(frozen=True, kw_only=True)
class FootstepConfig:
    """Footstep adaptation: step towards where the trunk tips (a capture-point style rule).

    The PID only moves the trunk over the support foot; a robot pushed hard enough has to put
    its next foot elsewhere. Every tick the stabilizer measures how the trunk tips from the IMU
    alone, as a fused-angle error against the engine's goal and the gyro rate,

        ``tip_x = θ_measured − θ_goal``, ``ṫip_x = ω_y``  (forward, +x),
        ``tip_y = φ_goal − φ_measured``, ``ṫip_y = −ω_x``  (to the left, +y),

    and turns each axis into a step offset [m] like the capture point ``ξ = x + ẋ/ω₀`` of an
    inverted pendulum (for a trunk pivoting about the support foot, ``x ≈ h·tip``,
    ``ẋ ≈ h·ṫip``):

        ``s = angle_gain·tip + rate_gain·ṫip``, ``offset = clip(s − clip(s, ±deadband), ±max)``.

    The deadband keeps the normal walk's own sway (and the steady few hundredths of a radian
    between goal and measured pitch) out of the steps. The offset is added to the command as a
    velocity, ``Δvx = offset_x / (H·x_speed_multiplier)`` and
    ``Δvy = offset_y / (2·H·y_speed_multiplier)`` with the half-step time ``H``, so the engine
    places the next footstep by that much further at its next half-step boundary (it reads the
    command only there; a lateral step is taken only by the foot on the side it goes to, see
    :class:`~qwalk.gait.engine.WalkEngine`). Nothing is added outside the stepping states (IDLE,
    PAUSED, START_MOVEMENT, STOP_MOVEMENT).

    **Mid-step replan.** So far a push in mid-swing would be answered by the next step only,
    a quarter second late. With ``replan`` on, whenever the offset has moved by more than
    ``replan_threshold`` (on either axis) from the one the step under way was planned with,
    before ``replan_max_phase`` of a WALKING half step, the stabilizer calls
    :meth:`~qwalk.gait.engine.WalkEngine.replan_step` with the adapted command: the flying foot
    (and the trunk's plan) bends smoothly towards the new footstep and lands there at the
    step's usual end.

    **Landing level.** A robot pushed from behind tips forward on the toes of its support foot;
    the IK places the flying foot relative to the trunk, so it swings tipped by as much, toe
    first, touches down early (the phase reset then cuts the step short) and on its toe. While a
    foot flies, its target orientation is therefore turned back by ``level_gain·tip`` beyond a
    deadband, about the support frame (``R ← (Ry(tip_x)·Rx(−tip_y))ᵀ·R``): with gain 1 it lands
    flat on level ground. The deadband is one-sided in pitch: the normal walk tips back by up
    to 0.07 rad (a steady offset from the goal pitch) but never forward, so a forward tip is
    levelled from the first radian and a backward one only beyond 0.1 rad. Its position is left
    alone: turning it about the support foot's toe or edge as well, or placing it in the support
    frame measured from the joint encoders, survived less in every direction (the walk's own
    lateral sway already moves the measured frame by 5 cm).

    **Tuning.** The first defaults came from small grids of
    :func:`qwalk.evaluation.push.push_benchmark`
    on Wolfgang at 0.2 m/s on seeds 100-107, apart from the benchmark's 0-19 (their figures are
    in the attributes below, as front / back / side). The push landscape is rough: neighbouring
    gains differ by up to 0.5 N·s, and a change in the third decimal can turn one of 20 trials
    over. The one-sided level deadband, the feed-forward (:class:`FeedForwardConfig`) and the
    PID's own output limits then made the gap from behind closable (figures in
    :class:`StabilizerConfig`). ``angle_gain_x``, ``rate_gain_x``, ``angle_gain_y``,
    ``level_gain_y``, ``level_deadband_backward``, the two PID limits, the roll D and the
    feed-forward gain were then searched together with Optuna's TPE, twice. The first search
    (82 configs on seeds 100-119) left the feed-forward free and chose 0.9, which rocks the
    walk (see :class:`FeedForwardConfig`); on the benchmark that config reached 3.30 N·s from
    behind. The second (74 configs) bounded the gain to 0.7, dropped every config whose walk
    rocks at over 0.8 rad/s, and scored each by the trials of seeds 100-139 that survive the
    target of 1.5× the open loop in each direction, and of seeds 100-119 that survive 1.1×
    it. The defaults are the round centre of its best configs, with the lateral gains of
    before (see ``angle_gain_y``). Before the benchmark ran they were checked to reach the
    target in every trial of seeds 100-159, in every direction, and to walk at the commanded
    speed.

    **Clearance.** A foot that turns swings its toe or heel sideways by ``reach·|sin(yaw)|``; on
    a robot with its feet close together it hits the support foot: the OP3's protocol-4 gait
    (feet 9.2 cm apart) touched feet on 24-322 ticks of each 30 s combined-command sequence, and
    each of its 4 falls in 20 followed such contacts. ``clearance_reach`` sets the flying foot
    down at least that much further out (:func:`~qwalk.gait.footsteps.footstep`); it acts
    whether or not the adaptation is ``active``.

    Attributes:
        active: adapt the footsteps at all. Default on.
        angle_gain_x: forward step per rad of forward tip [m/rad]. Default 0.25 (the search;
            before it 0.3): 0.5 survived about as much from behind but less from the front and
            the side; 0.8 walks itself over without a push (a step that feeds the tip back).
        rate_gain_x: forward step per rad/s of forward tip rate [m·s/rad]. Default 0.035 (the
            search; before it 0.02, which with the other defaults fails the target from behind
            in 6 of 60 trials of seeds 100-159): the gyro sees a push at once, the tip angle
            only a quarter step later, too late for the step being planned.
        deadband_x: forward and backward offsets below this are dropped [m]. Default 0.02: the
            normal walk's tip (−0.07 to −0.02 rad, a steady offset from the goal pitch) and
            pitch rate (±0.45 rad/s) stay inside it. Without it (0) the walk's own backward
            tip shortens every step: commanded 0.2 m/s, it walks 0.18 instead of 0.22 m/s.
        max_x: bound of the forward offset [m]. Default 0.1 (about twice the step at 0.2 m/s,
            well inside the IK's reach); 0.14 survived no larger pushes.
        angle_gain_y: lateral step per rad of sideways tip [m/rad]. Default 0.2: the second
            search preferred 0.38 (with ``level_gain_y`` 0.7), but that steps sideways on every
            step of the normal walk, whose roll error reaches ±0.1 rad, and slows it from 0.22
            to 0.19 m/s; 0.2 keeps the speed and still reaches the target in every trial of
            seeds 100-159. With the step offset alone (no rate, no levelling) 0.3 survived 2.8
            against 2.1 N·s from the side (seeds 100-103).
        rate_gain_y: lateral step per rad/s of sideways tip rate [m·s/rad]. Default 0: the gait
            itself rolls the trunk at up to ±1.5 rad/s, as fast as a push does, and 0.02
            survived less from the side.
        deadband_y: lateral offsets below this are dropped [m]. Default 0.02 (the normal
            walk's roll error of ±0.1 rad gives at most 0.03 m, mostly inside it).
        max_y: bound of the lateral offset [m]. Default 0.08 (half the foot distance).
        level_gain_x: fraction of the forward or backward tip by which the flying foot is
            levelled [0, 1]. Default 1: from behind 2.9 against 2.4 N·s with 0.5 and 2.3
            without (seeds 100-103); 1.3 (over-levelling for the ankle's lag) survived less.
        level_gain_y: the same for the sideways tip [0, 1]. Default 0.3 (see
            ``angle_gain_y``; before it 0.5, and levelling the roll fully survived less from
            the side).
        level_deadband_forward: forward tips below this are not levelled [rad]. Default 0:
            the walk never tips forward by itself. From behind, 3.23 against 2.88 N·s with the
            0.1 of before (seeds 100-119), front and side no worse.
        level_deadband_backward: backward tips below this are not levelled [rad]. Default
            0.13 (the search; before it 0.1): the normal walk tips back by up to 0.07 rad and
            is left as it is; 0 survived less from the front (2.46 against 2.88 N·s) and the
            side (seeds 100-119).
        level_deadband_y: sideways tips below this are not levelled [rad]. Default 0.1 (the
            normal walk's roll error stays within ±0.1 rad).
        replan: move the footstep of the step under way when the offset changes
            (:meth:`~qwalk.gait.engine.WalkEngine.replan_step`). Default on: 2.88 / 2.88 / 2.16
            against 2.25 / 2.81 / 1.88 N·s without. Keeping the trunk's plan and moving only
            the foot survived less from behind (2.81 / 2.74 / 1.97).
        replan_max_phase: no replan after this fraction of the half step [0, 1]. Default 0.7:
            later the foot has too little time to go anywhere (0.85 survived the same as 0.7),
            and 0.5 misses what the push shows after mid-swing (2.53 / 2.95 / 1.78).
        replan_threshold: the change of the offset on either axis that replans [m]. Default
            0.01, half the deadband: 0.005 survived less from the side (1.78), 0.02 and 0.04
            less from the front and the side (2.81 / 2.88 / 1.97 and 2.53 / 2.95 / 1.88).
        clearance_reach: how far the foot's toe or heel reaches from its sole site [m] (see
            **Clearance**). Default 0: the reference's footsteps; the OP3 sets 0.081, the front
            of its foot's collision box.
    """

    active: bool = True
    angle_gain_x: float = 0.25
    rate_gain_x: float = 0.035
    deadband_x: float = 0.02
    max_x: float = 0.1
    angle_gain_y: float = 0.2
    rate_gain_y: float = 0.0
    deadband_y: float = 0.02
    max_y: float = 0.08
    level_gain_x: float = 1.0
    level_gain_y: float = 0.3
    level_deadband_forward: float = 0.0
    level_deadband_backward: float = 0.13
    level_deadband_y: float = 0.1
    replan: bool = True
    replan_max_phase: float = 0.7
    replan_threshold: float = 0.01
    clearance_reach: float = 0.0

    def __post_init__(self) -> None:
        check_flag(self, "active")
        check_flag(self, "replan")
        check_number(self, "replan_max_phase", lo=0.0, hi=1.0)
        check_number(self, "replan_threshold", lo=0.0)
        for name in ("angle_gain_x", "rate_gain_x", "angle_gain_y", "rate_gain_y"):
            check_number(self, name)
        for name in ("deadband_x", "max_x", "deadband_y", "max_y", "clearance_reach"):
            check_number(self, name, lo=0.0)
        check_number(self, "level_deadband_forward", lo=0.0)
        check_number(self, "level_deadband_backward", lo=0.0)
        check_number(self, "level_deadband_y", lo=0.0)
        check_number(self, "level_gain_x", lo=0.0, hi=1.0)
        check_number(self, "level_gain_y", lo=0.0, hi=1.0)


def _adapt(signal: float, below: float, above: float, limit: float) -> float:
    """``signal`` less its part inside the deadband that reaches ``below`` under 0 and
    ``above`` over it, clipped to ``±limit``."""
    return clamp(signal - clamp(signal, -below, above), -limit, limit)


class FootstepAdaptation:
    """The stabilizer's footstep adaptation: call :meth:`update` once per tick, after
    :meth:`start_half_step` when a half step begins.

    Args:
        config: gains, deadbands and bounds (:class:`FootstepConfig`).

    Attributes:
        step_offset: (x, y) footstep offset of the last tick [m], in the support frame;
            :meth:`adapt_command` adds it to the next command.
        replans: number of mid-step footstep replans since :meth:`reset`
            (:attr:`FootstepConfig.replan`).
    """

    def __init__(self, config: FootstepConfig) -> None:
        self.config = config
        self.reset()

    def reset(self) -> None:
        """Back to the start: no offset, no levelling, the counter zeroed."""
        self.step_offset = (0.0, 0.0)
        self._planned_offset = (0.0, 0.0)
        self._level = (0.0, 0.0)
        self.replans = 0

    def start_half_step(self) -> None:
        """A new half step begins: the engine planned it with the command of this tick, whose
        footstep offset is the one of the last tick."""
        self._planned_offset = self.step_offset

    def update(
        self,
        engine: WalkEngine,
        output: WalkOutput,
        goal: FusedAngles,
        measured: FusedAngles,
        observation: Mapping[str, np.ndarray],
        correct: Callable[[Command], Command],
    ) -> None:
        """Set :attr:`step_offset` and the levelling from the trunk's tip (``measured`` against
        ``goal``, and the gyro) and replan the step under way when the offset has moved.

        Args:
            engine: the engine that produced ``output``; it may get a
                :meth:`~qwalk.gait.engine.WalkEngine.replan_step`.
            output: this tick's engine output.
            goal: fused angles of the engine's trunk goal in the support frame.
            measured: fused angles of the IMU.
            observation: the ``QuinticWalk-v0`` observation (``gyro``, ``command``).
            correct: what a replan does to the observation's command before it adds the
                offset (the stabilizer's velocity correction).
        """
        self._footstep(output.state, goal, measured, observation)
        self._replan(engine, output, observation, correct)

    def adapt_command(
        self, cmd: tuple[float, float, float], params: WalkParams
    ) -> tuple[float, float, float]:
        """The command ``(vx, vy, wz)`` with the footstep offset of the last :meth:`update` added
        (see :class:`FootstepConfig`); ``cmd`` itself when footstep adaptation is off.

        Args:
            cmd: the commanded ``(vx [m/s], vy [m/s], wz [rad/s])``.
            params: the engine's walk parameters (half-step time and speed multipliers).
        """
        if not self.config.active:
            return cmd
        offset_x, offset_y = self.step_offset
        if offset_x == 0.0 and offset_y == 0.0:
            return cmd
        half = 0.5 / params.freq
        vx, vy, wz = cmd
        return (
            vx + offset_x / (half * params.x_speed_multiplier),
            vy + offset_y / (2.0 * half * params.y_speed_multiplier),
            wz,
        )

    def flying_target(self, output: WalkOutput) -> Frame:
        """The pose of the flying sole in the support frame (a `~qwalk.geometry.Frame`), its
        orientation turned back by the support foot's tip so that it lands level (see
        :class:`FootstepConfig`)."""
        frame = pose_frame(*output.flying_xyzrpy)
        level_x, level_y = self._level
        if output.double_support or (level_x == 0.0 and level_y == 0.0):
            return frame
        cx, sx = math.cos(level_x), math.sin(level_x)
        cy, sy = math.cos(level_y), math.sin(level_y)
        # Tip of the support frame in the world, Ry(tip_x)·Rx(−tip_y) =
        #   ((cx, −sx·sy, sx·cy), (0, cy, sy), (−sx, −cx·sy, cx·cy)); the foot gets its inverse.
        t01, t02, t21, t22 = -sx * sy, sx * cy, -cx * sy, cx * cy
        (r00, r01, r02, x), (r10, r11, r12, y), (r20, r21, r22, z) = frame
        return (
            (cx * r00 - sx * r20, cx * r01 - sx * r21, cx * r02 - sx * r22, x),
            (
                t01 * r00 + cy * r10 + t21 * r20,
                t01 * r01 + cy * r11 + t21 * r21,
                t01 * r02 + cy * r12 + t21 * r22,
                y,
            ),
            (
                t02 * r00 + sy * r10 + t22 * r20,
                t02 * r01 + sy * r11 + t22 * r21,
                t02 * r02 + sy * r12 + t22 * r22,
                z,
            ),
        )

    def _footstep(
        self,
        state: WalkState,
        goal: FusedAngles,
        measured: FusedAngles,
        observation: Mapping[str, np.ndarray],
    ) -> None:
        """Set :attr:`step_offset` from the trunk's tip (see :class:`FootstepConfig`)."""
        cfg = self.config
        if not cfg.active or state not in FLYING_STATES:
            self.step_offset = (0.0, 0.0)
            self._level = (0.0, 0.0)
            return
        gyro_x, gyro_y, _ = observation["gyro"].tolist()
        tip_x, rate_x = measured.pitch - goal.pitch, gyro_y
        tip_y, rate_y = goal.roll - measured.roll, -gyro_x
        self._level = (
            cfg.level_gain_x
            * _adapt(tip_x, cfg.level_deadband_backward, cfg.level_deadband_forward, math.inf),
            cfg.level_gain_y * _adapt(tip_y, cfg.level_deadband_y, cfg.level_deadband_y, math.inf),
        )
        self.step_offset = (
            _adapt(
                cfg.angle_gain_x * tip_x + cfg.rate_gain_x * rate_x,
                cfg.deadband_x,
                cfg.deadband_x,
                cfg.max_x,
            ),
            _adapt(
                cfg.angle_gain_y * tip_y + cfg.rate_gain_y * rate_y,
                cfg.deadband_y,
                cfg.deadband_y,
                cfg.max_y,
            ),
        )

    def _replan(
        self,
        engine: WalkEngine,
        output: WalkOutput,
        observation: Mapping[str, np.ndarray],
        correct: Callable[[Command], Command],
    ) -> None:
        """Move the current footstep (:meth:`~qwalk.gait.engine.WalkEngine.replan_step`) when the
        offset has changed by more than the threshold since the step was planned."""
        cfg = self.config
        if (
            not (cfg.active and cfg.replan)
            or output.state is not WalkState.WALKING
            or output.double_support
            or output.step_fraction > cfg.replan_max_phase
        ):
            return
        (x, y), (planned_x, planned_y) = self.step_offset, self._planned_offset
        if max(abs(x - planned_x), abs(y - planned_y)) <= cfg.replan_threshold:
            return
        vx, vy, wz = (float(c) for c in observation["command"])
        if engine.replan_step(self.adapt_command(correct((vx, vy, wz)), engine.params)):
            self._planned_offset = self.step_offset
            self.replans += 1
