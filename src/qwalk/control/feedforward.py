"""Servo feed-forward: the sagittal leg joints' targets are sent ahead by the position servos'
own lag."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from qwalk.control.checks import check_flag, check_number
from qwalk.geometry import SIDES

if TYPE_CHECKING:
    from qwalk.robots import Robot

__all__ = ["FeedForward", "FeedForwardConfig", "sagittal_servo_lags"]


@dataclass(frozen=True, kw_only=True)
class FeedForwardConfig:
    """Velocity feed-forward of the leg servos' lag, on the sagittal joints.

    A position servo of gain ``kp`` whose motor brakes with a damping ``b`` (MuJoCo's joint
    damping, the motor's back-EMF) follows a target moving at ``q̇`` a steady ``τ·q̇`` behind,
    ``τ = b/kp``: on Wolfgang 38 ms, 0.15 rad at the 4 rad/s of a swing hip stepping out after a
    push, so the flying foot lands centimetres short of the footstep the stabilizer chose. Each
    tick the target is therefore sent ahead by ``gain·τ·Δq/dt``, ``Δq`` the change of the IK's
    target since the last tick; ``τ`` is read per joint from the robot's model. Only the joints
    whose axis is the trunk's y axis in the model's zero pose (hip pitch, knee, ankle pitch: the
    sagittal plane, where the steps after a push from the front or behind are made) get it.

    Attributes:
        active: apply the feed-forward. Default off since the servo model gives every joint
            the back-EMF damping of its own motor (Wolfgang's knees 3.33 instead of 1.7
            N·m·s/rad): the lead the knees now get makes push recovery worse, not better
            (Wolfgang at 0.2 m/s, 6 seeded trials, impulse survived in all: side 1.13 on against
            2.06 N·s off, front 1.13 against 1.50, back 3.23 against 3.09). Before that change
            it cut the sagittal tracking error by 18 % and gain 0.5 survived 3.51 against 3.36
            N·s from behind (seeds 100-119); a search on the realistic model has to set it anew.
        gain: fraction of the lag sent ahead [0, 2]. Default 0.25 (the second search of
            :class:`FootstepConfig`). The first search, free to choose, went to 0.9, which
            reached 3.30 N·s from behind but doubles the normal walk's pitch rate (1.19 against
            0.50 rad/s): the trunk rocks, and the stability stop's rate limit would fire as the
            walk starts. At 0.25 the walk rocks at 0.53 rad/s. On all leg joints (the roll
            joints too) gain 0.5 survived less from the side (1.59 against 2.53 N·s, seeds
            100-119): the walk's lateral sway is made by the hip and ankle roll servos
            lagging, and leading them changes it.
    """

    active: bool = False
    gain: float = 0.25

    def __post_init__(self) -> None:
        check_flag(self, "active")
        check_number(self, "gain", lo=0.0, hi=2.0)


SAGITTAL_COSINE = 0.9
"""A leg joint is sagittal when its axis is within 25° of the trunk's y axis (|cos| above this)
in the model's zero pose."""


def sagittal_servo_lags(robot: Robot, model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """Actuator indices of the sagittal leg joints driven by position servos, and each servo's
    lag ``τ = damping / kp`` [s] (see :class:`FeedForwardConfig`)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    trunk = data.xmat[model.body(robot.trunk_body).id].reshape(3, 3)
    index, lag = [], []
    for side in SIDES:
        for name in robot.leg_joints[side]:
            joint = model.joint(name).id
            actuator = robot.actuator_joints.index(name)
            kp = float(model.actuator_gainprm[actuator, 0])
            servo = model.actuator_biasprm[actuator, 1] == -kp and kp > 0.0
            axis = trunk.T @ data.xaxis[joint]
            if servo and abs(axis[1]) > SAGITTAL_COSINE:
                index.append(actuator)
                lag.append(float(model.dof_damping[model.jnt_dofadr[joint]]) / kp)
    return np.array(index, dtype=int), np.array(lag)


class FeedForward:
    """The stabilizer's feed-forward: call :meth:`lead` once per tick with the joint targets.

    Args:
        config: whether and how much (:class:`FeedForwardConfig`).
        robot: the robot; its leg joints and actuator order are read once.
        model: the robot's MuJoCo model, whose servo gains and joint damping give the lags (only
            needed when the feed-forward is on).
    """

    def __init__(
        self, config: FeedForwardConfig, robot: Robot, model: mujoco.MjModel | None
    ) -> None:
        self.config = config
        self._lag_index, self._lag = (
            sagittal_servo_lags(robot, model)
            if config.active
            else (np.zeros(0, dtype=int), np.zeros(0))
        )
        self.reset()

    def reset(self) -> None:
        """Back to the start: no previous target."""
        self._last_target: np.ndarray | None = None

    def lead(self, action: np.ndarray, dt: float) -> np.ndarray:
        """The joint targets ``action`` (actuator order) sent ahead by the servos' lag on the
        sagittal leg joints; ``action`` itself when that is off or on the first tick."""
        previous, self._last_target = self._last_target, action
        if not self.config.active or previous is None:
            return action
        index = self._lag_index
        sent = action.copy()
        sent[index] += self.config.gain * self._lag * (action[index] - previous[index]) / dt
        return sent
