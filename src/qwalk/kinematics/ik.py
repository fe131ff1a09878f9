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
core lives in `qwalk.kinematics.chain`; `qwalk.kinematics.batch` drives it. It never touches the
sequential solver's warm start. What makes it cheap is the initial guess: every
`BATCH_KEYFRAME_STRIDE`-th tick is solved from the seed, the ticks between start from the
interpolation of their solved neighbours, and only the ticks not yet within tolerance iterate.

Modules. `LegIK` is the facade; its parts live beside it: `qwalk.kinematics.fixed_base` (the
model), `qwalk.kinematics.couplings` and `qwalk.kinematics.reduced` (the joint couplings and
their coordinates), `qwalk.kinematics.mink_solver`, `qwalk.kinematics.newton` and
`qwalk.kinematics.batch` (the solvers), `qwalk.kinematics.soles` (the sole errors both
sequential solvers share) and `qwalk.kinematics.results`. It reads the robot through the
`qwalk.kinematics.legs.LegModel` protocol.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from qwalk.errors import ParameterError
from qwalk.geometry import SIDES, Frame
from qwalk.kinematics.batch import BatchSolver
from qwalk.kinematics.couplings import JointCoupling
from qwalk.kinematics.fixed_base import FixedBaseLegs, fixed_base_legs
from qwalk.kinematics.legs import LegModel, Side
from qwalk.kinematics.mink_solver import MinkSolver
from qwalk.kinematics.newton import NewtonSolver
from qwalk.kinematics.reduced import reduced_coordinates
from qwalk.kinematics.results import BatchIKResult, IKResult
from qwalk.kinematics.settings import IKMethod, IKSettings
from qwalk.kinematics.soles import SoleErrors, site_jacobians

__all__ = ["LegIK"]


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
        robot: the robot, or any `LegModel` (only `make_spec`, `trunk_body`, `sole_sites`,
            `leg_joints`, `ik_seed` and `name` are used).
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
        robot: the robot.
        method, iterations, position_tolerance, rotation_tolerance, damping, lm_damping,
            posture_cost, support_weight, yaw_weight, step_tolerance: the arguments above, for
            reading (the solvers were built with them).
        legs: the fixed-base leg model and its constants (seed, limits, addresses).
        model: its MuJoCo model (world frame = trunk frame, only the leg joints).
        couplings: the robot's `JointCoupling` s (empty for most robots).

    Raises:
        ParameterError: an unknown method, a non-positive iteration count or tolerance, or a
            support weight below 1.
        RobotError: the robot's legs cannot be made into a fixed-base model, its joint
            equalities are not supported, or `ik_seed` breaks them (see messages).
    """

    def __init__(
        self,
        robot: LegModel,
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
        settings = IKSettings(
            method=method,
            iterations=iterations,
            position_tolerance=position_tolerance,
            rotation_tolerance=rotation_tolerance,
            damping=damping,
            lm_damping=lm_damping,
            posture_cost=posture_cost,
            support_weight=support_weight,
            yaw_weight=yaw_weight,
            step_tolerance=step_tolerance,
        )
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

        self.legs: FixedBaseLegs = fixed_base_legs(robot)
        self.model = self.legs.model
        self.couplings: tuple[JointCoupling, ...] = self.legs.couplings
        reduced = reduced_coordinates(self.legs)
        self._mink = MinkSolver(self.legs, settings)
        data = self._mink.configuration.data
        self._qpos = data.qpos
        self._errors = SoleErrors(data, self.legs.site_ids)
        self._newton = NewtonSolver(self.legs, reduced, self._errors, data, settings)
        self._batch = BatchSolver(self.legs, reduced, robot.trunk_body, settings)
        self._set_support(None)
        self.reset()

    def reset(self) -> None:
        """Re-seed the next solve with the bent-knee seed `robot.ik_seed` (instead of warm)."""
        self._mink.configuration.update(self.legs.seed)

    def solve(
        self,
        trunk_to_left_sole: np.ndarray | Frame,
        trunk_to_right_sole: np.ndarray | Frame,
        *,
        support: Side | None = None,
    ) -> IKResult:
        """Leg joint angles that put the sole sites at the given poses in the trunk frame.

        Starts from the previous solution (or the seed after `reset`). Never raises for an
        unreachable target: it returns its best effort with the error it leaves.

        Args:
            trunk_to_left_sole: (4, 4) homogeneous pose [m] of the left sole site in the trunk
                frame, or its `~qwalk.geometry.Frame` (the closed loop's floats).
            trunk_to_right_sole: (4, 4) the same for the right sole site.
            support: the support sole, whose pose error then weighs `support_weight` times
                more; None weighs both soles equally. It only matters where the two targets
                are not both reachable (coupled joints, or out of reach).

        Returns:
            The joint angles and the remaining errors (unweighted), by forward kinematics.
        """
        self._errors.set_targets(trunk_to_left_sole, trunk_to_right_sole)
        if support != self._support:
            self._set_support(support)
        if self.method == "mink":
            self._mink.set_targets(self._errors.target_pos, self._errors.target_rot)
            step = self._mink.step
        elif self.couplings or support is not None:
            step = self._newton.step_reduced
        else:
            step = self._newton.step
        position_tol2 = self.position_tolerance**2
        rotation_tol2 = self.rotation_tolerance**2
        stalled = self.step_tolerance if self.couplings else -math.inf
        iterations = 0
        position_err2, rotation_err2 = self._errors.squared_errors()
        while iterations < self.iterations and (
            position_err2 > position_tol2 or rotation_err2 > rotation_tol2
        ):
            moved = step()
            iterations += 1
            position_err2, rotation_err2 = self._errors.squared_errors()
            if moved <= stalled:
                break
        return IKResult(
            q=self._qpos[self.legs.qpos_adr],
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
        self._newton.weigh_soles(weights, yaw)
        self._mink.weigh_soles(weights, yaw)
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
        data.qpos[self.legs.qpos_adr] = q
        mujoco.mj_kinematics(self.model, data)
        jacobian = np.zeros((12, self.model.nv))
        site_jacobians(self.model, data, self.legs.site_ids, jacobian)
        return jacobian[:, self.legs.dof_adr]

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
        return self._batch.solve(trunk_to_left_sole, trunk_to_right_sole)

    def sole_poses_batch(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(T, 4, 4) poses of the left and the right sole site in the trunk frame at angles `q`.

        The numpy forward kinematics `solve_batch` iterates on (MuJoCo's to round-off), public
        so that it can be checked and reused; it does not touch the solver's warm start.

        Args:
            q: (T, n_left + n_right) leg joint angles [rad], in leg order.
        """
        return self._batch.sole_poses(q)
