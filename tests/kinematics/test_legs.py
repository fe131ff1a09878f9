"""`LegModel`: what kinematics reads from a robot, met by `Robot` without importing it."""

from __future__ import annotations

import pytest

from _robots import ROBOTS
from qwalk.kinematics import LegIK, LegModel
from qwalk.robots import load_robot


@pytest.mark.parametrize("name", ROBOTS)
def test_every_robot_is_a_leg_model(name: str) -> None:
    assert isinstance(load_robot(name), LegModel)


class _Legs:
    """Only the fields of `LegModel`, taken from a real robot."""

    def __init__(self, name: str) -> None:
        robot = load_robot(name)
        self.name, self.trunk_body = robot.name, robot.trunk_body
        self.sole_sites, self.leg_joints, self.ik_seed, self.arm_pose = (
            robot.sole_sites,
            robot.leg_joints,
            robot.ik_seed,
            robot.arm_pose,
        )
        self.make_spec = robot.make_spec


def test_leg_ik_needs_only_the_protocol_fields() -> None:
    legs = _Legs("wolfgang")
    assert isinstance(legs, LegModel)
    ik, reference = LegIK(legs, method="newton"), LegIK(load_robot("wolfgang"), method="newton")
    targets = reference.sole_poses_batch(reference.legs.seed[reference.legs.qpos_adr][None])
    left, right = (pose[0] for pose in targets)
    assert (ik.solve(left, right).q == reference.solve(left, right).q).all()
