"""The MuJoCo spec of an imported URDF: bodies, joints, inertias, geoms and position servos.

One body per link (link names kept), the trunk as the free-floating root; hinge / slide joints with
the URDF axes and limits (or the defaults of :mod:`~qwalk.robots.urdf.limits`); ``mimic`` joints
outside the legs follow their leader through an equality constraint; a position servo per moving
joint: ``kp = effort / SERVO_SATURATION_ERROR``, armature ``ARMATURE_PER_TORQUE * effort``; all
overridable. Its torque-speed envelope is the servo
model of :mod:`qwalk.robots.servos` (:func:`servo_model`: stall torque = ``effort``, no-load speed =
``velocity``), applied by the generic build step: force limit ``effort``, joint damping ``effort /
velocity`` (the back-EMF that caps a saturated servo at the URDF velocity limit), rated speed
``velocity``. The URDF's ``<dynamics damping>`` stays only on joints without a servo (mimic
joints): on a servo it would pull the no-load speed below the URDF velocity limit.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import RobotError
from qwalk.robots.overrides import per_joint
from qwalk.robots.servos import ServoModel, ServoSpec
from qwalk.robots.urdf.limits import (
    DEFAULT_EFFORT_PER_WEIGHT,
    DEFAULT_RANGE,
    DEFAULT_VELOCITY,
    Limits,
    joint_limits,
    warn_defaults,
)
from qwalk.robots.urdf.shapes import Geom, rotation_quat, vec
from qwalk.robots.urdf.tree import Node

__all__ = [
    "ARMATURE_PER_TORQUE",
    "MIN_INERTIA",
    "SERVO_SATURATION_ERROR",
    "URDF_SUPPLY_VOLTAGE",
    "Body",
    "Description",
    "Joint",
    "build_spec",
    "describe",
    "per_joint_servos",
    "servo_joints",
    "servo_model",
]

SERVO_SATURATION_ERROR = 0.22
"""[rad] Position error at which a servo reaches its effort limit: kp = effort / this.
(Wolfgang's MX-106: 10 N m / 45 N m/rad.)"""
ARMATURE_PER_TORQUE = 0.0025
"""[kg m² / (N m)] Reflected rotor inertia per newton metre of effort (MX-106: 0.025 kg m²)."""
URDF_SUPPLY_VOLTAGE = 12.0
"""[V] Nominal: a URDF states no voltage, so its limits are taken as at the supply (unscaled)."""
MIN_INERTIA = 1e-8
"""[kg m²] Lower bound of the principal inertias (a point mass of a URDF becomes a tiny ball)."""


@dataclass(frozen=True, kw_only=True)
class Joint:
    """A moving joint and its servo: stall torque ``effort`` [N m], no-load speed ``velocity``
    [rad/s]; ``damping`` [N m s/rad] is the URDF's, kept only on a joint without a servo."""

    name: str
    slide: bool
    axis: tuple[float, float, float]
    range: tuple[float, float]
    """[rad or m] The URDF's lower and upper, else :data:`.limits.DEFAULT_RANGE`."""
    effort: float
    velocity: float
    damping: float
    frictionloss: float
    armature: float
    kp: float
    mimic: tuple[str, float, float] | None
    """(leader joint, multiplier, offset) or None."""


@dataclass(frozen=True, kw_only=True)
class Body:
    """One link as a body: pose in its parent body, the joint it moves on, lumped inertia."""

    name: str
    parent: int
    """Index of the parent body in the body list, -1 for the trunk."""
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]
    joint: Joint | None
    mass: float
    ipos: tuple[float, float, float]
    fullinertia: tuple[float, ...]
    """(ixx, iyy, izz, ixy, ixz, iyz) [kg m²] about the centre of mass, in the body frame."""
    geoms: tuple[Geom, ...]


@dataclass(frozen=True, kw_only=True)
class Description:
    """Everything needed to build the MuJoCo spec of an imported URDF (plain, picklable data)."""

    name: str
    bodies: tuple[Body, ...]


def _joint(
    node: Node, limits: Limits, overrides: dict[str, Any], where: Path | None, default_effort: float
) -> Joint:
    joint = node.joint
    effort = per_joint(
        overrides.get("effort"), joint.name, limits.effort or default_effort, where, "effort"
    )
    velocity = per_joint(
        overrides.get("velocity"),
        joint.name,
        limits.velocity or DEFAULT_VELOCITY,
        where,
        "velocity",
    )
    dynamics = joint.dynamics
    urdf_damping = float(dynamics.damping or 0.0) if dynamics is not None else 0.0
    friction = float(dynamics.friction or 0.0) if dynamics is not None else 0.0
    axis = np.array(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), float)
    mimic = joint.mimic
    return Joint(
        name=joint.name,
        slide=joint.type == "prismatic",
        axis=vec(axis / np.linalg.norm(axis)),
        range=limits.range or DEFAULT_RANGE,
        effort=effort,
        velocity=velocity,
        damping=urdf_damping,
        frictionloss=friction,
        armature=per_joint(
            overrides.get("armature"),
            joint.name,
            ARMATURE_PER_TORQUE * effort,
            where,
            "armature",
        ),
        kp=per_joint(overrides.get("kp"), joint.name, effort / SERVO_SATURATION_ERROR, where, "kp"),
        mimic=(
            None
            if mimic is None
            else (mimic.joint, float(mimic.multiplier or 1.0), float(mimic.offset or 0.0))
        ),
    )


def servo_joints(
    path: Path, nodes: list[Node], overrides: dict[str, Any], where: Path | None, total_mass: float
) -> dict[str, Joint]:
    """Joint name -> the joint and its servo, for every moving link of ``nodes``.

    ``total_mass`` [kg] sets the effort of a joint without a URDF effort limit. A joint without a
    range, effort or velocity takes the defaults of :mod:`~qwalk.robots.urdf.limits`, with one
    RobotWarning naming them.
    """
    default_effort = DEFAULT_EFFORT_PER_WEIGHT * total_mass * 9.81
    moving = [n for n in nodes if n.joint is not None]
    limits = {n.joint.name: joint_limits(path, n.joint) for n in moving}
    warn_defaults(path, limits, overrides, default_effort)
    return {
        n.joint.name: _joint(n, limits[n.joint.name], overrides, where, default_effort)
        for n in moving
    }


def servo_model(name: str, joints: dict[str, Joint]) -> ServoModel:
    """The servo model of an imported robot: one servo type per actuated (not mimic) joint, named
    like it, with the URDF limits (stall torque ``effort``, no-load speed ``velocity``)."""
    return per_joint_servos(
        name,
        {
            joint.name: (joint.effort, joint.velocity, "URDF <limit effort velocity>")
            for joint in joints.values()
            if joint.mimic is None
        },
    )


def per_joint_servos(name: str, figures: dict[str, tuple[float, float, str]]) -> ServoModel:
    """One servo type per joint, named like it, at :data:`URDF_SUPPLY_VOLTAGE`: the servo model
    of an imported URDF or MJCF, from each joint's (stall torque [N m], no-load speed [rad/s],
    source)."""
    try:
        types = {
            joint: ServoSpec(
                name=joint,
                stall_torque=torque,
                no_load_speed=speed,
                voltage=URDF_SUPPLY_VOLTAGE,
                source=source,
            )
            for joint, (torque, speed, source) in figures.items()
        }
    except RobotError as error:
        raise RobotError(f"robot {name!r}: {error}") from None
    return ServoModel(
        robot=name,
        supply_voltage=URDF_SUPPLY_VOLTAGE,
        types=types,
        joints={joint: joint for joint in types},
    )


def describe(
    name: str,
    nodes: list[Node],
    inertias: dict[int, tuple[float, np.ndarray, np.ndarray]],
    joints: dict[str, Joint],
    ground: float,
) -> Description:
    """The plain description of the model: ``nodes`` as bodies, the trunk lowered by ``ground``
    [m] (the lowest point on z = 0)."""
    bodies = []
    for index, node in enumerate(nodes):
        mass, com, inertia = inertias.get(index, (0.0, np.zeros(3), np.zeros((3, 3))))
        pos = node.to_parent[:3, 3].copy()
        if index == 0:
            pos[2] -= ground  # the lowest point on z = 0
        bodies.append(
            Body(
                name=node.link.name,
                parent=node.parent,
                pos=vec(pos),
                quat=rotation_quat(node.to_parent[:3, :3]),
                joint=joints.get(node.joint.name) if node.joint is not None else None,
                mass=mass,
                ipos=vec(com),
                fullinertia=(
                    inertia[0, 0],
                    inertia[1, 1],
                    inertia[2, 2],
                    inertia[0, 1],
                    inertia[0, 2],
                    inertia[1, 2],
                ),
                geoms=tuple(node.geoms or ()),
            )
        )
    return Description(name=name, bodies=tuple(bodies))


def build_spec(description: Description) -> mujoco.MjSpec:
    """The MjSpec of an imported URDF: bodies, joints, inertias, geoms and position servos."""
    spec = mujoco.MjSpec()
    spec.modelname = description.name
    spec.compiler.degree = False
    spec.compiler.boundinertia = MIN_INERTIA
    spec.compiler.balanceinertia = True
    created: list[Any] = []
    for body in description.bodies:
        parent = spec.worldbody if body.parent < 0 else created[body.parent]
        created.append(_add_body(parent, body))
    for body in description.bodies:
        if body.joint is not None:
            _add_servo(spec, body.joint)
    return spec


def _add_body(parent: Any, body: Body) -> Any:
    """Add ``body`` (inertia, joint, geoms) under the spec body ``parent``; return the new one."""
    new = parent.add_body(name=body.name, pos=list(body.pos), quat=list(body.quat))
    # Explicit even when zero: a fixed link's mass is lumped into its moving body, and MuJoCo
    # would otherwise give a body without an inertial the mass of its geoms at water density.
    new.explicitinertial = True
    new.mass = body.mass
    if body.mass > 0.0:
        new.ipos = list(body.ipos)
        new.fullinertia = list(body.fullinertia)
    joint = body.joint
    if joint is not None:
        new.add_joint(
            name=joint.name,
            type=mujoco.mjtJoint.mjJNT_SLIDE if joint.slide else mujoco.mjtJoint.mjJNT_HINGE,
            axis=list(joint.axis),
            range=list(joint.range),
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            damping=joint.damping,
            frictionloss=joint.frictionloss,
            armature=joint.armature,
        )
    for geom in body.geoms:
        new.add_geom(
            name=geom.name,
            type=geom.type,
            size=list(geom.size) + [0.0] * (3 - len(geom.size)),
            pos=list(geom.pos),
            quat=list(geom.quat),
            rgba=[0.45, 0.47, 0.52, 1.0],
        )
    return new


def _add_servo(spec: mujoco.MjSpec, joint: Joint) -> None:
    """The position servo of ``joint`` (its envelope: :func:`servo_model`), or for a mimic joint
    the equality to its leader."""
    if joint.mimic is not None:
        leader, multiplier, offset = joint.mimic
        spec.add_equality(
            name=f"{joint.name}_mimic",
            type=mujoco.mjtEq.mjEQ_JOINT,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            name1=joint.name,
            name2=leader,
            data=[offset, multiplier] + [0.0] * 10,
        )
        return
    actuator = spec.add_actuator(
        name=joint.name, target=joint.name, trntype=mujoco.mjtTrn.mjTRN_JOINT
    )
    actuator.set_to_position(kp=joint.kp)
    actuator.ctrlrange = list(joint.range)
    actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
