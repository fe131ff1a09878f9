"""What the leg kinematics reads from a robot: the small `LegModel` protocol.

Kinematics imports nothing from ``qwalk.robots``; a ``qwalk.robots.Robot`` satisfies this
protocol structurally (it has these fields), and so does any test double with the same fields.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Literal, Protocol, runtime_checkable

import mujoco

__all__ = ["LegModel", "Side"]

Side = Literal["left", "right"]


@runtime_checkable
class LegModel(Protocol):
    """The fields of a robot that `LegIK` uses, read-only.

    Attributes:
        name: the robot's name, for error messages.
        trunk_body: the free-floating root body, whose frame the sole targets are given in.
        sole_sites: "left" / "right" -> the site at the centre of the sole (x forward, z up).
        leg_joints: "left" / "right" -> joint names, hip to ankle; `LegIK` orders its joint
            vectors left leg first, each in this order.
        ik_seed: leg joint -> angle [rad] (or [m]) of the bent-knee seed; joints not named keep
            their ``qpos0``.
        arm_pose: held joint -> angle [rad] (or [m]); the IK freezes the ones on a
            trunk-to-sole chain (a waist both legs hang from) there and ignores the others.
    """

    @property
    def name(self) -> str: ...

    @property
    def trunk_body(self) -> str: ...

    @property
    def sole_sites(self) -> Mapping[str, str]: ...

    @property
    def leg_joints(self) -> Mapping[str, tuple[str, ...]]: ...

    @property
    def ik_seed(self) -> Mapping[str, float]: ...

    @property
    def arm_pose(self) -> Mapping[str, float]: ...

    def make_spec(self) -> mujoco.MjSpec:
        """A fresh MuJoCo spec of the whole robot (free-floating trunk), for `LegIK` to prune."""
        ...
