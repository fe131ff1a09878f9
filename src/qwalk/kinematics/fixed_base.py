"""The fixed-base model of a robot's legs, and what every solver of `LegIK` reads from it.

The root free joint is removed and the model is moved so that its world frame *is* the trunk
frame, and everything that is not on a trunk-to-sole chain (arms, head, sensors, actuators) is
dropped. Only the leg joints remain, so the arms and head cannot move (they do not change where
the soles are). `FixedBaseLegs` adds the leg joints' addresses, the sole sites, the bent-knee
seed, the joint limits and the joint couplings of that model.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from qwalk.errors import RobotError
from qwalk.geometry import SIDES
from qwalk.kinematics.couplings import JointCoupling, is_leg_coupling, joint_couplings
from qwalk.kinematics.legs import LegModel

__all__ = ["FixedBaseLegs", "fixed_base_legs", "fixed_base_model"]

TRUNK_POSE_TOLERANCE = 1e-9
"""[m] and [rad]: how close the fixed-base world frame must come to the trunk frame."""


@dataclass(frozen=True, kw_only=True)
class FixedBaseLegs:
    """The fixed-base leg model of a robot (`fixed_base_model`) and its constants.

    Attributes:
        name: the robot's name, for error messages.
        model: the fixed-base model (world frame = trunk frame, only leg joints; nq = nv).
        qpos_adr: (n_left + n_right,) qpos address of each leg joint, in leg order (left leg
            first, each hip to ankle).
        dof_adr: (n_left + n_right,) dof address of each leg joint, in leg order.
        site_ids: the left and the right sole site.
        seed: (nv,) the bent-knee seed [rad] (or [m]): ``qpos0`` with `ik_seed` on top.
        q_min, q_max: (nv,) joint limits [rad] (or [m]), -inf / inf for unlimited joints.
        couplings: the model's `JointCoupling` s (empty for most robots).
    """

    name: str
    model: mujoco.MjModel
    qpos_adr: np.ndarray
    dof_adr: np.ndarray
    site_ids: tuple[int, ...]
    seed: np.ndarray
    q_min: np.ndarray
    q_max: np.ndarray
    couplings: tuple[JointCoupling, ...]


def fixed_base_legs(robot: LegModel) -> FixedBaseLegs:
    """The fixed-base leg model of `robot` and its constants, checked.

    Raises:
        RobotError: the robot's legs cannot be made into a fixed-base model (see
            `fixed_base_model`), its joint equalities are not supported, or `ik_seed` names a
            joint that is not a leg joint or lies outside the joint limits.
    """
    model = fixed_base_model(robot)
    names = robot.leg_joints["left"] + robot.leg_joints["right"]
    joint_ids = np.array([model.joint(name).id for name in names])
    seed = model.qpos0.copy()
    for name, angle in robot.ik_seed.items():
        if name not in names:
            raise RobotError(f"ik_seed joint {name!r} of {robot.name} is not a leg joint")
        seed[model.jnt_qposadr[model.joint(name).id]] = angle
    limited = model.jnt_limited.astype(bool)
    q_min = np.where(limited, model.jnt_range[:, 0], -np.inf)[model.dof_jntid]
    q_max = np.where(limited, model.jnt_range[:, 1], np.inf)[model.dof_jntid]
    outside = [
        model.joint(j).name for j in range(model.njnt) if not q_min[j] <= seed[j] <= q_max[j]
    ]
    if outside:
        raise RobotError(f"ik_seed of {robot.name} is outside the limits of joints {outside}")
    return FixedBaseLegs(
        name=robot.name,
        model=model,
        qpos_adr=model.jnt_qposadr[joint_ids],
        dof_adr=model.jnt_dofadr[joint_ids],
        site_ids=tuple(model.site(robot.sole_sites[side]).id for side in SIDES),
        seed=seed,
        q_min=q_min,
        q_max=q_max,
        couplings=joint_couplings(model, robot),
    )


def _leg_chain_bodies(
    spec: mujoco.MjSpec, robot: LegModel
) -> tuple[set[str], dict[str, list[str]]]:
    """Bodies from the world down to each sole site, and the joints on each trunk-to-sole chain.

    Returns:
        The names of every body on a world-to-sole path, and per side the names of the joints
        between the trunk body (exclusive) and the sole site's body (inclusive).
    """
    if spec.body(robot.trunk_body) is None:
        raise RobotError(f"trunk body {robot.trunk_body!r} is not in the model of {robot.name}")
    keep: set[str] = set()
    chain_joints: dict[str, list[str]] = {}
    for side in SIDES:
        site = spec.site(robot.sole_sites[side])
        if site is None:
            raise RobotError(
                f"sole site {robot.sole_sites[side]!r} is not in the model of {robot.name}"
            )
        body = site.parent
        joints: list[str] = []
        below_trunk = True
        while body.name != "world":
            keep.add(body.name)
            if body.name == robot.trunk_body:
                below_trunk = False
            elif below_trunk:
                joints.extend(j.name for j in body.joints)
            body = body.parent
        if below_trunk:
            raise RobotError(
                f"sole site {site.name!r} of {robot.name} is not below the trunk body "
                f"{robot.trunk_body!r}"
            )
        chain_joints[side] = joints
    return keep, chain_joints


def fixed_base_model(robot: LegModel) -> mujoco.MjModel:
    """The legs of `robot` on a fixed trunk: world frame = trunk frame, only leg joints.

    A held joint on both trunk-to-sole chains (a waist) is frozen at its ``arm_pose`` angle.

    Of the equality constraints only the active joint equalities between two leg joints remain.

    Raises:
        RobotError: a sole site or the trunk body is missing, a trunk-to-sole chain holds a joint
            that is neither a leg joint of that side nor held (``arm_pose``: a waist above both
            legs, frozen at its angle), or misses one, or a joint sits above the trunk.
    """
    spec = robot.make_spec()
    keep, chain_joints = _leg_chain_bodies(spec, robot)
    leg_joint_names = {name for side in SIDES for name in robot.leg_joints[side]}
    held = {
        name: robot.arm_pose[name]
        for side in SIDES
        for name in chain_joints[side]
        if name not in leg_joint_names and name in robot.arm_pose
    }
    for side in SIDES:
        chain = sorted(name for name in chain_joints[side] if name not in held)
        if chain != sorted(robot.leg_joints[side]):
            raise RobotError(
                f"the joints from {robot.trunk_body!r} to sole site "
                f"{robot.sole_sites[side]!r} of {robot.name} are {chain}, "
                f"but its {side} leg joints are {sorted(robot.leg_joints[side])}"
            )
    for name, angle in held.items():
        _freeze(spec, name, angle)
    _prune_to_legs(spec, robot, keep, leg_joint_names)
    return _put_trunk_on_world(spec, robot)


def _freeze(spec: mujoco.MjSpec, name: str, angle: float) -> None:
    """Replace the held joint ``name`` on a trunk-to-sole chain (a waist both legs hang from)
    by its body's pose at ``angle`` [rad] (or [m]): ``body · T(p) R(a, θ) T(-p)`` for a hinge
    of axis ``a`` through ``p``, a shift ``θ a`` for a slide, ``θ`` from the joint's ``qpos0``.

    Raises:
        RobotError: the joint shares its body with another joint (their order would matter).
    """
    model = spec.compile()
    joint = model.joint(name)
    body = int(model.jnt_bodyid[joint.id])
    if model.body_jntnum[body] != 1:
        raise RobotError(
            f"held joint {name!r} shares its body {model.body(body).name!r} with another joint"
        )
    theta = angle - float(model.qpos0[model.jnt_qposadr[joint.id]])
    axis, anchor = model.jnt_axis[joint.id], model.jnt_pos[joint.id]
    pos, quat = model.body_pos[body].copy(), model.body_quat[body].copy()
    rotation, turned = np.empty(4), np.empty(3)
    if model.jnt_type[joint.id] == mujoco.mjtJoint.mjJNT_SLIDE:
        rotation[:], turned[:] = (1.0, 0.0, 0.0, 0.0), anchor - theta * axis
    else:
        mujoco.mju_axisAngle2Quat(rotation, axis, theta)
        mujoco.mju_rotVecQuat(turned, anchor, rotation)
    shift = np.empty(3)
    mujoco.mju_rotVecQuat(shift, anchor - turned, quat)
    frozen = spec.body(model.body(body).name)
    frozen.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
    frozen.pos = pos + shift
    mujoco.mju_mulQuat(quat, quat.copy(), rotation)
    frozen.quat = quat
    spec.delete(spec.joint(name))


def _prune_to_legs(
    spec: mujoco.MjSpec, robot: LegModel, keep: set[str], leg_joint_names: set[str]
) -> None:
    """Delete from `spec` all but the bodies `keep`, the leg joints and their couplings.

    Raises:
        RobotError: a joint that is not a leg joint sits above the trunk, or a leg joint is not
            a hinge or slide.
    """
    for group in (
        spec.sensors,
        spec.actuators,
        spec.keys,
        spec.tendons,
        spec.pairs,
        spec.excludes,
        spec.cameras,
        spec.lights,
    ):
        for element in list(group):
            spec.delete(element)
    for equality in list(spec.equalities):
        if not is_leg_coupling(equality, leg_joint_names):
            spec.delete(equality)
    off_chain = [
        child
        for body in [spec.worldbody, *(spec.body(name) for name in keep)]
        for child in body.bodies
        if child.name not in keep
    ]
    for body in off_chain:
        spec.delete(body)
    for joint in list(spec.joints):
        if joint.type == mujoco.mjtJoint.mjJNT_FREE:
            spec.delete(joint)
        elif joint.name not in leg_joint_names:
            raise RobotError(
                f"joint {joint.name!r} of {robot.name} lies between the world and the trunk body"
            )
        elif joint.type not in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE):
            raise RobotError(f"leg joint {joint.name!r} of {robot.name} is not a hinge or slide")


def _put_trunk_on_world(spec: mujoco.MjSpec, robot: LegModel) -> mujoco.MjModel:
    """Compile `spec` with its top body moved so that the trunk lands on the world frame.

    Raises:
        RobotError: the compiled trunk is not on the world frame to `TRUNK_POSE_TOLERANCE`.
    """
    # Move the top body so that the trunk lands on the world frame: top' = trunk⁻¹ · top.
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    trunk = model.body(robot.trunk_body).id
    top_id = model.body_rootid[trunk]
    top = spec.body(model.body(top_id).name)
    trunk_quat_inv, top_pos, top_quat = np.empty(4), np.empty(3), np.empty(4)
    mujoco.mju_negQuat(trunk_quat_inv, data.xquat[trunk])
    mujoco.mju_rotVecQuat(top_pos, data.xpos[top_id] - data.xpos[trunk], trunk_quat_inv)
    mujoco.mju_mulQuat(top_quat, trunk_quat_inv, data.xquat[top_id])
    top.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
    top.pos, top.quat = top_pos, top_quat
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    trunk = model.body(robot.trunk_body).id
    if (
        np.abs(data.xpos[trunk]).max() > TRUNK_POSE_TOLERANCE
        or np.abs(data.xmat[trunk] - np.eye(3).ravel()).max() > TRUNK_POSE_TOLERANCE
    ):
        raise RobotError(f"cannot put the trunk of {robot.name} on the world frame")
    return model
