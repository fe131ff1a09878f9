"""Recorded closed-loop walks: the joint targets a `WalkController` sent, tick by tick.

`tests/control/data/closed_loop.npz` holds the actions of each scenario below as recorded by
the controller before its per-tick work was made cheaper (issue 15); the test replays the same
walks and compares. Each walk steps the env with the *recorded* actions, so its physics (and so
every observation the controller sees) is the recording's even where the controller under test
differs by round-off: a difference cannot grow through the physics, and one tick's mismatch
shows as that tick's.

Re-record (only when a change of behaviour is intended)::

    PYTHONPATH=src python tests/control/_closed_loop.py
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from qwalk.control import StabilizerConfig, WalkController
from qwalk.envs import QuinticWalkEnv
from qwalk.robots import load_robot

RECORDING = Path(__file__).parent / "data" / "closed_loop.npz"
TICKS = 250
"""2 s at 125 Hz: the start, some six half steps and the answer to a push."""
PUSH_TICKS = 10
"""80 ms of push force."""


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """One recorded walk.

    Attributes:
        robot: the robot's name.
        stabilizer: dotted changes to the class-default `StabilizerConfig` (or to the robot's
            own, with `robot_defaults`); None walks open loop.
        robot_defaults: start from `StabilizerConfig.for_robot`.
        command: (vx, vy, wz) of the walk.
        push: (impulse [N·s] along world x, along world y) on the trunk, from tick `push_tick`.
        push_tick: the tick the push starts at.
    """

    robot: str
    stabilizer: dict[str, Any] | None = field(default_factory=dict)
    robot_defaults: bool = False
    command: tuple[float, float, float] = (0.2, 0.0, 0.0)
    push: tuple[float, float] = (0.0, 0.0)
    push_tick: int = 150


EVERY_PART_ON = {
    "pid.mode": "orientation",
    "phase_reset.effort.active": True,
    "phase_reset.imu.active": True,
    "stability_stop.active": True,
}
"""Every part of the stabilizer on but the feed-forward, the PID in its other mode; its command
turns while it walks, so the turn feed-forward (re-recorded with it, session 9) is on too. (With the
effort source and the feed-forward both on, Wolfgang's walk breaks down: the IK misses its
targets by centimetres within a second. There round-off in the targets grows to radians in a
few ticks, as the 20 iterations of each solve end anywhere; no test of round-off.)"""

SCENARIOS = {
    # The loop benchmark's walk, pushed from behind: replans and the levelled flying foot.
    "defaults_pushed": Scenario(robot="wolfgang", push=(2.0, 0.0)),
    "every_part_on": Scenario(
        robot="wolfgang", stabilizer=EVERY_PART_ON, command=(0.1, 0.05, 0.2), push=(0.0, 1.0)
    ),
    # Wolfgang's own defaults: the feed-forward on, no footstep adaptation.
    "robot_defaults": Scenario(robot="wolfgang", robot_defaults=True, push=(-1.5, 0.0)),
    "open_loop": Scenario(robot="wolfgang", stabilizer=None, command=(0.15, -0.05, -0.2)),
    # Coupled hip joints: the IK's reduced-coordinate step (open loop: the class defaults of
    # the stabilizer do not suit the NAO's gait, whose soles then miss their targets).
    "coupled_nao": Scenario(robot="nao", stabilizer=None, command=(0.1, 0.0, 0.1)),
}


def walk(scenario: Scenario, recorded: np.ndarray | None = None) -> np.ndarray:
    """(TICKS, nu) actions of the controller on the scenario's walk; the env steps with
    ``recorded`` where given (see the module docstring), else with the controller's own."""
    robot = load_robot(scenario.robot)
    env = QuinticWalkEnv(robot)
    config = None
    if scenario.stabilizer is not None:
        base = StabilizerConfig.for_robot(robot) if scenario.robot_defaults else StabilizerConfig()
        config = base.replace(scenario.stabilizer)
    controller = WalkController(robot, control_dt=env.dt, stabilizer=config)
    obs, _ = env.reset(seed=0, options={"command": scenario.command})
    trunk = env.model.body(robot.trunk_body).id
    force = np.array(scenario.push) / (PUSH_TICKS * env.dt)
    actions = np.empty((TICKS, env.model.nu))
    for tick in range(TICKS):
        pushing = scenario.push_tick <= tick < scenario.push_tick + PUSH_TICKS
        env.data.xfrc_applied[trunk, :2] = force if pushing else 0.0
        actions[tick] = controller.act(obs)
        obs, *_ = env.step(actions[tick] if recorded is None else recorded[tick])
    return actions


def record() -> None:
    """Write the actions of every scenario to :data:`RECORDING`."""
    RECORDING.parent.mkdir(exist_ok=True)
    np.savez_compressed(RECORDING, **{name: walk(s) for name, s in SCENARIOS.items()})


if __name__ == "__main__":
    record()
