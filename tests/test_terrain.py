"""The grass holds a foot loaded inside its friction cone, lets it slide outside, and stays soft."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from qwalk.control import WalkController
from qwalk.envs import QuinticWalkEnv
from qwalk.errors import ParameterError
from qwalk.robots import load_robot
from qwalk.terrain import GRASS, add_to_spec

FOOT_MASS = 7.0
"""[kg] Load on one Wolfgang foot: the whole robot standing on it (6.1 kg) and some margin."""
FOOT_SIZE = (0.199, 0.106)
"""[m] Wolfgang sole footprint (length, width)."""
BOX_HALF_HEIGHT = 0.02
SETTLE_SECONDS = 0.5
PUSH_SECONDS = (0.5, 2.5)
"""[s] After settling: start and end of the window the speed is measured over."""


def _pushed_box(push_ratio: float) -> tuple[float, float]:
    """(mean x speed [m/s], sink [m]) of a foot-sized box on the grass under push_ratio·μ·N."""
    spec = mujoco.MjSpec()
    add_to_spec(spec)
    body = spec.worldbody.add_body(name="box", pos=[0.0, 0.0, BOX_HALF_HEIGHT + 0.001])
    body.add_freejoint()
    body.add_geom(
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[FOOT_SIZE[0] / 2, FOOT_SIZE[1] / 2, BOX_HALF_HEIGHT],
        mass=FOOT_MASS,
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    dt = model.opt.timestep
    mujoco.mj_step(model, data, nstep=round(SETTLE_SECONDS / dt))
    data.xfrc_applied[body.id, 0] = (
        push_ratio * GRASS.friction[0] * FOOT_MASS * -model.opt.gravity[2]
    )
    start, end = PUSH_SECONDS
    mujoco.mj_step(model, data, nstep=round(start / dt))
    x0 = data.qpos[0]
    mujoco.mj_step(model, data, nstep=round((end - start) / dt))
    return (data.qpos[0] - x0) / (end - start), BOX_HALF_HEIGHT - data.qpos[2]


def test_a_foot_loaded_inside_the_friction_cone_stays_put() -> None:
    speed, _ = _pushed_box(0.8)
    assert abs(speed) < 1e-3


def test_a_foot_pushed_beyond_the_friction_cone_slides() -> None:
    speed, _ = _pushed_box(1.2)
    assert speed > 0.1


def test_the_grass_stays_soft_in_the_normal_direction() -> None:
    _, sink = _pushed_box(0.0)
    assert 0.002 < sink < 0.006


def test_a_standing_wolfgang_does_not_creep() -> None:
    robot = load_robot("wolfgang")
    env = QuinticWalkEnv(robot)
    controller = WalkController(robot, control_dt=env.dt)
    controller.stop = True
    obs, _ = env.reset(seed=0)
    soles = [env.model.site(robot.sole_sites[side]).id for side in ("left", "right")]
    for _ in range(round(SETTLE_SECONDS / env.dt)):
        obs, *_ = env.step(controller.act(obs))
    start = env.data.site_xpos[soles, :2].copy()
    hold = 2.0
    for _ in range(round(hold / env.dt)):
        obs, _, terminated, _, _ = env.step(controller.act(obs))
        assert not terminated
    drift = np.linalg.norm(env.data.site_xpos[soles, :2] - start, axis=1).max() / hold
    assert drift < 1e-3


def test_the_world_options_come_from_the_terrain() -> None:
    model = load_robot("wolfgang").make_model()
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert model.opt.impratio == GRASS.impratio
    assert model.opt.noslip_iterations == GRASS.noslip_iterations


@pytest.mark.parametrize(("field", "value"), [("impratio", 0.0), ("noslip_iterations", -1)])
def test_bad_solver_options_are_refused(field: str, value: float) -> None:
    with pytest.raises(ParameterError, match=field):
        dataclasses.replace(GRASS, **{field: value})
