"""The one fall rule: the trunk tilts too far, or sinks too low.

The env (``QuinticWalkEnv.has_fallen``) and the trial protocol judge falls by this rule, each with
its own reference height: the env the robot's ``standing_trunk_height``, the protocol the
``trunk_height`` of the walk parameters under test.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from qwalk.errors import QwalkError
from qwalk.geometry import tilts

__all__ = ["FALL_HEIGHT_RATIO", "FALL_TILT", "FallRule"]

FALL_TILT = math.radians(45.0)
"""|roll| or |pitch| of the trunk above this is a fall [rad]."""
FALL_HEIGHT_RATIO = 0.5
"""The trunk origin below this fraction of the reference height is a fall."""
TILTED = "fell: trunk tilted beyond the fall angle"
"""Reason of a fall by tilt."""


@dataclass(frozen=True, kw_only=True)
class FallRule:
    """A fall: trunk tilt above ``tilt_limit``, or trunk height below ``height_ratio`` × reference.

    Attributes:
        reference_height: Height of the trunk origin above the floor the ratio applies to [m].
        tilt_limit: Largest |roll| or |pitch| (ZYX Euler angles) of the trunk that is no fall [rad].
        height_ratio: Share of ``reference_height`` below which the trunk has fallen [-].
    """

    reference_height: float
    tilt_limit: float = FALL_TILT
    height_ratio: float = FALL_HEIGHT_RATIO

    def __post_init__(self) -> None:
        if self.reference_height <= 0 or self.tilt_limit <= 0 or self.height_ratio <= 0:
            raise QwalkError(
                "a fall rule needs a positive reference height, tilt limit and height ratio, got "
                f"{self.reference_height}, {self.tilt_limit}, {self.height_ratio}"
            )

    @property
    def low_reason(self) -> str:
        """Reason of a fall by height."""
        share = "half" if self.height_ratio == 0.5 else f"{self.height_ratio:g} of"
        return f"fell: trunk below {share} the trunk height"

    def checks(
        self, quats_wxyz: np.ndarray, heights: np.ndarray
    ) -> tuple[tuple[np.ndarray, str], tuple[np.ndarray, str]]:
        """((n,) tilted mask, its reason), ((n,) too-low mask, its reason), in that order.

        Args:
            quats_wxyz: (n, 4) trunk orientations in the world (w, x, y, z).
            heights: (n,) heights of the trunk origin above z = 0 [m].
        """
        low = heights < self.height_ratio * self.reference_height
        return (tilts(quats_wxyz) > self.tilt_limit, TILTED), (low, self.low_reason)

    def fallen(self, quats_wxyz: np.ndarray, heights: np.ndarray) -> np.ndarray:
        """(n,) whether each state is a fall (arguments as :meth:`checks`; NaN is no fall)."""
        (tilted, _), (low, _) = self.checks(quats_wxyz, heights)
        return tilted | low

    def fallen_one(self, quat_wxyz: tuple[float, float, float, float], height: float) -> bool:
        """:meth:`fallen` of one state, in scalar arithmetic (the env judges every step: numpy
        on one quaternion costs several times more); NaN is no fall here too.

        Args:
            quat_wxyz: the trunk orientation in the world (w, x, y, z).
            height: the height of the trunk origin above z = 0 [m].
        """
        w, x, y, z = quat_wxyz
        roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
        # max(s, -1) and min(·, 1) in this order keep a NaN, as np.clip does.
        pitch = math.asin(min(max(2.0 * (w * y - z * x), -1.0), 1.0))
        if math.isnan(roll) or math.isnan(pitch):
            return height < self.height_ratio * self.reference_height
        tilt = max(abs(roll), abs(pitch))
        return tilt > self.tilt_limit or height < self.height_ratio * self.reference_height
