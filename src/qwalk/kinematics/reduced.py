"""Reduced coordinates of coupled leg joints: ``q = q_off + T z`` over the independent joints.

The Newton path solves in the independent joints ``z``: its Jacobian is ``J T`` (the dependent
joint's column added, times ``a_1``, to the independent joint's column), its posture and damping
terms are those of the full problem restricted to ``q = q_off + T z`` (metric ``TᵀT``), and the
independent joint is clipped to the intersection of both joints' ranges. Without couplings ``T``
is the identity (used when `LegIK.solve` weighs a support sole).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from qwalk.errors import RobotError
from qwalk.kinematics.fixed_base import FixedBaseLegs

__all__ = ["ReducedCoordinates", "reduced_coordinates"]

COUPLING_TOLERANCE = 1e-9
"""[rad] or [m]: how closely the `ik_seed` must satisfy the joint couplings."""


@dataclass(frozen=True, kw_only=True)
class ReducedCoordinates:
    """The map ``q = q_off + T z`` of the fixed-base model's joints and the ranges of ``z``.

    Attributes:
        independent: (nz,) qpos (= dof) address of each independent joint, in model order.
        expand: (nv, nz) ``T``: 1 for an independent joint, the coupling ratio for a dependent
            one.
        offset: (nv,) ``q_off`` [rad] (or [m]): the couplings' offsets, 0 elsewhere.
        z_min, z_max: (nz,) range of ``z``: an independent joint's limits, intersected with those
            of the joints that follow it.
        metric: (nz, nz) ``TᵀT``.
    """

    independent: np.ndarray
    expand: np.ndarray
    offset: np.ndarray
    z_min: np.ndarray
    z_max: np.ndarray
    metric: np.ndarray


def reduced_coordinates(legs: FixedBaseLegs) -> ReducedCoordinates:
    """The reduced coordinates of the couplings of `legs`, checked against its seed and limits.

    Raises:
        RobotError: the seed breaks a coupling, or a coupled pair has no common range.
    """
    model = legs.model
    adr = {model.joint(j).name: int(model.jnt_qposadr[j]) for j in range(model.njnt)}
    dependent = {adr[c.dependent] for c in legs.couplings}
    independent = np.array([i for i in range(model.nv) if i not in dependent])
    column = {int(i): k for k, i in enumerate(independent)}
    nz = len(independent)
    expand = np.zeros((model.nv, nz))
    expand[independent, range(nz)] = 1.0
    offset = np.zeros(model.nv)
    z_min = legs.q_min[independent].copy()
    z_max = legs.q_max[independent].copy()
    for c in legs.couplings:
        d, k = adr[c.dependent], column[adr[c.independent]]
        expand[d, k] = c.ratio
        offset[d] = c.offset
        seed = c.offset + c.ratio * legs.seed[adr[c.independent]]
        if abs(seed - legs.seed[d]) > COUPLING_TOLERANCE:
            raise RobotError(
                f"ik_seed of {legs.name} breaks the joint equality {c.equality!r}: "
                f"{c.dependent} = {legs.seed[d]}, but {c.offset} + {c.ratio} * "
                f"{c.independent} = {seed}"
            )
        if c.ratio == 0.0:
            continue
        lo, hi = sorted(
            ((legs.q_min[d] - c.offset) / c.ratio, (legs.q_max[d] - c.offset) / c.ratio)
        )
        z_min[k] = max(z_min[k], lo)
        z_max[k] = min(z_max[k], hi)
        if z_min[k] > z_max[k]:
            raise RobotError(
                f"the coupled leg joints {c.independent!r} and {c.dependent!r} of "
                f"{legs.name} have no common range"
            )
    return ReducedCoordinates(
        independent=independent,
        expand=expand,
        offset=offset,
        z_min=z_min,
        z_max=z_max,
        metric=expand.T @ expand,
    )
