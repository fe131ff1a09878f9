"""Coupled leg joints: the linear joint equalities of a robot's model, one variable per pair.

Every active joint equality (``mjEQ_JOINT``) of the robot's model between two leg joints,
``q_1 - q_1,ref = a_0 + a_1 (q_2 - q_2,ref)`` with a linear polynomial, is a `JointCoupling`:
the dependent joint follows the independent one exactly (the NAO's one HipYawPitch motor,
``RHipYawPitch = LHipYawPitch``). `qwalk.kinematics.reduced` turns them into the reduced
coordinates the Newton and batch solvers step in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from qwalk.errors import ParameterError, RobotError
from qwalk.kinematics.legs import LegModel

__all__ = ["JointCoupling", "is_leg_coupling", "joint_couplings"]


@dataclass(frozen=True, kw_only=True)
class JointCoupling:
    """A leg joint that follows another: ``q[dependent] = offset + ratio · q[independent]``.

    Read from a linear ``mjEQ_JOINT`` equality of the robot's model (``joint1`` is the dependent
    joint, ``joint2`` the independent one); chains of equalities are resolved to the joint at
    their root, so `independent` never is itself dependent.

    Attributes:
        dependent: the joint whose angle is set from the other one.
        independent: the joint that is a variable of the IK.
        ratio: ``dq_dependent / dq_independent`` [unitless].
        offset: [rad] (or [m]) the dependent angle at independent angle 0.
        equality: the name (or ``"equality <id>"``) of the model's equality constraint.
    """

    dependent: str
    independent: str
    ratio: float
    offset: float
    equality: str

    def __post_init__(self) -> None:
        if self.dependent == self.independent:
            raise ParameterError(f"joint {self.dependent!r} cannot be coupled to itself")
        if not (math.isfinite(self.ratio) and math.isfinite(self.offset)):
            raise ParameterError("JointCoupling ratio and offset must be finite")


def is_leg_coupling(equality: mujoco.MjsEquality, leg_joints: set[str]) -> bool:
    """Whether a spec equality is an active joint equality between two leg joints."""
    return (
        equality.type == mujoco.mjtEq.mjEQ_JOINT
        and bool(equality.active)
        and equality.name1 in leg_joints
        and equality.name2 in leg_joints
    )


def joint_couplings(model: mujoco.MjModel, robot: LegModel) -> tuple[JointCoupling, ...]:
    """The couplings of the fixed-base model's joint equalities (all are between leg joints).

    Raises:
        RobotError: an equality's polynomial is not linear, a joint is made dependent by two
            equalities, or the equalities form a loop.
    """
    direct: dict[int, tuple[int, float, float, str]] = {}
    for eq in range(model.neq):
        name = model.equality(eq).name or f"equality {eq}"
        dependent, independent = int(model.eq_obj1id[eq]), int(model.eq_obj2id[eq])
        polycoef = model.eq_data[eq, :5]
        if np.any(polycoef[2:] != 0.0):
            raise RobotError(
                f"joint equality {name!r} of {robot.name} is not linear (polycoef "
                f"{polycoef.tolist()}); LegIK supports q1 = a0 + a1 q2 only"
            )
        if dependent in direct:
            raise RobotError(
                f"leg joint {model.joint(dependent).name!r} of {robot.name} is made dependent "
                f"by two joint equalities: {direct[dependent][3]!r} and {name!r}"
            )
        ref1 = model.qpos0[model.jnt_qposadr[dependent]]
        ref2 = model.qpos0[model.jnt_qposadr[independent]]
        ratio = float(polycoef[1])
        direct[dependent] = (independent, ratio, float(ref1 + polycoef[0] - ratio * ref2), name)
    couplings = []
    for dependent, (independent, ratio, offset, name) in direct.items():
        visited = {dependent}
        while independent in direct:
            if independent in visited:
                raise RobotError(
                    f"the joint equalities of {robot.name} form a loop through leg joint "
                    f"{model.joint(independent).name!r}"
                )
            visited.add(independent)
            root, root_ratio, root_offset, _ = direct[independent]
            independent, ratio, offset = root, ratio * root_ratio, offset + ratio * root_offset
        couplings.append(
            JointCoupling(
                dependent=model.joint(dependent).name,
                independent=model.joint(independent).name,
                ratio=ratio,
                offset=offset,
                equality=name,
            )
        )
    return tuple(couplings)
