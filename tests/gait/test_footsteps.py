"""Footsteps: the command's step, the flying foot's target, the support change and the odometry
chain, checked against the flat-pose transforms they stand for."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from qwalk.gait import WalkParams
from qwalk.gait.footsteps import (
    chain,
    flat_pose,
    footstep,
    land,
    reexpress,
    start_to_support,
    step_orders,
    trunk_odometry,
)
from qwalk.geometry import pose_matrix

PARAMS = WalkParams()


def flat(pose: tuple[float, float, float, float]) -> np.ndarray:
    x, y, z, yaw = pose
    return pose_matrix(x, y, z, 0.0, 0.0, yaw)


def test_step_orders_scale_and_clamp_the_command() -> None:
    half = 0.5 / PARAMS.freq
    assert step_orders(PARAMS, (0.1, 0.0, 0.0))[0] == pytest.approx(
        0.1 * half * PARAMS.x_speed_multiplier + PARAMS.x_bias
    )
    params = PARAMS.replace(max_step_x=0.02, max_step_angular=0.05)
    step_x, _, step_yaw = step_orders(params, (10.0, 0.0, -10.0))
    assert (step_x, step_yaw) == (0.02, -0.05)


def test_footstep_goes_outwards_only() -> None:
    fd = PARAMS.foot_distance
    assert footstep(PARAMS, (0.0, 0.05, 0.0), left_support=False)[1] == pytest.approx(fd + 0.05)
    assert footstep(PARAMS, (0.0, 0.05, 0.0), left_support=True)[1] == pytest.approx(-fd)


def test_land_returns_the_old_support_in_the_new_frame() -> None:
    landed = (0.05, -0.2, 0.01, 0.3)
    trunk_state = tuple((v, 0.1, 0.2) for v in (0.02, -0.1, 0.4, 0.0, 0.1, 0.2))
    new_trunk, foot_state, last = land(trunk_state, landed)
    np.testing.assert_allclose(flat(last), np.linalg.inv(flat(landed)), atol=1e-12)
    assert flat_pose(foot_state) == last
    assert all(axis[1:] == (0.0, 0.0) for axis in foot_state)
    assert new_trunk == reexpress(trunk_state, *landed)
    x, y, z, yaw = flat_pose(new_trunk)
    np.testing.assert_allclose(
        flat((x, y, z, yaw)), np.linalg.inv(flat(landed)) @ flat((0.02, -0.1, 0.4, 0.2)), atol=1e-12
    )


def test_chain_and_odometry_compose_flat_poses() -> None:
    world, landed = (0.3, 0.1, 0.0, 3.0), (0.1, 0.2, 0.0, 0.5)
    chained = chain(world, landed)
    np.testing.assert_allclose(flat(chained), flat(world) @ flat(landed), atol=1e-12)
    assert -math.pi <= chained[3] < math.pi
    np.testing.assert_allclose(start_to_support(world), flat(world), atol=0.0)
    x, y, yaw = trunk_odometry(world, (0.1, 0.2, 0.5, 0.0, 0.0, 0.5))
    np.testing.assert_allclose(flat((x, y, 0.0, yaw)), flat(chained), atol=1e-12)


def test_a_clearance_reach_sets_a_turned_foot_further_out_and_leaves_a_straight_one() -> None:
    p = WalkParams()
    reach = 0.08
    for left_support, turn in itertools.product((True, False), (-0.3, 0.3)):
        plain = footstep(p, (0.02, 0.0, turn), left_support)
        cleared = footstep(p, (0.02, 0.0, turn), left_support, reach)
        assert abs(cleared[1]) == pytest.approx(p.foot_distance + reach * math.sin(abs(turn)))
        assert abs(cleared[1]) > abs(plain[1]) and cleared[1] * plain[1] > 0.0  # same side
        assert cleared[0] == plain[0] and cleared[3] == plain[3]
    straight = (0.03, 0.0, 0.0)
    assert footstep(p, straight, True, reach) == footstep(p, straight, True)
    wide = (0.0, -0.05, 0.1)  # a lateral step already further out than the rule asks
    assert footstep(p, wide, True, reach) == footstep(p, wide, True)
