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

Kept position servos of the legs too soft to hold the derived standing pose are stiffened
(:func:`standing_gains`): the robot's weight, shared by the two soles and pushing up along each
sole's normal, loads each leg joint with ``τ = |Jᵀ f|`` in the standing pose (``J`` the
Jacobian of the sole site). Where that load would sag some joint more than
:func:`max_standing_sag` (``τ / kp``), every kept leg servo's ``kp`` is scaled by the factor
that brings the worst one to it, so that the model's balance of gains between hip, knee and
ankle holds, each at most to ``stall torque / MIN_SATURATION_ERROR``. A ``kp`` is never lowered.

The override keys ``effort`` (stall torque), ``velocity`` (no-load speed), ``kp`` (of a motor
made servo) and ``armature`` take one number or ``{joint: number}``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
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

__all__ = [
    "MAX_SAG_SHIFT",
    "MIN_SATURATION_ERROR",
    "MotorServo",
    "Servo",
    "convert_motors",
    "max_standing_sag",
    "servo_model",
    "servos",
    "standing_gains",
    "stiffen",
]

MAX_SAG_SHIFT = 0.35
"""Largest shift of the trunk by the static sag of the leg servos under the standing load, per
half sole length (:func:`max_standing_sag`). A sagging knee tilts the trunk back, which loads
the knee more: the Menagerie Apollo (81 kg, knee kp 606 N m/rad in its derived 1.47 rad crouch,
trunk 0.92 m above 0.20 m soles) sagged 0.09 rad (0.83 of its half sole) and fell backwards
within 2.4 s standing; with 0.05 rad it walked at 0.15 m/s but fell walking in place, with
0.03 to 0.04 rad it walked both in place and at 0.15 m/s. The Unitree G1 (kp 500, 0.044 rad
measured, trunk 0.67 m above 0.18 m soles: 0.33) walks as it is and fell at 0.15 m/s with its
gains raised 12 %. One factor for the whole leg: the Apollo with only its knees stiffened
stood but fell walking (41 % of the distance); knees and hip pitch together walked."""
MIN_SATURATION_ERROR = 0.05
"""[rad] A stiffened servo still reaches its stall torque no sooner than this far from its
target: a stiffer one would act as a switch (its force range clips it all the same)."""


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


def max_standing_sag(foot_length: float, trunk_height: float) -> float:
    """[rad] Largest static sag of a kept leg servo: a joint's sag turns the body above it, the
    trunk by up to ``sag × trunk_height`` [m]; that shift is held to :data:`MAX_SAG_SHIFT` of
    the half ``foot_length`` [m], the centre of mass's margin before the robot tips over."""
    return MAX_SAG_SHIFT * foot_length / 2.0 / trunk_height


def standing_gains(
    model: mujoco.MjModel,
    pose: Mapping[str, float],
    legs: Mapping[str, Sequence[str]],
    soles: Mapping[str, str],
    found: Mapping[str, Servo],
    motors: Sequence[MotorServo],
    max_sag: float,
) -> dict[str, float]:
    """Leg joint -> the raised ``kp`` [N m/rad] of the kept position servos when one of them is
    too soft to hold the standing ``pose`` (joint -> angle [rad]) within ``max_sag`` [rad]
    (:func:`max_standing_sag`, module docstring); empty when none is.

    ``model`` is the robot as built (its servos in place); the joints of ``motors`` are left
    out (their ``kp`` is the motors' rule, or the config's).
    """
    data = mujoco.MjData(model)
    for name, angle in pose.items():
        data.qpos[model.joint(name).qposadr[0]] = angle
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    sole_load = float(model.body_subtreemass[0] * -model.opt.gravity[2]) / len(legs)
    actuators = {int(model.actuator_trnid[i, 0]): i for i in range(model.nu)}
    made = {motor.joint for motor in motors}
    own, load = {}, {}
    for side, joints in legs.items():
        site = model.site(soles[side]).id
        jacobian = np.zeros((3, model.nv))
        mujoco.mj_jacSite(model, data, jacobian, None, site)
        force = sole_load * data.site_xmat[site].reshape(3, 3)[:, 2]
        for joint in joints:
            i = actuators[model.joint(joint).id]
            if joint not in made and _is_position(model, i):
                own[joint] = float(model.actuator_gainprm[i, 0])
                load[joint] = abs(float(jacobian[:, model.joint(joint).dofadr[0]] @ force))
    scale = max((load[j] / max_sag / own[j] for j in own), default=1.0)
    if scale <= 1.0:
        return {}
    return {
        joint: max(kp, min(scale * kp, found[joint].stall_torque / MIN_SATURATION_ERROR))
        for joint, kp in own.items()
    }


def stiffen(spec: mujoco.MjSpec, gains: Mapping[str, float]) -> None:
    """Set the ``kp`` of the position servos of the joints of ``gains`` (in place)."""
    for actuator in spec.actuators:
        if actuator.target in gains:
            kp = gains[actuator.target]
            actuator.gainprm[0] = kp
            actuator.biasprm[1] = -kp


def servo_model(name: str, found: dict[str, Servo]) -> ServoModel:
    """The servo model of an imported MJCF: one type per actuated joint, named like it."""
    return per_joint_servos(
        name,
        {
            joint: (servo.stall_torque, servo.no_load_speed, servo.source)
            for joint, servo in found.items()
        },
    )
