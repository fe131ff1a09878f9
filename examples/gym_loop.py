"""A Gymnasium loop with qwalk's WalkController as the policy.

    python examples/gym_loop.py [--robot wolfgang] [--seconds 4] [--vx 0.2]

Prints the distance walked along the start heading [m]; the episode ends early on a fall.
"""

from __future__ import annotations

import argparse

import gymnasium
import numpy as np

import qwalk  # importing qwalk registers "QuinticWalk-v0"

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--robot", default="wolfgang", help="a built-in robot name")
parser.add_argument("--seconds", type=float, default=4.0, help="simulated time [s]")
parser.add_argument("--vx", type=float, default=0.2, help="forward command [m/s]")
args = parser.parse_args()

env = gymnasium.make("QuinticWalk-v0", robot=args.robot)
robot = env.unwrapped.robot
params = robot.default_params
# The policy: engine + IK at the env's control period; the action is one target per actuator.
policy = qwalk.WalkController(robot, params, control_dt=env.unwrapped.dt)
obs, info = env.reset(seed=0, options={"command": (args.vx, 0.0, 0.0), "params": params})
start = info["base_pos"].copy()

for _ in range(round(args.seconds / env.unwrapped.dt)):
    obs, reward, terminated, truncated, info = env.step(policy.act(obs))
    if terminated or truncated:  # terminated: the robot fell
        break

env.close()
forward = float(np.subtract(info["base_pos"], start)[0])
print(
    f"{args.robot} walked {forward:.3f} m forward in {info['sim_time']:.2f} s; fell: {info['fell']}"
)
