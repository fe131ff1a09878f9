"""Velocity correction: the walk's achieved velocity, measured by leg odometry, is fed back into
the command, so that a gait's drift and wrong speed scale are walked out."""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from qwalk.control.checks import check_flag, check_number
from qwalk.gait import WalkState
from qwalk.geometry import matrix_from_quat, to_heading, yaws

if TYPE_CHECKING:
    from collections.abc import Mapping

    from qwalk.gait import WalkOutput, WalkParams
    from qwalk.kinematics import LegIK
    from qwalk.robots import Robot

__all__ = ["Landing", "LegOdometry", "VelocityConfig", "VelocityCorrection", "feet_command"]

Command = tuple[float, float, float]


@dataclass(frozen=True, kw_only=True)
class VelocityConfig:
    """Closed-loop velocity: an integrator from the measured to the commanded velocity.

    The engine turns a command into footsteps through the gait's speed multipliers and biases,
    which the optimizer never calibrates: it scores only each direction's largest speed. So a
    gait may walk backwards at a zero command and 1.3 times too fast forward (Wolfgang's
    ``best.yaml``). A robot knows its own velocity from its legs: at the end of every double
    support (when the old support foot lifts off), the new support foot's position is chained
    from the old one through the measured joint angles (forward kinematics) turned by the IMU's
    orientation (:class:`LegOdometry`), assuming that the feet did not slip. Not at the change
    of support itself: there the landing foot may still be in the air (the servos lag the
    plan), and the OP3's stride then came out 2.8 cm (RMS) off (3 mm at the lift-off). The
    velocity over the last whole step (two half steps: the lateral sway and the one-sided
    lateral steps cancel) is compared with the command its two half steps were planned with,
    and ``gain`` times the error is added to a correction that is added to every command, each
    axis clipped to its bound. Steps planned
    under different commands are not compared, but the correction stays across a command
    change: most of it is the gait's own bias. It learns only in the WALKING state.

    It is a stabilizer part, never on the open-loop path (the paper's protocol and the
    committed baselines do not see it).

    Attributes:
        active: correct the command. Default off.
        turn_feedforward: send the feet the command that walks the trunk at the one given while
            turning (:func:`feet_command`), with or without ``active``. Default on: it changes
            only commands that turn (a turn in place gets the small sidestep that keeps the
            trunk on the spot), and only in stabilized walks.
        gain: share of the measured error added to the correction at each half step [0, 1].
            Default 0.3: the error is measured over the last two half steps and the new
            correction reaches the engine at the next one, so the loop's delay is about three
            half steps, and a larger gain overshoots.
        max_x: bound of the forward correction [m/s]. Default 0.1.
        max_y: bound of the lateral correction [m/s]. Default 0.1.
        max_yaw: bound of the turn correction [rad/s]. Default 0.5.
    """

    active: bool = False
    turn_feedforward: bool = True
    gain: float = 0.3
    max_x: float = 0.1
    max_y: float = 0.1
    max_yaw: float = 0.5

    def __post_init__(self) -> None:
        check_flag(self, "active")
        check_flag(self, "turn_feedforward")
        check_number(self, "gain", lo=0.0, hi=1.0)
        for name in ("max_x", "max_y", "max_yaw"):
            check_number(self, name, lo=0.0)


def feet_command(cmd: Command, params: WalkParams) -> Command:
    """The command whose footsteps walk the trunk at ``cmd`` (vx, vy in the trunk's heading frame).

    The engine turns its footsteps about the feet's midpoint and lays each one along the support
    foot's heading at the start of the half step. So a trunk that sits ``trunk_x_offset`` ahead of
    that pivot moves sideways by ``wz·offset`` when it turns, and a step that turns by ``yaw``
    goes ``yaw/2`` off the trunk's mean heading over it. Both, measured on Wolfgang's
    ``best.yaml`` (``bench --omni``, stabilizer on): the lateral error was ``-0.054·wz`` and
    ``-0.16·vx·wz`` (``trunk_x_offset`` -0.042 m, half a step's turn ``0.14 s·wz``). This undoes
    them: the feet go ``wz·offset`` further sideways, turned ahead by half a step's turn. A command
    that does not turn is returned as it is.
    """
    vx, vy, wz = cmd
    if wz == 0.0:
        return cmd
    step_yaw = wz * (0.5 / params.freq) * params.yaw_speed_multiplier
    offset = params.trunk_x_offset + params.trunk_x_offset_p_coef_turn * abs(step_yaw)
    vy -= wz * offset
    c, s = math.cos(0.5 * step_yaw), math.sin(0.5 * step_yaw)
    return c * vx - s * vy, s * vx + c * vy, wz


@dataclass(frozen=True, kw_only=True)
class Landing:
    """A lift-off as the odometry saw it: its time [s], the new support foot's position
    (x, y) in the odometry's world frame [m], the trunk's yaw [rad], and the command the half
    step under way was planned with."""

    time: float
    foot: tuple[float, float]
    yaw: float
    command: Command


class LegOdometry:
    """The position of the support foot, chained from lift-off to lift-off (see
    :class:`VelocityConfig`).

    Args:
        robot: the robot; its leg joints' places in the actuator order are read once.
        kinematics: the leg IK whose forward kinematics gives the soles in the trunk frame.
    """

    def __init__(self, robot: Robot, kinematics: LegIK) -> None:
        actuators = robot.actuator_joints
        legs = robot.leg_joints["left"] + robot.leg_joints["right"]
        self._index = np.array([actuators.index(name) for name in legs])
        self._kinematics = kinematics
        self.foot = np.zeros(2)
        """(x, y) of the current support foot [m] in the odometry's world frame."""

    def land(self, observation: Mapping[str, np.ndarray], left_support: bool) -> float:
        """The old support foot lifts off, the left one supports if ``left_support``: move
        :attr:`foot` from the old support foot to the new one; returns the trunk's yaw [rad]."""
        q = np.asarray(observation["joint_pos"])[self._index]
        left, right = (poses[0, :3, 3] for poses in self._kinematics.sole_poses_batch(q[None]))
        new, old = (left, right) if left_support else (right, left)
        quat = np.asarray(observation["imu_quat"])
        # The IMU gives the trunk's orientation in the world (the stabilizer's fused angles
        # read it the same way): both feet are down at the end of double support, so the
        # vector between the soles is where the new foot stands from the old one.
        self.foot = self.foot + (matrix_from_quat(quat) @ (new - old))[:2]
        return float(yaws(quat[None])[0])


class VelocityCorrection:
    """The stabilizer's velocity correction: call :meth:`update` once per tick and
    :meth:`correct` on each command.

    Args:
        config: gain and bounds (:class:`VelocityConfig`).
        robot: the robot (for :class:`LegOdometry`).
        kinematics: the leg IK (only needed when the correction is on).

    Attributes:
        correction: (vx [m/s], vy [m/s], wz [rad/s]) added to the command.
        measured: the velocity measured over the last whole step, in the trunk's heading frame,
            or None before one was measured.
    """

    def __init__(self, config: VelocityConfig, robot: Robot, kinematics: LegIK | None) -> None:
        self.config = config
        self._odometry = (
            LegOdometry(robot, kinematics) if config.active and kinematics is not None else None
        )
        self.reset()

    def reset(self) -> None:
        """Back to the start: no correction, no landings."""
        self.correction: Command = (0.0, 0.0, 0.0)
        self.measured: Command | None = None
        self._landings: deque[Landing] = deque(maxlen=3)
        self._support: bool | None = None
        self._single = False
        self._time = 0.0
        self._params: WalkParams | None = None

    @property
    def landings(self) -> tuple[Landing, ...]:
        """The last lift-offs recorded in the WALKING state, oldest first (at most three)."""
        return tuple(self._landings)

    def correct(self, cmd: Command) -> Command:
        """The feet's command for ``cmd`` (:func:`feet_command`, if ``turn_feedforward``) plus
        :attr:`correction` (if ``active``), under the parameters of the last :meth:`update`."""
        if self.config.turn_feedforward and self._params is not None:
            cmd = feet_command(cmd, self._params)
        if not self.config.active:
            return cmd
        vx, vy, wz = (c + k for c, k in zip(cmd, self.correction, strict=True))
        return vx, vy, wz

    def update(
        self,
        output: WalkOutput,
        observation: Mapping[str, np.ndarray],
        dt: float,
        params: WalkParams,
    ) -> None:
        """After this tick's engine update (under ``params``): where single support begins,
        record the lift-off and, once a whole step was walked under one command, integrate its
        velocity error."""
        self._params = params
        self._time += dt
        support, self._support = self._support, output.left_support
        single, was_single = not output.double_support, self._single
        self._single = single
        if self._odometry is None:
            return
        if output.state is not WalkState.WALKING:
            self._landings.clear()
            return
        # A gait without double support lifts off at the change of support itself.
        if not single or (was_single and support == output.left_support):
            return
        yaw = self._odometry.land(observation, output.left_support)
        command = tuple(float(c) for c in observation["command"])
        foot = (float(self._odometry.foot[0]), float(self._odometry.foot[1]))
        self._landings.append(Landing(time=self._time, foot=foot, yaw=yaw, command=command))
        if len(self._landings) == self._landings.maxlen:
            self._integrate()

    def _integrate(self) -> None:
        """Measure the last whole step (the same foot's landings two half steps apart) and add
        ``gain`` times its error to the correction, if both its half steps had one command."""
        first, middle, last = self._landings
        seconds = last.time - first.time
        turn = math.remainder(last.yaw - first.yaw, 2.0 * math.pi)
        dx, dy = (b - a for a, b in zip(first.foot, last.foot, strict=True))
        vx, vy = (v / seconds for v in to_heading(dx, dy, first.yaw + 0.5 * turn))
        self.measured = (vx, vy, turn / seconds)
        if first.command != middle.command:
            return
        cfg = self.config
        bounds = (cfg.max_x, cfg.max_y, cfg.max_yaw)
        # The odometry chains the feet, so they are measured against the feet's command.
        target = middle.command
        if cfg.turn_feedforward and self._params is not None:
            target = feet_command(target, self._params)
        x, y, yaw = (
            max(-bound, min(bound, k + cfg.gain * (c - v)))
            for k, c, v, bound in zip(self.correction, target, self.measured, bounds, strict=True)
        )
        self.correction = (x, y, yaw)
