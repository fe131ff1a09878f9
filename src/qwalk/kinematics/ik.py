"""Leg inverse kinematics: joint angles that put both soles at given poses in the trunk frame.

`LegIK` builds a fixed-base kinematic model of the robot: the root free joint is removed and the
model is moved so that its world frame *is* the trunk frame, and everything that is not on a
trunk-to-sole chain (arms, head, sensors, actuators) is dropped. Only the leg joints remain, so the
arms and head cannot move (they do not change where the soles are). Nothing here assumes an
analytic leg: hip axes that do not intersect (Wolfgang's 23 mm yaw-pitch offset) are fine.

Two solvers share that model, the tolerances and the cost:

- ``method="mink"`` (the default, general path): each iteration is one `mink.solve_ik` QP (daqp)
  with a `FrameTask` per sole, a low-cost `PostureTask` towards the bent-knee seed and a
  `ConfigurationLimit`.
- ``method="newton"``: the same objective without the QP, a damped least-squares (Levenberg-
  Marquardt) Gauss-Newton step in numpy on the sole-site Jacobians (`mujoco.mj_jacSite`),
  followed by clipping to the joint limits. About an order of magnitude cheaper per iteration.

Both warm-start from the previous solution and stop as soon as both soles are within tolerance.

Coupled joints. Every active joint equality (``mjEQ_JOINT``) of the robot's model between two leg
joints, ``q_1 - q_1,ref = a_0 + a_1 (q_2 - q_2,ref)`` with a linear polynomial, is honoured: the
NAO's one HipYawPitch motor is such a pair, ``RHipYawPitch = LHipYawPitch``. The coupled pair is
one variable, the independent joint (`JointCoupling`); the dependent joint follows it exactly.
The Newton path solves in these reduced coordinates ``z`` with ``q = q_off + T z``: its Jacobian is
``J T`` (the dependent joint's column added, times ``a_1``, to the independent joint's column),
its posture and damping terms are those of the full problem restricted to ``q = q_off + T z``
(metric ``TᵀT``), and the independent joint is clipped to the intersection of both joints'
ranges. The mink path passes the equality to the QP as a hard constraint
(`mink.EqualityConstraintTask` in ``constraints``). Both paths therefore solve the same problem.

With a coupling the two soles' 12 pose targets are met by fewer joints (11 on the NAO), so a pair
of targets is in general reachable only up to a residual: the least-squares solution (both soles
weighted equally unless `LegIK.solve` is told the support sole) leaves it mostly in the soles'
yaw, and `IKResult` reports it. As such targets are not met exactly, a coupled solve also stops
once a step moves no joint by more than ``step_tolerance``. A robot without such an equality is
solved exactly as before (the same code path).

Batches. `LegIK.solve_batch` solves the targets of a whole run at once (the optimizer's open-loop
trials know them all before the physics runs): the same Newton step as above, vectorised over the
ticks in numpy on a kinematic chain of each leg read from the fixed-base model (its own forward
kinematics and geometric Jacobians, which equal MuJoCo's to round-off). That batched numerical
core lives in `qwalk.kinematics.chain`; `LegIK` only drives it. It never touches the sequential
solver's warm start. What makes it cheap is the initial guess: every
`BATCH_KEYFRAME_STRIDE`-th tick is solved from the seed, the ticks between start from the
interpolation of their solved neighbours, and only the ticks not yet within tolerance iterate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import mink
import mujoco
import numpy as np

from qwalk.errors import ParameterError, RobotError
from qwalk.kinematics.chain import (
    chain_forward,
    chain_jacobian,
    cholesky_solve,
    interpolate,
    leg_chain,
    pose_errors,
)

if TYPE_CHECKING:
    from qwalk.robots.robot import Robot

__all__ = ["BatchIKResult", "IKMethod", "IKResult", "JointCoupling", "LegIK"]

IKMethod = Literal["mink", "newton"]
Side = Literal["left", "right"]
METHODS: tuple[str, ...] = ("mink", "newton")
SIDES: tuple[str, str] = ("left", "right")
COUPLING_TOLERANCE = 1e-9
"""[rad] or [m]: how closely the `ik_seed` must satisfy the joint couplings."""
TRUNK_POSE_TOLERANCE = 1e-9
"""[m] and [rad]: how close the fixed-base world frame must come to the trunk frame."""
QP_SOLVER = "daqp"
"""The QP solver mink uses (the only one installed with qwalk)."""
IK_DT = 1.0
"""[s] Integration step of mink's differential IK; with task gain 1 a QP is a full Newton step."""
BATCH_KEYFRAME_STRIDE = 8
"""Ticks between the keyframes `LegIK.solve_batch` solves from the seed (the rest start from
their interpolation). Short enough that an interpolated tick converges in one or two steps."""


@dataclass(frozen=True, kw_only=True)
class IKResult:
    """The outcome of one `LegIK.solve`.

    Attributes:
        q: (n_left + n_right,) leg joint angles [rad] (or [m] for slide joints), in the order
            ``robot.leg_joints["left"] + robot.leg_joints["right"]``.
        position_error: [m] largest distance between a sole site and its target, by forward
            kinematics of `q`.
        rotation_error: [rad] largest rotation angle between a sole site and its target.
        iterations: solver iterations used (0 when the warm start was already within tolerance).
    """

    q: np.ndarray
    position_error: float
    rotation_error: float
    iterations: int

    def __post_init__(self) -> None:
        if self.q.ndim != 1:
            raise ParameterError(f"IKResult.q must be one-dimensional, got shape {self.q.shape}")
        if self.position_error < 0.0 or self.rotation_error < 0.0 or self.iterations < 0:
            raise ParameterError("IKResult errors and iterations must be non-negative")


@dataclass(frozen=True, kw_only=True)
class BatchIKResult:
    """The outcome of one `LegIK.solve_batch`: one `IKResult` per tick, as arrays.

    Attributes:
        q: (T, n_left + n_right) leg joint angles [rad] (or [m]), leg order as `IKResult.q`.
        position_error: (T,) [m] largest sole position error per tick, by forward kinematics.
        rotation_error: (T,) [rad] largest sole rotation error per tick.
        iterations: (T,) Newton steps each tick took from its initial guess (the seed for a
            keyframe, the interpolation of its neighbours otherwise).
    """

    q: np.ndarray
    position_error: np.ndarray
    rotation_error: np.ndarray
    iterations: np.ndarray

    def __post_init__(self) -> None:
        ticks = self.q.shape[0] if self.q.ndim == 2 else -1
        if any(a.shape != (ticks,) for a in self._per_tick()):
            raise ParameterError(
                f"BatchIKResult needs q of shape (T, n) and (T,) errors and iterations, got "
                f"{self.q.shape} and {[a.shape for a in self._per_tick()]}"
            )

    def _per_tick(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.position_error, self.rotation_error, self.iterations

    def tick(self, index: int) -> IKResult:
        """The `IKResult` of one tick (for code that reports a single solve)."""
        return IKResult(
            q=self.q[index].copy(),
            position_error=float(self.position_error[index]),
            rotation_error=float(self.rotation_error[index]),
            iterations=int(self.iterations[index]),
        )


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


def _is_leg_coupling(equality: mujoco.MjsEquality, leg_joints: set[str]) -> bool:
    """Whether a spec equality is an active joint equality between two leg joints."""
    return (
        equality.type == mujoco.mjtEq.mjEQ_JOINT
        and bool(equality.active)
        and equality.name1 in leg_joints
        and equality.name2 in leg_joints
    )


def _joint_couplings(model: mujoco.MjModel, robot: Robot) -> tuple[JointCoupling, ...]:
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


def _leg_chain_bodies(spec: mujoco.MjSpec, robot: Robot) -> tuple[set[str], dict[str, list[str]]]:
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


def _fixed_base_model(robot: Robot) -> mujoco.MjModel:
    """The legs of `robot` on a fixed trunk: world frame = trunk frame, only leg joints.

    Of the equality constraints only the active joint equalities between two leg joints remain.

    Raises:
        RobotError: a sole site or the trunk body is missing, a trunk-to-sole chain holds a joint
            that is not a leg joint of that side (or misses one), or a joint sits above the trunk.
    """
    spec = robot.make_spec()
    keep, chain_joints = _leg_chain_bodies(spec, robot)
    for side in SIDES:
        if sorted(chain_joints[side]) != sorted(robot.leg_joints[side]):
            raise RobotError(
                f"the joints from {robot.trunk_body!r} to sole site "
                f"{robot.sole_sites[side]!r} of {robot.name} are {sorted(chain_joints[side])}, "
                f"but its {side} leg joints are {sorted(robot.leg_joints[side])}"
            )
    leg_joint_names = {name for side in SIDES for name in robot.leg_joints[side]}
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
        if not _is_leg_coupling(equality, leg_joint_names):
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


class LegIK:
    """Inverse kinematics of both legs for sole poses given in the trunk frame.

    Example::

        ik = LegIK(load_robot("wolfgang"))
        left, right = walk_output.trunk_to_soles()
        result = ik.solve(left, right)   # result.q: leg joint targets [rad]
        # A whole open-loop run at once, (T, 4, 4) targets each: result.q is (T, n).
        batch = ik.solve_batch(lefts, rights)

    The problem solved at each iteration, with ``e`` the 6-D pose error of each sole (position
    [m], rotation [rad]), ``J`` its Jacobian, ``w`` its weight (1, or `support_weight` for the
    support sole when `solve` is told it) and ``q*`` the bent-knee seed, is::

        min_dq  Σ_soles w² |J dq - e|²  +  posture_cost² |q + dq - q*|²
                + (damping + lm_damping · Σ w²|e|²) |dq|²
        s.t.    q_min <= q + dq <= q_max,   dq_dependent = ratio · dq_independent

    the last for every `JointCoupling` of the robot (none on most robots).

    Args:
        robot: the robot (only `make_spec`, `trunk_body`, `sole_sites`, `leg_joints`, `ik_seed`
            and `name` are used).
        method: ``"mink"`` (QP per iteration, default) or ``"newton"`` (damped least squares in
            numpy with clipping to the joint limits).
        iterations: at most this many iterations per `solve`.
        position_tolerance: [m] stop once every sole is this close to its target.
        rotation_tolerance: [rad] ... and this close in rotation angle.
        damping: constant Levenberg-Marquardt damping [unitless, same scale as the squared costs].
        lm_damping: error-dependent damping (scale of ``Σ|e|²``), which keeps steps towards
            unreachable targets small.
        posture_cost: weight of the posture task towards the seed; small, so that it only picks
            a solution (bent knees) and barely biases the sole poses.
        support_weight: [unitless, >= 1] weight of the support sole's pose error when `solve`
            is given ``support``; with coupled joints it sends the residual to the other sole.
        yaw_weight: [unitless, in (0, 1]] with coupled joints, weight of each sole's yaw error
            (its rotation about its own normal z) relative to the other rows, so that the
            residual goes into the soles' yaw, not into their positions, roll or pitch. Not
            used without couplings.
        step_tolerance: [rad] (or [m]) with coupled joints, a solve also stops once a step moves
            no joint by more than this (the targets are then met as well as they can be).

    Attributes:
        couplings: the robot's `JointCoupling` s (empty for most robots).

    Raises:
        ParameterError: an unknown method, a non-positive iteration count or tolerance, or a
            support weight below 1.
        RobotError: the robot's legs cannot be made into a fixed-base model, its joint
            equalities are not supported, or `ik_seed` breaks them (see messages).
    """

    def __init__(
        self,
        robot: Robot,
        *,
        method: IKMethod = "mink",
        iterations: int = 20,
        position_tolerance: float = 1e-4,
        rotation_tolerance: float = 1e-3,
        damping: float = 1e-8,
        lm_damping: float = 0.1,
        posture_cost: float = 1e-3,
        support_weight: float = 10.0,
        yaw_weight: float = 0.1,
        step_tolerance: float = 1e-5,
    ) -> None:
        if method not in METHODS:
            raise ParameterError(f"unknown IK method {method!r}; choose one of {list(METHODS)}")
        if iterations < 1:
            raise ParameterError(f"iterations must be at least 1, got {iterations}")
        if position_tolerance <= 0.0 or rotation_tolerance <= 0.0 or step_tolerance <= 0.0:
            raise ParameterError("IK tolerances must be positive")
        if damping < 0.0 or lm_damping < 0.0 or posture_cost < 0.0:
            raise ParameterError("IK damping, lm_damping and posture_cost must be >= 0")
        if not support_weight >= 1.0:
            raise ParameterError(f"support_weight must be at least 1, got {support_weight}")
        if not 0.0 < yaw_weight <= 1.0:
            raise ParameterError(f"yaw_weight must be in (0, 1], got {yaw_weight}")
        self.robot = robot
        self.method: IKMethod = method
        self.iterations = iterations
        self.position_tolerance = position_tolerance
        self.rotation_tolerance = rotation_tolerance
        self.damping = damping
        self.lm_damping = lm_damping
        self.posture_cost = posture_cost
        self.support_weight = support_weight
        self.yaw_weight = yaw_weight
        self.step_tolerance = step_tolerance

        self.model = _fixed_base_model(robot)
        model = self.model
        names = robot.leg_joints["left"] + robot.leg_joints["right"]
        joint_ids = np.array([model.joint(name).id for name in names])
        self._qpos_adr = model.jnt_qposadr[joint_ids]
        self._dof_adr = model.jnt_dofadr[joint_ids]
        self._site_ids = tuple(model.site(robot.sole_sites[side]).id for side in SIDES)
        self._seed = model.qpos0.copy()
        for name, angle in robot.ik_seed.items():
            if name not in names:
                raise RobotError(f"ik_seed joint {name!r} of {robot.name} is not a leg joint")
            self._seed[model.jnt_qposadr[model.joint(name).id]] = angle
        limited = model.jnt_limited.astype(bool)
        self._q_min = np.where(limited, model.jnt_range[:, 0], -np.inf)[model.dof_jntid]
        self._q_max = np.where(limited, model.jnt_range[:, 1], np.inf)[model.dof_jntid]
        outside = [
            model.joint(j).name
            for j in range(model.njnt)
            if not self._q_min[j] <= self._seed[j] <= self._q_max[j]
        ]
        if outside:
            raise RobotError(f"ik_seed of {robot.name} is outside the limits of joints {outside}")
        self.couplings = _joint_couplings(model, robot)

        self._configuration = mink.Configuration(model)
        self._data = self._configuration.data
        self._sole_tasks = [
            mink.FrameTask(
                robot.sole_sites[side],
                "site",
                position_cost=1.0,
                orientation_cost=1.0,
                lm_damping=lm_damping,
            )
            for side in SIDES
        ]
        self._posture_task = mink.PostureTask(model, cost=posture_cost)
        self._posture_task.set_target(self._seed)
        self._tasks = [*self._sole_tasks, self._posture_task]
        self._limits = [mink.ConfigurationLimit(model)]
        self._constraints = (
            [mink.EqualityConstraintTask(model, cost=1.0, equalities=list(range(model.neq)))]
            if model.neq
            else None
        )

        # Preallocated buffers, and views into them and into MjData (whose arrays never move).
        nv = model.nv
        data = self._data
        self._qpos = data.qpos
        self._target_pos = np.zeros((2, 3))
        self._target_rot = np.zeros((2, 3, 3))
        self._target_quat = np.zeros((2, 4))
        self._error = np.zeros(12)
        self._jacobian = np.zeros((12, nv))
        self._hessian = np.zeros((nv, nv))
        self._identity = np.eye(nv)
        self._gradient = np.zeros(nv)
        self._step = np.zeros(nv)
        self._rot_err = np.zeros((3, 3))
        self._quat_err = np.zeros(4)
        self._soles = tuple(
            (
                self._error[6 * i : 6 * i + 3],
                self._error[6 * i + 3 : 6 * i + 6],
                data.site_xpos[site],
                data.site_xmat[site].reshape(3, 3),
                self._target_pos[i],
                self._target_rot[i],
            )
            for i, site in enumerate(self._site_ids)
        )
        self._row_weights = np.ones(12)
        self._weighted_error = np.zeros(12)
        self._init_reduced_coordinates()
        self._init_batch()
        self._set_support(None)
        self.reset()

    def _init_reduced_coordinates(self) -> None:
        """Buffers of the reduced Newton step: ``q = q_off + T z`` and the ranges of ``z``.

        Without couplings ``T`` is the identity (used when `solve` weighs a support sole).

        Raises:
            RobotError: the seed breaks a coupling, or a coupled pair has no common range.
        """
        model, robot = self.model, self.robot
        adr = {model.joint(j).name: int(model.jnt_qposadr[j]) for j in range(model.njnt)}
        dependent = {adr[c.dependent] for c in self.couplings}
        independent = [i for i in range(model.nv) if i not in dependent]
        column = {i: k for k, i in enumerate(independent)}
        nz = len(independent)
        self._independent = np.array(independent)
        self._expand = np.zeros((model.nv, nz))
        self._expand[independent, range(nz)] = 1.0
        self._q_offset = np.zeros(model.nv)
        self._z_min = self._q_min[self._independent].copy()
        self._z_max = self._q_max[self._independent].copy()
        for c in self.couplings:
            d, k = adr[c.dependent], column[adr[c.independent]]
            self._expand[d, k] = c.ratio
            self._q_offset[d] = c.offset
            seed = c.offset + c.ratio * self._seed[adr[c.independent]]
            if abs(seed - self._seed[d]) > COUPLING_TOLERANCE:
                raise RobotError(
                    f"ik_seed of {robot.name} breaks the joint equality {c.equality!r}: "
                    f"{c.dependent} = {self._seed[d]}, but {c.offset} + {c.ratio} * "
                    f"{c.independent} = {seed}"
                )
            if c.ratio == 0.0:
                continue
            lo, hi = sorted(
                ((self._q_min[d] - c.offset) / c.ratio, (self._q_max[d] - c.offset) / c.ratio)
            )
            self._z_min[k] = max(self._z_min[k], lo)
            self._z_max[k] = min(self._z_max[k], hi)
            if self._z_min[k] > self._z_max[k]:
                raise RobotError(
                    f"the coupled leg joints {c.independent!r} and {c.dependent!r} of "
                    f"{robot.name} have no common range"
                )
        self._metric = self._expand.T @ self._expand
        self._z = np.zeros(nz)
        self._z_step = np.zeros(nz)
        self._reduced_jacobian = np.zeros((12, nz))
        self._reduced_hessian = np.zeros((nz, nz))
        self._reduced_gradient = np.zeros(nz)
        self._sole_rotations = tuple(
            (slice(6 * i + 3, 6 * i + 6), sole[3], np.zeros((3, model.nv)))
            for i, sole in enumerate(self._soles)
        )

    def reset(self) -> None:
        """Re-seed the next solve with the bent-knee seed `robot.ik_seed` (instead of warm)."""
        self._configuration.update(self._seed)

    def solve(
        self,
        trunk_to_left_sole: np.ndarray,
        trunk_to_right_sole: np.ndarray,
        *,
        support: Side | None = None,
    ) -> IKResult:
        """Leg joint angles that put the sole sites at the given poses in the trunk frame.

        Starts from the previous solution (or the seed after `reset`). Never raises for an
        unreachable target: it returns its best effort with the error it leaves.

        Args:
            trunk_to_left_sole: (4, 4) homogeneous pose [m] of the left sole site in the trunk
                frame.
            trunk_to_right_sole: (4, 4) the same for the right sole site.
            support: the support sole, whose pose error then weighs `support_weight` times
                more; None weighs both soles equally. It only matters where the two targets
                are not both reachable (coupled joints, or out of reach).

        Returns:
            The joint angles and the remaining errors (unweighted), by forward kinematics.
        """
        self._target_pos[0] = trunk_to_left_sole[:3, 3]
        self._target_pos[1] = trunk_to_right_sole[:3, 3]
        self._target_rot[0] = trunk_to_left_sole[:3, :3]
        self._target_rot[1] = trunk_to_right_sole[:3, :3]
        if support != self._support:
            self._set_support(support)
        if self.method == "mink":
            for task, quat, rot, pos in zip(
                self._sole_tasks,
                self._target_quat,
                self._target_rot,
                self._target_pos,
                strict=True,
            ):
                mujoco.mju_mat2Quat(quat, rot.ravel())
                task.transform_target_to_world = mink.SE3(wxyz_xyz=np.concatenate((quat, pos)))
            step = self._mink_step
        elif self.couplings or support is not None:
            step = self._newton_step_reduced
        else:
            step = self._newton_step
        position_tol2 = self.position_tolerance**2
        rotation_tol2 = self.rotation_tolerance**2
        stalled = self.step_tolerance if self.couplings else -math.inf
        iterations = 0
        position_err2, rotation_err2 = self._squared_errors()
        while iterations < self.iterations and (
            position_err2 > position_tol2 or rotation_err2 > rotation_tol2
        ):
            moved = step()
            iterations += 1
            position_err2, rotation_err2 = self._squared_errors()
            if moved <= stalled:
                break
        return IKResult(
            q=self._qpos[self._qpos_adr],
            position_error=math.sqrt(position_err2),
            rotation_error=math.sqrt(rotation_err2),
            iterations=iterations,
        )

    def _set_support(self, support: Side | None) -> None:
        """Weigh the support sole's error rows by `support_weight` (both 1 for None).

        With couplings the yaw rows are weighted by `yaw_weight` as well: the rotation about the
        sole's own z axis (its normal), in both paths (mink's `FrameTask` error is in the sole
        frame; the Newton path rotates its rotation rows into it).
        """
        if support is not None and support not in SIDES:
            raise ParameterError(f"unknown support sole {support!r}; choose one of {list(SIDES)}")
        yaw = self.yaw_weight if self.couplings else 1.0
        weights = [self.support_weight if side == support else 1.0 for side in SIDES]
        for i, (task, weight) in enumerate(zip(self._sole_tasks, weights, strict=True)):
            self._row_weights[6 * i : 6 * i + 6] = weight
            self._row_weights[6 * i + 5] = weight * yaw
            task.set_position_cost(weight)
            task.set_orientation_cost([weight, weight, weight * yaw])
        self._support = support

    def sole_jacobian(self, q: np.ndarray) -> np.ndarray:
        """(12, n_left + n_right) Jacobian of both sole sites at leg joint angles `q`.

        This is the Jacobian the ``"newton"`` method steps with (before the couplings reduce
        it). Rows: left sole linear velocity [m/s], left angular velocity [rad/s], then the same
        for the right sole, all in the trunk frame (MuJoCo's world-aligned site Jacobian);
        columns: the joints in leg order, each moved alone. It does not touch the solver's warm
        start.

        Args:
            q: (n_left + n_right,) leg joint angles [rad], in leg order.
        """
        data = mujoco.MjData(self.model)
        data.qpos[self._qpos_adr] = q
        mujoco.mj_kinematics(self.model, data)
        jacobian = np.zeros((12, self.model.nv))
        _site_jacobians(self.model, data, self._site_ids, jacobian)
        return jacobian[:, self._dof_adr]

    def solve_batch(
        self, trunk_to_left_sole: np.ndarray, trunk_to_right_sole: np.ndarray
    ) -> BatchIKResult:
        """The sole targets of a whole run at once: per tick, what the Newton `solve` reaches.

        Every tick is solved to the same tolerances, iteration limit and objective as the
        ``"newton"`` method of `solve` (both soles weighted equally; with couplings in their
        reduced coordinates and with the same stall test), whatever `method` is, vectorised
        over the ticks. Initial guesses replace the warm start: every `BATCH_KEYFRAME_STRIDE`-th
        tick (and the last) starts from the seed, the others from the cubic interpolation of
        their neighbouring keyframes' solutions (clipped to the limits). So a tick's solution
        lies within the tolerances of the sequential one, not bit for bit on it. The sequential
        warm start is untouched.
        Never raises for unreachable targets: those ticks return their best effort and error.

        Args:
            trunk_to_left_sole: (T, 4, 4) homogeneous poses [m] of the left sole site in the
                trunk frame, one per tick.
            trunk_to_right_sole: (T, 4, 4) the same for the right sole site.

        Raises:
            ParameterError: the targets are not both of shape (T, 4, 4) with T >= 1.
        """
        targets = self._batch_targets(trunk_to_left_sole, trunk_to_right_sole)
        ticks = targets[0].shape[-1]
        q = np.empty((self._chain.size, 2, ticks))
        squared = np.zeros((2, ticks))
        iterations = np.zeros(ticks, dtype=int)
        keys = np.unique(np.r_[np.arange(0, ticks, BATCH_KEYFRAME_STRIDE), ticks - 1])
        q[..., keys] = self._chain_seed
        self._iterate_batch(q, targets, keys, squared, iterations)
        between = np.setdiff1d(np.arange(ticks), keys)
        q[..., between] = np.clip(interpolate(q, keys, between), self._chain_min, self._chain_max)
        self._iterate_batch(q, targets, between, squared, iterations)
        return BatchIKResult(
            q=self._leg_angles(q),
            position_error=np.sqrt(squared[0]),
            rotation_error=np.sqrt(squared[1]),
            iterations=iterations,
        )

    def sole_poses_batch(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(T, 4, 4) poses of the left and the right sole site in the trunk frame at angles `q`.

        The numpy forward kinematics `solve_batch` iterates on (MuJoCo's to round-off), public
        so that it can be checked and reused; it does not touch the solver's warm start.

        Args:
            q: (T, n_left + n_right) leg joint angles [rad], in leg order.
        """
        pos, rot, *_ = chain_forward(self._chain, self._chain_angles(q))
        poses = np.zeros((pos.shape[-1], 2, 4, 4))
        poses[..., :3, :3] = np.moveaxis(rot, (0, 1), (-2, -1)).swapaxes(0, 1)
        poses[..., :3, 3] = np.moveaxis(pos, 0, -1).swapaxes(0, 1)
        poses[..., 3, 3] = 1.0
        return poses[:, 0], poses[:, 1]

    def _init_batch(self) -> None:
        """Constants of `solve_batch`: the legs' `LegChain` and the step's terms on it.

        The batch works on chain angles (n, 2, T): per leg its joints from the trunk down,
        padding included (seed 0, no limits). Flattened leg by leg, (2 n,) also indexes the
        rows of the reduced-coordinate map ``T``.
        """
        trunk = self.model.body(self.robot.trunk_body).id
        chain = leg_chain(self.model, trunk, self._site_ids)
        address = chain.address.ravel()
        real = address >= 0
        position = {int(a): i for i, a in enumerate(address) if a >= 0}

        def gather(values: np.ndarray, padding: float) -> np.ndarray:
            out = np.full((address.size, *values.shape[1:]), padding)
            out[real] = values[address[real]]
            return out

        def per_joint(values: np.ndarray, padding: float) -> np.ndarray:
            return gather(values, padding).reshape(2, -1).T[..., None]

        self._chain = chain
        self._chain_seed = per_joint(self._seed, 0.0)
        self._chain_min = per_joint(self._q_min, -np.inf)
        self._chain_max = per_joint(self._q_max, np.inf)
        self._leg_from_chain = np.array([position[int(a)] for a in self._qpos_adr])
        self._chain_expand = gather(self._expand, 0.0)
        self._chain_offset = gather(self._q_offset, 0.0)
        self._chain_independent = np.array([position[int(i)] for i in self._independent])
        self._batch_weights = np.ones((6, 1, 1))
        self._batch_weights[5] = self.yaw_weight if self.couplings else 1.0

    def _chain_angles(self, q: np.ndarray) -> np.ndarray:
        """(n, 2, T) chain angles of (T, n_left + n_right) leg angles (padding at its seed 0)."""
        q = np.asarray(q, dtype=float)
        if q.ndim != 2 or q.shape[1] != len(self._leg_from_chain):
            raise ParameterError(
                f"leg angles must be of shape (T, {len(self._leg_from_chain)}), got {q.shape}"
            )
        flat = np.zeros((len(q), self._chain_seed.size))
        flat[:, self._leg_from_chain] = q
        return flat.reshape(len(q), 2, -1).T

    def _leg_angles(self, q: np.ndarray) -> np.ndarray:
        """(T, n_left + n_right) leg angles of (n, 2, T) chain angles."""
        return q.T.reshape(q.shape[-1], -1)[:, self._leg_from_chain]

    @staticmethod
    def _batch_targets(left: np.ndarray, right: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(3, 2, T) target positions and (3, 3, 2, T) rotations of two (T, 4, 4) arrays."""
        left, right = np.asarray(left, dtype=float), np.asarray(right, dtype=float)
        if left.ndim != 3 or left.shape[1:] != (4, 4) or right.shape != left.shape or not left.size:
            raise ParameterError(
                "solve_batch needs two (T, 4, 4) target arrays with T >= 1, got shapes "
                f"{left.shape} and {right.shape}"
            )
        poses = np.stack((left, right)).transpose(2, 3, 0, 1)
        return np.ascontiguousarray(poses[:3, 3]), np.ascontiguousarray(poses[:3, :3])

    def _iterate_batch(
        self,
        q: np.ndarray,
        targets: tuple[np.ndarray, np.ndarray],
        ticks: np.ndarray,
        squared: np.ndarray,
        iterations: np.ndarray,
    ) -> None:
        """Newton steps on the ticks `ticks` of `q` (in place), each until `solve` would stop.

        A tick stops once within both tolerances, after `iterations` steps, or (with
        couplings) once a step moved no joint by more than `step_tolerance`; only the open ticks
        are stepped. Writes the ticks' squared errors into `squared` (2, T) and their step
        counts into `iterations` (T,).
        """
        step = self._batch_step_reduced if self.couplings else self._batch_step
        stalled = self.step_tolerance if self.couplings else -math.inf
        tolerance = np.array([[self.position_tolerance], [self.rotation_tolerance]]) ** 2
        active = ticks
        # np.take and compress keep the tick axis contiguous (fancy indexing would not).
        target_pos, target_rot = (np.take(target, active, axis=-1) for target in targets)
        angles = np.take(q, active, axis=-1)
        kinematics = chain_forward(self._chain, angles)
        error, errors = pose_errors(kinematics, target_pos, target_rot)
        moved = np.full(len(active), np.inf)
        for iteration in range(self.iterations + 1):
            squared[:, active] = errors
            still = (errors > tolerance).any(axis=0) & (moved > stalled)
            if iteration == self.iterations or not still.any():
                return
            if not still.all():
                active, angles, target_pos, target_rot, error = (
                    a.compress(still, axis=-1)
                    for a in (active, angles, target_pos, target_rot, error)
                )
                kinematics = tuple(a.compress(still, axis=-1) for a in kinematics)
            angles, moved = step(angles, kinematics, error)
            q[..., active] = angles
            iterations[active] += 1
            kinematics = chain_forward(self._chain, angles)
            error, errors = pose_errors(kinematics, target_pos, target_rot)

    def _batch_step(
        self, q: np.ndarray, kinematics: tuple[np.ndarray, ...], error: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """`_newton_step` on a batch of chain angles (n, 2, m), with `error` (6, 2, m).

        Without couplings ``JᵀJ`` is block-diagonal (a sole moves only with its own leg's
        joints), so each leg's n x n block is solved on its own; the damping ``μ`` is that of
        the whole step, from both soles' error.

        Returns:
            The clipped new angles and, as the step size is not measured, inf per tick.
        """
        jacobian = chain_jacobian(self._chain, kinematics)
        posture = self.posture_cost**2
        damping = posture + self.damping + self.lm_damping * np.einsum("rlm,rlm->m", error, error)
        hessian = np.einsum("rilm,rklm->iklm", jacobian, jacobian)
        diagonal = np.arange(self._chain.size)
        hessian[diagonal, diagonal] += damping
        gradient = np.einsum("rilm,rlm->ilm", jacobian, error) + posture * (self._chain_seed - q)
        step = cholesky_solve(hessian, gradient)
        return np.clip(q + step, self._chain_min, self._chain_max), np.full(q.shape[-1], np.inf)

    def _batch_step_reduced(
        self, q: np.ndarray, kinematics: tuple[np.ndarray, ...], error: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """`_newton_step_reduced` on a batch, both soles weighted equally (no support sole).

        Returns:
            The new chain angles (n, 2, m) and each tick's largest step before clipping.
        """
        rot = kinematics[1]
        size, ticks = self._chain.size, q.shape[-1]
        jacobian = chain_jacobian(self._chain, kinematics)
        # Rotation rows in the sole frame (as mink's FrameTask), where z is the sole normal.
        sole_jacobian = np.einsum("jilm,jklm->iklm", rot, jacobian[3:])
        sole_error = np.einsum("jilm,jlm->ilm", rot, error[3:])
        jacobian = np.concatenate((jacobian[:3], sole_jacobian)) * self._batch_weights[:, None]
        error = np.concatenate((error[:3], sole_error)) * self._batch_weights
        # (m, 12, 2 n): each sole's rows see only its own leg's columns.
        full = np.zeros((ticks, 2, 6, 2, size))
        full[:, 0, :, 0] = jacobian[..., 0, :].transpose(2, 0, 1)
        full[:, 1, :, 1] = jacobian[..., 1, :].transpose(2, 0, 1)
        reduced = full.reshape(ticks, 12, 2 * size) @ self._chain_expand
        error = error.transpose(2, 1, 0).reshape(ticks, 12)
        posture = self.posture_cost**2
        damping = posture + self.damping + self.lm_damping * np.einsum("ms,ms->m", error, error)
        hessian = np.swapaxes(reduced, -1, -2) @ reduced
        hessian += damping[:, None, None] * self._metric
        gradient = (error[:, None] @ reduced)[:, 0]
        gradient += posture * (self._leg_major(self._chain_seed - q) @ self._chain_expand)
        step = np.linalg.solve(hessian, gradient[..., None])[..., 0]
        z = self._leg_major(q)[:, self._chain_independent] + step
        z = np.clip(z, self._z_min, self._z_max)
        flat = self._chain_offset + z @ self._chain_expand.T
        return flat.reshape(ticks, 2, size).T, np.abs(step).max(axis=-1)

    @staticmethod
    def _leg_major(q: np.ndarray) -> np.ndarray:
        """(m, 2 n) of chain angles (n, 2, m): left leg's chain joints, then the right's."""
        return q.T.reshape(q.shape[-1], -1)

    def _squared_errors(self) -> tuple[float, float]:
        """Fill `self._error`; return the largest squared position [m²] and rotation [rad²] error.

        The error of each sole is (target position - position, rotation vector of
        target · current⁻¹), both in the trunk frame. It needs the forward kinematics of the
        current joint angles in `self._data` (mink's `Configuration.update` or `mj_kinematics`).
        """
        rot_err, quat_err = self._rot_err, self._quat_err
        for pos_error, rot_error, site_pos, site_rot, target_pos, target_rot in self._soles:
            mujoco.mju_sub(pos_error, target_pos, site_pos)
            mujoco.mju_mulMatMatT(rot_err, target_rot, site_rot)
            mujoco.mju_mat2Quat(quat_err, rot_err.ravel())
            mujoco.mju_quat2Vel(rot_error, quat_err, 1.0)
        error = self._error
        return (
            max(mujoco.mju_dot(error[0:3], error[0:3]), mujoco.mju_dot(error[6:9], error[6:9])),
            max(mujoco.mju_dot(error[3:6], error[3:6]), mujoco.mju_dot(error[9:12], error[9:12])),
        )

    def _mink_step(self) -> float:
        """One mink QP step from the current joint angles, with forward kinematics after it.

        Returns:
            The largest joint displacement of the step [rad] (or [m]).
        """
        velocity = mink.solve_ik(
            self._configuration,
            self._tasks,
            IK_DT,
            QP_SOLVER,
            damping=self.damping,
            limits=self._limits,
            constraints=self._constraints,
        )
        self._configuration.integrate_inplace(velocity, IK_DT)
        return float(np.abs(velocity).max()) * IK_DT

    def _newton_step(self) -> float:
        """One damped least-squares step on `self._error`, clipped to the joint limits, then FK.

        ``dq = (JᵀJ + μ I)⁻¹ (Jᵀe + c² (q* - q))`` with ``c = posture_cost``,
        ``μ = c² + damping + lm_damping·|e|²``, ``J`` the (12, nv) sole Jacobian and ``e`` the
        (12,) sole error of `_squared_errors`: the step of a robot without couplings, soles
        weighted equally (`_newton_step_reduced` otherwise).

        Returns:
            math.inf: the step size is not measured here (no stall test without couplings).
        """
        model, data = self.model, self._data
        jacobian, error, hessian, gradient = (
            self._jacobian,
            self._error,
            self._hessian,
            self._gradient,
        )
        qpos, step = self._qpos, self._step
        _site_jacobians(model, data, self._site_ids, jacobian)
        posture = self.posture_cost**2
        mujoco.mju_mulMatTMat(hessian, jacobian, jacobian)
        mujoco.mju_addToScl(
            hessian.ravel(),
            self._identity.ravel(),
            posture + self.damping + self.lm_damping * mujoco.mju_dot(error, error),
        )
        mujoco.mju_mulMatTVec(gradient, jacobian, error)
        mujoco.mju_sub(step, self._seed, qpos)
        mujoco.mju_addToScl(gradient, step, posture)
        mujoco.mju_cholFactor(hessian, 0.0)
        mujoco.mju_cholSolve(step, hessian, gradient)
        mujoco.mju_addTo(qpos, step)
        np.minimum(qpos, self._q_max, out=qpos)
        np.maximum(qpos, self._q_min, out=qpos)
        mujoco.mj_kinematics(model, data)
        return math.inf

    def _newton_step_reduced(self) -> float:
        """The Newton step in the independent joints ``z`` (``q = q_off + T z``), sole-weighted.

        With ``W`` the (12,) sole row weights, ``J`` and ``e`` with their rotation rows in the
        sole frame (``R_soleᵀ``; the yaw weight is about the sole's normal), ``Jz = W J T`` and
        ``M = TᵀT``::

            dz = (Jzᵀ Jz + μ M)⁻¹ (Jzᵀ W e + c² Tᵀ (q* - q)),  μ = c² + damping + lm·|W e|²

        the full-coordinate step restricted to the couplings; then ``z`` is clipped to its
        range (the intersection of the coupled joints' ranges) and ``q = q_off + T z``.

        Returns:
            The largest joint displacement of the step, before clipping [rad] (or [m]).
        """
        model, data = self.model, self._data
        jacobian, error = self._jacobian, self._weighted_error
        reduced_jacobian, hessian, gradient = (
            self._reduced_jacobian,
            self._reduced_hessian,
            self._reduced_gradient,
        )
        qpos, step, z, z_step = self._qpos, self._step, self._z, self._z_step
        _site_jacobians(model, data, self._site_ids, jacobian)
        error[:] = self._error
        for rows, site_rot, rot_jacobian in self._sole_rotations:
            # Rotation rows in the sole frame (as mink's FrameTask), where z is the sole normal.
            mujoco.mju_mulMatTMat(rot_jacobian, site_rot, jacobian[rows])
            jacobian[rows] = rot_jacobian
            mujoco.mju_mulMatTVec(error[rows], site_rot, self._error[rows])
        np.multiply(jacobian, self._row_weights[:, None], out=jacobian)
        np.multiply(error, self._row_weights, out=error)
        mujoco.mju_mulMatMat(reduced_jacobian, jacobian, self._expand)
        posture = self.posture_cost**2
        mujoco.mju_mulMatTMat(hessian, reduced_jacobian, reduced_jacobian)
        mujoco.mju_addToScl(
            hessian.ravel(),
            self._metric.ravel(),
            posture + self.damping + self.lm_damping * mujoco.mju_dot(error, error),
        )
        mujoco.mju_mulMatTVec(gradient, reduced_jacobian, error)
        mujoco.mju_sub(step, self._seed, qpos)
        mujoco.mju_mulMatTVec(z_step, self._expand, step)
        mujoco.mju_addToScl(gradient, z_step, posture)
        mujoco.mju_cholFactor(hessian, 0.0)
        mujoco.mju_cholSolve(z_step, hessian, gradient)
        np.take(qpos, self._independent, out=z)
        mujoco.mju_addTo(z, z_step)
        np.minimum(z, self._z_max, out=z)
        np.maximum(z, self._z_min, out=z)
        mujoco.mju_mulMatVec(qpos, self._expand, z)
        mujoco.mju_addTo(qpos, self._q_offset)
        mujoco.mj_kinematics(model, data)
        return float(np.abs(z_step).max())


def _site_jacobians(
    model: mujoco.MjModel, data: mujoco.MjData, site_ids: tuple[int, ...], out: np.ndarray
) -> None:
    """Write the world-aligned Jacobians [linear; angular] of the sites into `out` (6·n, nv).

    Needs `mj_kinematics` of the current joint angles; it runs `mj_comPos` itself.
    """
    mujoco.mj_comPos(model, data)
    for i, site in enumerate(site_ids):
        mujoco.mj_jacSite(model, data, out[6 * i : 6 * i + 3], out[6 * i + 3 : 6 * i + 6], site)
