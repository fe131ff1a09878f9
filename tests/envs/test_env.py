"""QuinticWalk-v0: Gymnasium API (check_env), the numbers of its docstring, reward, reset, fall."""

from __future__ import annotations

import math
import warnings

import gymnasium as gym
import mujoco
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from qwalk.envs import ENV_ID, MAX_EPISODE_STEPS, QuinticWalkEnv, register_envs
from qwalk.errors import QwalkError
from qwalk.field import KIDSIZE
from qwalk.robots import load_robot

register_envs()

ROBOTS = ("wolfgang", "op3")
ACCEPTED_CHECK_ENV_WARNINGS = (
    "space minimum value is -infinity",
    "space maximum value is infinity",
    "we recommend using a symmetric and normalized space",
)
"""check_env's advice on unbounded sensor readings and on un-normalized joint-angle actions."""
DOCSTRING_OBSERVATION_SHAPES = {
    "imu_quat": (4,),
    "gyro": (3,),
    "accelerometer": (3,),
    "joint_pos": (20,),
    "joint_vel": (20,),
    "foot_pressure": (8,),
    "command": (3,),
}
RENDER_SAME_VIEW_TOLERANCE = 2.0
"""Mean absolute pixel difference [0-255] of two views of the robot from the same camera pose."""
RENDER_CONTENT_MIN_STD = 10.0
"""Pixel standard deviation [0-255] above which a frame shows more than a plain floor."""
FIELD_LINE_MIN_RGB = 200
"""Every channel of a field-line pixel is above this; the lit grass stays far below in red."""
MIN_FIELD_LINE_SHARE = 0.02
"""Share of the floor's pixels that the field lines cover at least, from every camera at the
start (measured 3.2-10.6 % for Wolfgang and OP3; the robot's light soles alone 0.2 %)."""
MAX_ROBOT_SHARE = 0.1
"""Share of the fixed camera's picture that the robot and its shadow cover at most."""
SETTLE_STEPS = 125
"""Steps (1 s) after which a reset robot stands still on the grass."""
SOLE_ON_FLOOR_TOLERANCE = 1e-6
"""[m] Height of the soles above the floor right after reset (before the reset noise)."""


@pytest.fixture(scope="module", params=ROBOTS)
def env(request: pytest.FixtureRequest) -> QuinticWalkEnv:
    environment = QuinticWalkEnv(request.param)
    yield environment
    environment.close()


@pytest.mark.parametrize("robot", ROBOTS)
def test_check_env_passes_in_full(robot: str) -> None:
    env = gym.make(ENV_ID, robot=robot, render_mode="rgb_array")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    unexpected = [
        str(w.message)
        for w in caught
        if not any(text in str(w.message) for text in ACCEPTED_CHECK_ENV_WARNINGS)
    ]
    assert unexpected == []
    env.close()


def test_docstring_numbers(env: QuinticWalkEnv) -> None:
    assert env.dt == pytest.approx(0.008)
    assert env.n_substeps == 4
    assert env.model.opt.timestep == pytest.approx(0.002)
    assert env.metadata["render_modes"] == ["rgb_array"]
    assert env.metadata["render_fps"] == pytest.approx(125.0)
    assert env.model.nu == 20
    assert {key: space.shape for key, space in env.observation_space.items()} == (
        DOCSTRING_OBSERVATION_SHAPES
    )
    assert env.action_space.shape == (20,)
    np.testing.assert_array_equal(env.action_space.low, env.model.actuator_ctrlrange[:, 0])
    np.testing.assert_array_equal(env.action_space.high, env.model.actuator_ctrlrange[:, 1])
    assert env.reset_noise_scale == 0.002
    assert (env.tracking_lin_vel_weight, env.tracking_ang_vel_weight, env.alive_weight) == (
        1.0,
        0.5,
        0.1,
    )
    assert env.tracking_sigma == 0.25


def test_registration_numbers() -> None:
    spec = gym.spec(ENV_ID)
    assert spec.max_episode_steps == MAX_EPISODE_STEPS == 1250
    assert pytest.approx(10.0) == MAX_EPISODE_STEPS * 0.008


def test_other_control_rates() -> None:
    env = QuinticWalkEnv("wolfgang", control_hz=250)
    assert env.n_substeps == 2
    assert env.dt == pytest.approx(0.004)
    with pytest.raises(QwalkError, match="control_hz must be at most 500 Hz"):
        QuinticWalkEnv("wolfgang", control_hz=2000)


def test_reward_is_the_sum_of_its_terms(env: QuinticWalkEnv) -> None:
    env.reset(seed=3, options={"command": (0.1, 0.0, 0.2)})
    stand = env.standing_pose(env.robot.default_params)
    for _ in range(SETTLE_STEPS):
        _, reward, _, _, info = env.step(stand)
        terms = {key: value for key, value in info.items() if key.startswith("reward_")}
        assert set(terms) == {"reward_tracking_lin_vel", "reward_tracking_ang_vel", "reward_alive"}
        assert reward == pytest.approx(sum(terms.values()))
    # Standing still under a (0.1, 0, 0.2) command: the kernels of the velocity errors.
    assert info["reward_tracking_lin_vel"] == pytest.approx(math.exp(-(0.1**2) / 0.25), abs=0.02)
    assert info["reward_tracking_ang_vel"] == pytest.approx(
        0.5 * math.exp(-(0.2**2) / 0.25), abs=0.02
    )
    assert info["reward_alive"] == 0.1


def test_reset_stands_the_robot_on_the_grass(env: QuinticWalkEnv) -> None:
    env.reset_noise_scale = 0.0
    try:
        obs, info = env.reset(seed=0, options={"command": (0.2, -0.1, 0.3)})
    finally:
        env.reset_noise_scale = 0.002
    soles = [env.robot.sole_sites[side] for side in ("left", "right")]
    for name in soles:
        site = env.data.site(name)
        assert site.xpos[2] == pytest.approx(0.0, abs=SOLE_ON_FLOOR_TOLERANCE)
        np.testing.assert_allclose(site.xmat.reshape(3, 3), np.eye(3), atol=1e-6)
    params = env.robot.default_params
    assert env.data.qpos[2] == pytest.approx(params.trunk_height, abs=0.01)
    assert info["base_rpy"][1] == pytest.approx(params.trunk_pitch, abs=0.01)
    np.testing.assert_array_equal(obs["command"], [0.2, -0.1, 0.3])
    assert not info["fell"]
    assert info["sim_time"] == 0.0
    np.testing.assert_array_equal(info["base_lin_vel"], np.zeros(3))


def test_reset_is_deterministic_per_seed(env: QuinticWalkEnv) -> None:
    first, _ = env.reset(seed=7)
    second, _ = env.reset(seed=7)
    third, _ = env.reset(seed=8)
    for key in first:
        np.testing.assert_array_equal(first[key], second[key])
    assert not np.array_equal(first["joint_pos"], third["joint_pos"])


def test_reset_params_set_the_standing_pose(env: QuinticWalkEnv) -> None:
    params = env.robot.default_params
    lower = params.replace(trunk_height=params.trunk_height - 0.01, trunk_pitch=0.0)
    _, info = env.reset(seed=0, options={"params": lower})
    assert env.data.qpos[2] == pytest.approx(lower.trunk_height, abs=0.01)
    assert info["base_rpy"][1] == pytest.approx(0.0, abs=0.01)
    env.reset(seed=0, options={"params": params})


def test_set_command_reaches_the_observation(env: QuinticWalkEnv) -> None:
    env.reset(seed=0)
    env.set_command(0.05, 0.02, -0.4)
    obs, *_ = env.step(env.standing_pose(env.robot.default_params))
    np.testing.assert_array_equal(obs["command"], [0.05, 0.02, -0.4])
    assert env.command == (0.05, 0.02, -0.4)


def test_unknown_reset_option_is_named(env: QuinticWalkEnv) -> None:
    with pytest.raises(QwalkError, match=r"unknown reset options \['speed'\]"):
        env.reset(options={"speed": 1.0})


def test_a_fall_terminates(env: QuinticWalkEnv) -> None:
    env.reset(seed=0)
    env.place_base(height=env.robot.standing_trunk_height, pitch=math.radians(60.0))
    _, reward, terminated, truncated, info = env.step(env.standing_pose(env.robot.default_params))
    assert terminated and not truncated and info["fell"]
    assert info["reward_alive"] == 0.0
    tracking = info["reward_tracking_lin_vel"] + info["reward_tracking_ang_vel"]
    assert reward == pytest.approx(tracking)


def test_observation_matches_the_model(env: QuinticWalkEnv) -> None:
    obs, _ = env.reset(seed=0)
    model, data = env.model, env.data
    for index, joint in enumerate(env.robot.actuator_joints):
        assert obs["joint_pos"][index] == data.joint(joint).qpos[0]
    assert np.linalg.norm(obs["imu_quat"]) == pytest.approx(1.0)
    for _ in range(SETTLE_STEPS):
        obs, *_ = env.step(env.standing_pose(env.robot.default_params))
    total_weight = mujoco.mj_getTotalmass(model) * -model.opt.gravity[2]
    # Standing at rest: the foot corners carry the weight, the accelerometer reads +g upwards.
    assert obs["foot_pressure"].sum() == pytest.approx(total_weight, rel=0.1)
    assert np.linalg.norm(obs["accelerometer"]) == pytest.approx(9.81, rel=0.05)


def test_render_follows_the_robot() -> None:
    env = QuinticWalkEnv("wolfgang", render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (480, 640, 3) and first.dtype == np.uint8
    env.data.qpos[:2] += KIDSIZE.extent
    mujoco.mj_forward(env.model, env.data)
    moved = env.render()
    # The field repeats every extent: a camera that follows the trunk sees the same picture there.
    assert np.abs(moved.astype(int) - first.astype(int)).mean() < RENDER_SAME_VIEW_TOLERANCE
    assert first.std() > RENDER_CONTENT_MIN_STD
    env.close()
    env.close()
    assert QuinticWalkEnv("wolfgang").render() is None


def _line_share(frame: np.ndarray) -> float:
    """Share of near-white pixels (the field lines) in the lower half of a frame, the floor."""
    floor = frame[frame.shape[0] // 2 :]
    return float((floor > FIELD_LINE_MIN_RGB).all(axis=-1).mean())


def test_a_fixed_camera_sees_the_field_lines_and_stands_still() -> None:
    env = QuinticWalkEnv("wolfgang", render_mode="rgb_array", camera="fixed", width=320, height=240)
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (240, 320, 3)
    env.data.qpos[:2] += (50.0, 50.0)  # out of the picture: the floor alone
    mujoco.mj_forward(env.model, env.data)
    floor = env.render()
    env.close()
    # The centre circle and halfway line lie in front of the start: white on the grass.
    assert _line_share(floor) > MIN_FIELD_LINE_SHARE
    # Still camera: the robot's leaving changed only the part of the picture it covered.
    assert (floor != first).any(axis=-1).mean() < MAX_ROBOT_SHARE


@pytest.mark.parametrize("camera", ["track", "side"])
def test_the_following_cameras_see_field_lines(camera: str) -> None:
    env = QuinticWalkEnv("wolfgang", render_mode="rgb_array", camera=camera)
    env.reset(seed=0)
    assert _line_share(env.render()) > MIN_FIELD_LINE_SHARE
    env.close()


def test_an_unknown_camera_lists_the_choices() -> None:
    with pytest.raises(QwalkError, match=r"camera must be one of \['track', 'fixed', 'side'\]"):
        QuinticWalkEnv("wolfgang", camera="top")


def test_unknown_robot_lists_the_built_in_ones() -> None:
    with pytest.raises(QwalkError, match="wolfgang"):
        QuinticWalkEnv("no-such-robot")


def test_env_accepts_a_robot_object() -> None:
    robot = load_robot("wolfgang")
    assert QuinticWalkEnv(robot).robot is robot
