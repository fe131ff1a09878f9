"""The NAO stands, walks forward and turns in place with its defaults, its HipYawPitch coupled.

The IK treats LHipYawPitch and RHipYawPitch as one joint (`qwalk.kinematics.ik.JointCoupling`), so
the two half-motors are always commanded the same angle.
"""

from __future__ import annotations

import numpy as np
import pytest

from qwalk.control import WalkController
from qwalk.envs import QuinticWalkEnv
from qwalk.evaluation import run_walk
from qwalk.robots import load_robot

STAND_SECONDS = 5.0
WALK_SECONDS = 10.0
STAND_DRIFT_LIMIT = 0.02
"""[m] How far the trunk may drift while standing."""
FORWARD_SPEED = 0.1
"""[m/s] About Wolfgang's 0.15 m/s scaled by the NAO's height (0.57 m / 0.83 m)."""
TURN_RATE = 0.5
"""[rad/s] Turning in place, Wolfgang's rate (not scaled)."""
FORWARD_MIN_FRACTION = 0.75
"""Share of the commanded distance the forward walk must cover (measured 0.95)."""
TURN_MIN_FRACTION = 0.5
"""Share of the commanded angle the turn must cover (measured 0.70)."""
HEADING_LIMIT = 0.3
"""[rad] Heading drift allowed while walking forward."""


def test_nao_stands_with_the_walk_idle() -> None:
    robot = load_robot("nao")
    env = QuinticWalkEnv(robot)
    controller = WalkController(robot, control_dt=env.dt)
    controller.stop = True
    actuators = list(robot.actuator_joints)
    left, right = actuators.index("LHipYawPitch"), actuators.index("RHipYawPitch")
    obs, info = env.reset(seed=0)
    start = info["base_pos"]
    for _ in range(round(STAND_SECONDS / env.dt)):
        action = controller.act(obs)
        assert action[left] == action[right]
        obs, _, terminated, _, info = env.step(action)
        assert not terminated
    assert np.linalg.norm(info["base_pos"][:2] - start[:2]) < STAND_DRIFT_LIMIT
    assert info["base_pos"][2] == pytest.approx(start[2], abs=STAND_DRIFT_LIMIT)
    assert controller.last_output.state.name == "IDLE"


def test_nao_walks_forward_ten_seconds() -> None:
    report = run_walk("nao", None, (FORWARD_SPEED, 0.0, 0.0), WALK_SECONDS)
    assert not report.fell
    assert report.sim_time == pytest.approx(WALK_SECONDS)
    commanded = FORWARD_SPEED * WALK_SECONDS
    assert report.displacement[0] / commanded >= FORWARD_MIN_FRACTION, (
        f"covered {report.displacement[0]:.3f} of {commanded:.3f} m"
    )
    assert abs(report.yaw) < HEADING_LIMIT


def test_nao_turns_in_place() -> None:
    report = run_walk("nao", None, (0.0, 0.0, TURN_RATE), WALK_SECONDS)
    assert not report.fell
    commanded = TURN_RATE * WALK_SECONDS
    assert report.yaw / commanded >= TURN_MIN_FRACTION, (
        f"turned {report.yaw:.3f} of {commanded:.3f} rad"
    )
