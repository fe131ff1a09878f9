"""What the walk engine gives out: its states, the poses of one tick and those of many ticks.

Poses are in the frame of the current support sole (x forward, y left, z up, origin on the sole
plane); rotations are Rz(yaw)·Ry(pitch)·Rx(roll).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from qwalk.geometry import (
    Frame,
    frame_inverse,
    frame_product,
    inverse_transform,
    pose_matrices,
    pose_matrix,
)

__all__ = ["WalkOutput", "WalkPlan", "WalkState", "trunk_to_soles"]


class WalkState(IntEnum):
    """States of the walk state machine (numbers as in bitbots)."""

    IDLE = 0
    """Standing still; a command without ``stop`` starts walking."""
    START_MOVEMENT = 1
    """A half step in double support in which only the trunk shifts over the support foot."""
    START_STEP = 2
    """The first real step (first-step trunk phase and swing factor)."""
    WALKING = 3
    """Normal steps."""
    PAUSED = 4
    """Holding the pose for ``pause_duration`` after a pause request."""
    KICK = 5
    """A step in which the flying foot kicks forward by ``kick_length``."""
    STOP_STEP = 6
    """The flying foot steps next to the support foot."""
    STOP_MOVEMENT = 7
    """Both feet down; the trunk returns to the standing pose."""


@dataclass(frozen=True, kw_only=True, slots=True)
class WalkOutput:
    """What the engine returns at each tick. Poses are in the current support-sole frame.

    Attributes:
        state: the state of the state machine.
        phase: walk phase in [0, 1); left support while < 0.5.
        half_step_time: time since the start of the current half step [s].
        left_support: whether the left foot is the support foot.
        double_support: whether both feet are on the ground.
        trunk_xyzrpy: the trunk pose as ``(x, y, z [m], roll, pitch, yaw [rad])``, support frame.
        flying_xyzrpy: the flying-sole pose likewise. Rotations are Rz(yaw)·Ry(pitch)·Rx(roll).
    """

    state: WalkState
    phase: float
    half_step_time: float
    left_support: bool
    double_support: bool
    trunk_xyzrpy: tuple[float, float, float, float, float, float]
    flying_xyzrpy: tuple[float, float, float, float, float, float]

    @property
    def support_to_trunk(self) -> np.ndarray:
        """(4, 4) pose of the trunk in the support-sole frame [m] (a new array; built on
        demand, as the closed loop reads the poses as floats)."""
        return pose_matrix(*self.trunk_xyzrpy)

    @property
    def support_to_flying(self) -> np.ndarray:
        """(4, 4) pose of the flying sole in the support-sole frame [m] (a new array)."""
        return pose_matrix(*self.flying_xyzrpy)

    @property
    def step_fraction(self) -> float:
        """How far the current half step is, by phase, in [0, 1)."""
        return (self.phase % 0.5) / 0.5

    def trunk_to_soles(self) -> tuple[np.ndarray, np.ndarray]:
        """The (4, 4) poses of the left and the right sole in the trunk frame (the IK targets).

        ``trunk_to_support = support_to_trunk⁻¹`` and
        ``trunk_to_flying = support_to_trunk⁻¹ · support_to_flying``.
        """
        trunk_to_support = inverse_transform(self.support_to_trunk)
        trunk_to_flying = trunk_to_support @ self.support_to_flying
        if self.left_support:
            return trunk_to_support, trunk_to_flying
        return trunk_to_flying, trunk_to_support


def trunk_to_soles(
    support_to_trunk: Frame, support_to_flying: Frame, left_support: bool
) -> tuple[Frame, Frame]:
    """The poses of the left and the right sole in the trunk frame, from those of the trunk and
    of the flying sole in the support frame: :meth:`WalkOutput.trunk_to_soles` on
    `~qwalk.geometry.Frame` s, for the closed loop's tick (which corrects the poses first)."""
    trunk_to_support = frame_inverse(support_to_trunk)
    trunk_to_flying = frame_product(trunk_to_support, support_to_flying)
    if left_support:
        return trunk_to_support, trunk_to_flying
    return trunk_to_flying, trunk_to_support


@dataclass(frozen=True, kw_only=True)
class WalkPlan:
    """The poses of ``n`` consecutive ticks (:meth:`WalkEngine.plan`), in the support frames.

    Attributes:
        trunk_xyzrpy: (n, 6) trunk poses as in :attr:`WalkOutput.trunk_xyzrpy`.
        flying_xyzrpy: (n, 6) flying-sole poses likewise.
        left_support: (n,) whether the left foot is the support foot.
    """

    trunk_xyzrpy: np.ndarray
    flying_xyzrpy: np.ndarray
    left_support: np.ndarray

    def trunk_to_soles(self) -> tuple[np.ndarray, np.ndarray]:
        """(n, 4, 4) poses of the left and the right sole in the trunk frame, per tick."""
        support_to_trunk = pose_matrices(self.trunk_xyzrpy)
        support_to_flying = pose_matrices(self.flying_xyzrpy)
        rotation_t = np.swapaxes(support_to_trunk[:, :3, :3], 1, 2)
        trunk_to_support = np.zeros_like(support_to_trunk)
        trunk_to_support[:, :3, :3] = rotation_t
        position = support_to_trunk[:, :3, 3]
        trunk_to_support[:, :3, 3] = -np.einsum("nij,nj->ni", rotation_t, position)
        trunk_to_support[:, 3, 3] = 1.0
        trunk_to_flying = trunk_to_support @ support_to_flying
        left = self.left_support[:, None, None]
        return (
            np.where(left, trunk_to_support, trunk_to_flying),
            np.where(left, trunk_to_flying, trunk_to_support),
        )
