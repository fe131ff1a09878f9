"""The solver choice, tolerances and costs of `LegIK`, validated once (`IKSettings`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from qwalk.errors import ParameterError

__all__ = ["METHODS", "IKMethod", "IKSettings"]

IKMethod = Literal["mink", "newton"]
METHODS: tuple[str, ...] = ("mink", "newton")


@dataclass(frozen=True, kw_only=True)
class IKSettings:
    """The keyword arguments of `LegIK` (see there for their meaning, units and defaults), checked.

    Raises:
        ParameterError: an unknown method, a non-positive iteration count or tolerance, a
            negative damping or posture cost, a support weight below 1 or a yaw weight outside
            (0, 1].
    """

    method: IKMethod
    iterations: int
    position_tolerance: float
    rotation_tolerance: float
    damping: float
    lm_damping: float
    posture_cost: float
    support_weight: float
    yaw_weight: float
    step_tolerance: float

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ParameterError(
                f"unknown IK method {self.method!r}; choose one of {list(METHODS)}"
            )
        if self.iterations < 1:
            raise ParameterError(f"iterations must be at least 1, got {self.iterations}")
        if (
            self.position_tolerance <= 0.0
            or self.rotation_tolerance <= 0.0
            or self.step_tolerance <= 0.0
        ):
            raise ParameterError("IK tolerances must be positive")
        if self.damping < 0.0 or self.lm_damping < 0.0 or self.posture_cost < 0.0:
            raise ParameterError("IK damping, lm_damping and posture_cost must be >= 0")
        if not self.support_weight >= 1.0:
            raise ParameterError(f"support_weight must be at least 1, got {self.support_weight}")
        if not 0.0 < self.yaw_weight <= 1.0:
            raise ParameterError(f"yaw_weight must be in (0, 1], got {self.yaw_weight}")
