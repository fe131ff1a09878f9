"""The servos of an imported MJCF: what its actuators and joints say, and the motors made servos.

Every actuator must drive a joint and be a position servo (kept as it is: its ``kp`` and damping)
or a torque ``motor`` (made a position servo). Each actuated joint gets the servo model of
:mod:`qwalk.robots.servos`:

- stall torque: the smallest of the actuator's ``forcerange``, the joint's ``actuatorfrcrange``
  and, for a motor, ``ctrlrange × gear`` (the largest torque it can command), where the model
  limits them; with none of them, :data:`~qwalk.robots.urdf.limits.DEFAULT_EFFORT_PER_WEIGHT`
  times the robot's weight (the URDF import's default);
- no-load speed: stall torque / the joint's ``damping`` when the model damps the joint (the
  damping is then kept as the servo's back-EMF), else
  :data:`~qwalk.robots.urdf.limits.DEFAULT_VELOCITY` (an MJCF has no figure for it);
- a motor becomes a position servo with ``kp = stall torque / SERVO_SATURATION_ERROR``, gear 1,
  the joint's range as control range (:data:`~qwalk.robots.urdf.limits.DEFAULT_RANGE` when
  unlimited), and, if its joint has no armature, ``ARMATURE_PER_TORQUE × stall torque`` (the URDF
  import's rules).

The override keys ``effort`` (stall torque), ``velocity`` (no-load speed), ``kp`` (of a motor
made servo) and ``armature`` take one number or ``{joint: number}``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import RobotError
from qwalk.robots.overrides import per_joint
from qwalk.robots.servos import ServoModel
from qwalk.robots.urdf.limits import DEFAULT_EFFORT_PER_WEIGHT, DEFAULT_RANGE, DEFAULT_VELOCITY
from qwalk.robots.urdf.spec import ARMATURE_PER_TORQUE, SERVO_SATURATION_ERROR, per_joint_servos

__all__ = ["MotorServo", "Servo", "convert_motors", "servo_model", "servos"]


@dataclass(frozen=True, kw_only=True)
class Servo:
    """The servo of one actuated joint: stall torque [N m], no-load speed [rad/s]."""

    joint: str
    stall_torque: float
    no_load_speed: float
    source: str


@dataclass(frozen=True, kw_only=True)
class MotorServo:
    """A ``motor`` actuator made a position servo (plain data: the spec builder applies it)."""

    actuator: int
    """Index of the actuator in the model."""
    joint: str
    kp: float
    ctrlrange: tuple[float, float]
    armature: float | None
    """[kg m²] The joint's new armature, None to keep the model's."""


def _is_position(model: mujoco.MjModel, i: int) -> bool:
    return bool(
        model.actuator_gaintype[i] == mujoco.mjtGain.mjGAIN_FIXED
        and model.actuator_biastype[i] == mujoco.mjtBias.mjBIAS_AFFINE
        and model.actuator_biasprm[i, 1] == -model.actuator_gainprm[i, 0] != 0.0
    )


def _is_motor(model: mujoco.MjModel, i: int) -> bool:
    return bool(
        model.actuator_gaintype[i] == mujoco.mjtGain.mjGAIN_FIXED
        and model.actuator_biastype[i] == mujoco.mjtBias.mjBIAS_NONE
        and model.actuator_dyntype[i] == mujoco.mjtDyn.mjDYN_NONE
    )


def _torque_limits(model: mujoco.MjModel, i: int, motor: bool) -> list[tuple[float, str]]:
    """The torque bounds the model gives actuator ``i`` and its joint, with their sources."""
    joint = model.actuator_trnid[i, 0]
    bounds = []
    if model.actuator_forcelimited[i]:
        bounds.append((float(np.min(np.abs(model.actuator_forcerange[i]))), "forcerange"))
    if model.jnt_actfrclimited[joint]:
        bounds.append((float(np.min(np.abs(model.jnt_actfrcrange[joint]))), "actuatorfrcrange"))
    if motor and model.actuator_ctrllimited[i]:
        reach = float(np.min(np.abs(model.actuator_ctrlrange[i])) * abs(model.actuator_gear[i, 0]))
        bounds.append((reach, "ctrlrange x gear"))
    return [b for b in bounds if b[0] > 0.0]


def servos(
    path: Path, model: mujoco.MjModel, overrides: dict[str, Any], where: Path | None
) -> tuple[dict[str, Servo], tuple[MotorServo, ...]]:
    """Actuated joint -> its servo, and the motors to make position servos (module docstring).

    Raises:
        RobotError: an actuator that drives no joint, or is neither a position servo nor a motor.
    """
    weight = float(model.body_subtreemass[0]) * 9.81
    found: dict[str, Servo] = {}
    motors = []
    for i in range(model.nu):
        name = model.actuator(i).name or f"#{i}"
        if model.actuator_trntype[i] != mujoco.mjtTrn.mjTRN_JOINT:
            raise RobotError(f"{path}: actuator {name!r} drives no joint; qwalk needs joint servos")
        motor = _is_motor(model, i)
        if not motor and not _is_position(model, i):
            raise RobotError(
                f"{path}: actuator {name!r} is neither a position servo nor a torque motor"
            )
        joint_id = int(model.actuator_trnid[i, 0])
        joint = model.joint(joint_id).name
        bounds = _torque_limits(model, i, motor)
        torque, source = min(bounds) if bounds else (DEFAULT_EFFORT_PER_WEIGHT * weight, "default")
        torque = per_joint(overrides.get("effort"), joint, torque, where, "effort")
        damping = float(model.dof_damping[model.jnt_dofadr[joint_id]])
        speed = torque / damping if damping > 0.0 else DEFAULT_VELOCITY
        speed = per_joint(overrides.get("velocity"), joint, speed, where, "velocity")
        found[joint] = Servo(
            joint=joint,
            stall_torque=torque,
            no_load_speed=speed,
            source=f"MJCF {source}; no-load speed "
            + ("torque / joint damping" if damping > 0.0 else "default"),
        )
        if motor:
            motors.append(_motor_servo(model, i, joint_id, torque, overrides, where))
    return found, tuple(motors)


def _motor_servo(
    model: mujoco.MjModel,
    i: int,
    joint_id: int,
    torque: float,
    overrides: dict[str, Any],
    where: Path | None,
) -> MotorServo:
    joint = model.joint(joint_id).name
    limited = bool(model.jnt_limited[joint_id])
    lo, hi = (float(v) for v in model.jnt_range[joint_id]) if limited else DEFAULT_RANGE
    armature = float(model.dof_armature[model.jnt_dofadr[joint_id]])
    default_armature = armature if armature > 0.0 else ARMATURE_PER_TORQUE * torque
    return MotorServo(
        actuator=i,
        joint=joint,
        kp=per_joint(overrides.get("kp"), joint, torque / SERVO_SATURATION_ERROR, where, "kp"),
        ctrlrange=(lo, hi),
        armature=per_joint(overrides.get("armature"), joint, default_armature, where, "armature"),
    )


def convert_motors(spec: mujoco.MjSpec, motors: tuple[MotorServo, ...]) -> None:
    """Make the ``motors`` of ``spec`` position servos (in place); their force range and damping
    come with the servo model."""
    actuators = list(spec.actuators)
    for motor in motors:
        actuator = actuators[motor.actuator]
        actuator.set_to_position(kp=motor.kp)
        actuator.gear = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        actuator.ctrlrange = list(motor.ctrlrange)
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        if motor.armature is not None:
            spec.joint(motor.joint).armature = motor.armature


def servo_model(name: str, found: dict[str, Servo]) -> ServoModel:
    """The servo model of an imported MJCF: one type per actuated joint, named like it."""
    return per_joint_servos(
        name,
        {
            joint: (servo.stall_torque, servo.no_load_speed, servo.source)
            for joint, servo in found.items()
        },
    )
