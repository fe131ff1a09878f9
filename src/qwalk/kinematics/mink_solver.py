"""The mink solver of `LegIK`: one `mink.solve_ik` QP (daqp) per iteration.

Each iteration has a `FrameTask` per sole, a low-cost `PostureTask` towards the bent-knee seed
and a `ConfigurationLimit`; the joint couplings are passed to the QP as a hard constraint
(`mink.EqualityConstraintTask` in ``constraints``).
"""

from __future__ import annotations

import mink
import mujoco
import numpy as np

from qwalk.kinematics.fixed_base import FixedBaseLegs
from qwalk.kinematics.settings import IKSettings

__all__ = ["IK_DT", "QP_SOLVER", "MinkSolver"]

QP_SOLVER = "daqp"
"""The QP solver mink uses (the only one installed with qwalk)."""
IK_DT = 1.0
"""[s] Integration step of mink's differential IK; with task gain 1 a QP is a full Newton step."""


class MinkSolver:
    """mink QP steps of the sequential `LegIK.solve`.

    Args:
        legs: the fixed-base leg model (seed, sole sites, joint equalities).
        settings: the costs of the objective (`posture_cost`, `damping`, `lm_damping`).

    Attributes:
        configuration: mink's configuration of the fixed-base model; its data is the one both
            sequential solvers step (the Newton steps move its ``qpos`` directly).
    """

    def __init__(self, legs: FixedBaseLegs, settings: IKSettings) -> None:
        model = legs.model
        self._damping = settings.damping
        self.configuration = mink.Configuration(model)
        self._sole_tasks = [
            mink.FrameTask(
                model.site(site).name,
                "site",
                position_cost=1.0,
                orientation_cost=1.0,
                lm_damping=settings.lm_damping,
            )
            for site in legs.site_ids
        ]
        self._posture_task = mink.PostureTask(model, cost=settings.posture_cost)
        self._posture_task.set_target(legs.seed)
        self._tasks = [*self._sole_tasks, self._posture_task]
        self._limits = [mink.ConfigurationLimit(model)]
        self._constraints = (
            [mink.EqualityConstraintTask(model, cost=1.0, equalities=list(range(model.neq)))]
            if model.neq
            else None
        )
        self._target_quat = np.zeros((2, 4))

    def set_targets(self, target_pos: np.ndarray, target_rot: np.ndarray) -> None:
        """Aim the sole tasks at (2, 3) positions [m] and (2, 3, 3) rotations (trunk frame)."""
        for task, quat, rot, pos in zip(
            self._sole_tasks,
            self._target_quat,
            target_rot,
            target_pos,
            strict=True,
        ):
            mujoco.mju_mat2Quat(quat, rot.ravel())
            task.transform_target_to_world = mink.SE3(wxyz_xyz=np.concatenate((quat, pos)))

    def weigh_soles(self, weights: list[float], yaw: float) -> None:
        """Weigh each sole's (left, right) task by `weights`, its yaw (about z) by ``· yaw``.

        mink's `FrameTask` error is in the sole frame, whose z axis is the sole's normal.
        """
        for task, weight in zip(self._sole_tasks, weights, strict=True):
            task.set_position_cost(weight)
            task.set_orientation_cost([weight, weight, weight * yaw])

    def step(self) -> float:
        """One mink QP step from the current joint angles, with forward kinematics after it.

        Returns:
            The largest joint displacement of the step [rad] (or [m]).
        """
        velocity = mink.solve_ik(
            self.configuration,
            self._tasks,
            IK_DT,
            QP_SOLVER,
            damping=self._damping,
            limits=self._limits,
            constraints=self._constraints,
        )
        self.configuration.integrate_inplace(velocity, IK_DT)
        return float(np.abs(velocity).max()) * IK_DT
