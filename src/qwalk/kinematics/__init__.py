"""Leg kinematics: the batched numpy leg chains and the leg IK (``LegIK``) with its solvers.

It reads a robot through the small :class:`~qwalk.kinematics.legs.LegModel` protocol and imports
nothing from ``qwalk.robots``: robot loading calls into kinematics, never the reverse.
"""

from qwalk.kinematics.couplings import JointCoupling
from qwalk.kinematics.ik import LegIK
from qwalk.kinematics.legs import LegModel, Side
from qwalk.kinematics.results import BatchIKResult, IKResult
from qwalk.kinematics.settings import IKMethod
from qwalk.kinematics.standing import standing_leg_angles

__all__ = [
    "BatchIKResult",
    "IKMethod",
    "IKResult",
    "JointCoupling",
    "LegIK",
    "LegModel",
    "Side",
    "standing_leg_angles",
]
