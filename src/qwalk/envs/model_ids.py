"""The model entries ``QuinticWalkEnv`` reads, resolved from the robot's names to ids once."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from qwalk.errors import RobotError
from qwalk.geometry import SIDES
from qwalk.robots import Robot

__all__ = ["ModelIds"]

_SENSORS = ("imu_quat", "imu_gyro", "imu_acc")


@dataclass(frozen=True, kw_only=True)
class ModelIds:
    """Ids, addresses and slices of the env's model entries (see :meth:`resolve`).

    Attributes:
        trunk: Body id of the trunk.
        root_qpos: ``qpos`` address of the trunk's free joint (position, then quaternion).
        root_dof: ``qvel`` address of the trunk's free joint (linear, then angular velocity).
        joint_qpos: (nu,) ``qpos`` addresses of the actuated joints, actuator order.
        joint_dof: (nu,) ``qvel`` addresses of the actuated joints, actuator order.
        leg_index: (12,) actuator indices of the leg joints, left then right, ``LegIK`` order.
        arm_targets: Actuator index -> held angle [rad] of ``robot.arm_pose``.
        quat: ``sensordata`` slice of the IMU quaternion.
        gyro: ``sensordata`` slice of the gyro.
        acc: ``sensordata`` slice of the accelerometer.
        pressure: (8,) ``sensordata`` addresses of the foot touch sensors, left then right.
        sole_sites: Site ids of the left and the right sole.
    """

    trunk: int
    root_qpos: int
    root_dof: int
    joint_qpos: np.ndarray
    joint_dof: np.ndarray
    leg_index: np.ndarray
    arm_targets: dict[int, float]
    quat: slice
    gyro: slice
    acc: slice
    pressure: np.ndarray
    sole_sites: list[int]

    @classmethod
    def resolve(cls, model: mujoco.MjModel, robot: Robot) -> ModelIds:
        """Turn every model name the env reads into indices; a missing one is a RobotError."""

        def lookup(kind: mujoco.mjtObj, name: str) -> int:
            index = mujoco.mj_name2id(model, kind, name)
            if index < 0:
                raise RobotError(f"robot {robot.name!r}: the model has no {kind.name[6:]} {name!r}")
            return index

        def sensor_slice(name: str) -> slice:
            index = lookup(mujoco.mjtObj.mjOBJ_SENSOR, name)
            start = int(model.sensor_adr[index])
            return slice(start, start + int(model.sensor_dim[index]))

        trunk = lookup(mujoco.mjtObj.mjOBJ_BODY, robot.trunk_body)
        free = [
            j
            for j in range(model.njnt)
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE and model.jnt_bodyid[j] == trunk
        ]
        if not free:
            raise RobotError(
                f"robot {robot.name!r}: the trunk body {robot.trunk_body!r} has no free joint"
            )
        joints = [lookup(mujoco.mjtObj.mjOBJ_JOINT, name) for name in robot.actuator_joints]
        legs = robot.leg_joints["left"] + robot.leg_joints["right"]
        quat, gyro, acc = (sensor_slice(s) for s in _SENSORS)
        pressure = robot.pressure_sensors["left"] + robot.pressure_sensors["right"]
        return cls(
            trunk=trunk,
            root_qpos=int(model.jnt_qposadr[free[0]]),
            root_dof=int(model.jnt_dofadr[free[0]]),
            joint_qpos=model.jnt_qposadr[joints].copy(),
            joint_dof=model.jnt_dofadr[joints].copy(),
            leg_index=np.array([robot.actuator_joints.index(name) for name in legs]),
            arm_targets={
                robot.actuator_joints.index(name): angle for name, angle in robot.arm_pose.items()
            },
            quat=quat,
            gyro=gyro,
            acc=acc,
            pressure=np.array([sensor_slice(name).start for name in pressure]),
            sole_sites=[lookup(mujoco.mjtObj.mjOBJ_SITE, robot.sole_sites[side]) for side in SIDES],
        )
