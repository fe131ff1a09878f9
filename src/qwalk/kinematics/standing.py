"""The standing pose: the walk engine's idle pose of a parameter set, solved by the leg IK.

One definition for the env's starting pose and for the derivation of a robot's defaults.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from qwalk.gait import WalkEngine, WalkParams

if TYPE_CHECKING:
    from qwalk.kinematics.ik import LegIK


def standing_leg_angles(
    ik: LegIK, params: WalkParams, *, control_dt: float, max_solves: int = 1
) -> np.ndarray:
    """Leg joint angles [rad] of the idle pose of ``params``, in ``LegIK`` order (left, right).

    The IK starts from its seed (it is reset) and is solved again, from its last answer, until it
    meets its tolerances or ``max_solves`` solves are spent: one solve is enough to derive a robot's
    defaults, the env's starting pose wants the converged answer.
    """
    idle = WalkEngine(params).update(control_dt, (0.0, 0.0, 0.0), stop=True)
    left_sole, right_sole = idle.trunk_to_soles()
    ik.reset()
    for _ in range(max_solves):
        result = ik.solve(left_sole, right_sole)
        if result.position_error <= ik.position_tolerance and (
            result.rotation_error <= ik.rotation_tolerance
        ):
            break
    return result.q
