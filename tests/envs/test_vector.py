"""QuinticWalk-v0 as a Gymnasium vector env, walked by a VectorWalkController."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from qwalk.control import StabilizerConfig, VectorWalkController, WalkController
from qwalk.envs import ENV_ID, QuinticWalkEnv, register_envs
from qwalk.robots import load_robot

register_envs()

NUM_ENVS = 2
TICKS = 25
COMMAND = (0.2, 0.0, 0.0)


def test_a_sync_vector_env_walks_each_sub_env_as_a_single_env_would() -> None:
    robot = load_robot("wolfgang")
    envs = gym.make_vec(ENV_ID, num_envs=NUM_ENVS, vectorization_mode="sync", robot=robot)
    dt = QuinticWalkEnv(robot).dt
    policy = VectorWalkController(
        robot, num_envs=NUM_ENVS, control_dt=dt, stabilizer=StabilizerConfig()
    )
    obs, _ = envs.reset(seed=0, options={"command": COMMAND})
    done = np.zeros(NUM_ENVS, dtype=bool)
    vector_actions = []
    for _ in range(TICKS):
        actions = policy.act(obs, done)
        vector_actions.append(actions)
        obs, reward, terminated, truncated, _ = envs.step(actions)
        done = terminated | truncated
    envs.close()
    assert actions.shape == (NUM_ENVS, len(robot.actuator_joints))
    assert reward.shape == (NUM_ENVS,) and not done.any()

    # Sub-env i is seeded with seed + i: the same walk as one env with its own controller.
    for i in range(NUM_ENVS):
        env = QuinticWalkEnv(robot)
        controller = WalkController(robot, control_dt=env.dt, stabilizer=StabilizerConfig())
        single, _ = env.reset(seed=i, options={"command": COMMAND})
        for tick in range(TICKS):
            action = controller.act(single)
            np.testing.assert_array_equal(action, vector_actions[tick][i])
            single, *_ = env.step(action)


def test_a_sub_env_that_resets_restarts_its_controller_and_its_action_is_a_placeholder() -> None:
    robot = load_robot("wolfgang")
    policy = VectorWalkController(robot, num_envs=NUM_ENVS)
    env = QuinticWalkEnv(robot)
    single, _ = env.reset(seed=0, options={"command": COMMAND})
    obs = {key: np.stack([value] * NUM_ENVS) for key, value in single.items()}
    first = policy.act(obs)
    again = policy.act(obs, np.array([True, False]))
    np.testing.assert_array_equal(again[0], first[0])
    assert policy.controllers[0].last_output is None  # reset: the next tick starts the walk
    assert policy.controllers[1].last_output is not None
