"""The stabilizer's velocity correction: its leg odometry against the simulated feet, and the
drift it walks out (real MuJoCo, no mocks)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from qwalk.control import StabilizerConfig, VelocityConfig, WalkController
from qwalk.control.velocity import feet_command
from qwalk.envs import QuinticWalkEnv
from qwalk.errors import ParameterError
from qwalk.gait import WalkEngine, WalkParams
from qwalk.geometry import to_heading
from qwalk.robots import load_robot

BEST = Path(__file__).parents[1] / "data" / "wolfgang_sliding.yaml"
"""Wolfgang's protocol-3 baseline (trial 1139): fast, and its feet slide 1.8 cm per stance."""


@pytest.fixture(scope="module")
def wolfgang():
    return load_robot("wolfgang")


def _walk(robot, config: StabilizerConfig, command, seconds: float):
    """Walk Wolfgang's protocol-3 best.yaml at ``command``; yields (env, controller) each tick."""
    env = QuinticWalkEnv(robot)
    params = WalkParams.from_yaml(BEST)
    controller = WalkController(robot, params, control_dt=env.dt, stabilizer=config)
    obs, _ = env.reset(seed=0, options={"command": command, "params": params})
    for _ in range(round(seconds / env.dt)):
        obs, _, fell, _, _ = env.step(controller.act(obs))
        assert not fell
        yield env, controller


def test_the_leg_odometry_strides_are_the_simulated_feet_strides(wolfgang) -> None:
    # Gain 0: the odometry measures, the command is left alone.
    config = StabilizerConfig.for_robot(wolfgang).replace(
        {"velocity.active": True, "velocity.gain": 0.0}
    )
    odometry, simulated, last = [], [], None
    for env, controller in _walk(wolfgang, config, (0.1, 0.05, 0.3), 8.0):
        landings = controller.stabilizer.velocity.landings
        if landings and landings[-1] is not last:
            last = landings[-1]
            side = "left" if controller.last_output.left_support else "right"
            simulated.append(env.data.site(wolfgang.sole_sites[side]).xpos[:2].copy())
            odometry.append(np.array(last.foot))
    assert len(odometry) >= 20
    # The same foot two lift-offs apart: one stride each, in the world's orientation.
    odo_strides = np.diff(odometry, n=1, axis=0)[1:] + np.diff(odometry, n=1, axis=0)[:-1]
    sim_strides = np.diff(simulated, n=1, axis=0)[1:] + np.diff(simulated, n=1, axis=0)[:-1]
    assert np.abs(sim_strides).max() > 0.05
    assert np.sqrt(np.mean((odo_strides - sim_strides) ** 2)) < 0.008


def _forward_speed(robot, config: StabilizerConfig, command, seconds: float = 16.0) -> float:
    """Mean forward speed [m/s] over the second half of the walk, along its heading."""
    half = None
    for tick, (env, _) in enumerate(_walk(robot, config, command, seconds)):
        if tick == round(0.5 * seconds / env.dt):
            half = env.base_pos[:2].copy(), float(env.base_rpy[2])
    (start, yaw), end = half, env.base_pos[:2]
    return to_heading(*(end - start), yaw)[0] / (0.5 * seconds)


def test_the_correction_walks_out_a_constant_drift(wolfgang) -> None:
    # The protocol-3 best.yaml walks 0.166 m/s at a 0.1 m/s command with the stabilizer (its
    # speed multiplier and the trunk's lean, which the optimizer never calibrated).
    command = (0.1, 0.0, 0.0)
    defaults = StabilizerConfig.for_robot(wolfgang)
    drift = _forward_speed(wolfgang, defaults.replace({"velocity.active": False}), command)
    corrected = _forward_speed(wolfgang, defaults.replace({"velocity.active": True}), command)
    assert drift - command[0] > 0.04
    assert abs(corrected - command[0]) < 0.3 * abs(drift - command[0])


def test_a_bad_velocity_setting_names_its_key() -> None:
    with pytest.raises(ParameterError, match="gain"):
        StabilizerConfig().replace({"velocity.gain": 1.5})
    assert not VelocityConfig().active


HELD = Path(__file__).parents[1] / "data" / "wolfgang_held.yaml"
"""A protocol-4 Wolfgang gait (pilot trial 165): its trunk sits 2.9 cm behind the feet's pivot."""


def _planned_velocity(params: WalkParams, sent: tuple[float, float, float]) -> np.ndarray:
    """The trunk's mean (vx, vy) in its own heading frame as the engine plans it (no physics)
    under the command ``sent``, from 3 s to 11 s of a walk at 125 Hz."""
    engine, dt = WalkEngine(params), 0.008
    poses = []
    for _ in range(round(11.0 / dt)):
        engine.update(dt, sent)
        poses.append(engine.odometry)
    xs = np.array(poses)[round(3.0 / dt) :]
    yaw = np.unwrap(xs[:, 2])
    steps = [
        to_heading(x1 - x0, y1 - y0, 0.5 * (a0 + a1))
        for (x0, y0, _), (x1, y1, _), a0, a1 in zip(xs[:-1], xs[1:], yaw[:-1], yaw[1:], strict=True)
    ]
    return np.sum(steps, axis=0) / (len(steps) * dt)


@pytest.mark.parametrize("command", [(0.15, 0.0, 0.8), (0.0, 0.1, 0.8), (0.1, -0.05, -0.6)])
def test_the_turn_feedforward_walks_the_trunk_sideways_as_commanded(command) -> None:
    params = WalkParams.from_yaml(HELD)
    plain = _planned_velocity(params, command)
    fed = _planned_velocity(params, feet_command(command, params))
    # The plain command drifts the trunk sideways by the turn about the pivot ahead of it.
    assert abs(plain[1] - command[1]) > 0.02
    assert abs(fed[1] - command[1]) < 0.006
    # Forward the same, to the gait's x_bias creep (about 1 cm/s either way).
    assert abs(fed[0] - plain[0]) < 0.011


def test_the_turn_feedforward_leaves_a_command_that_does_not_turn_alone() -> None:
    params = WalkParams.from_yaml(HELD)
    for command in [(0.2, 0.0, 0.0), (0.0, -0.1, 0.0), (0.1, 0.05, 0.0)]:
        assert feet_command(command, params) == command
    assert feet_command((0.0, 0.0, 1.0), params)[2] == 1.0
