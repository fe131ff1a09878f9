"""The built-in HLVS fleet models (Bez, Chape, Darwin-OP2): figures, sensors, stand, walk."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from qwalk.evaluation import run_walk
from qwalk.geometry import SIDES
from qwalk.robots import PRESSURE_CORNERS, load_robot

# name -> (mass [kg], thigh [m], shank [m]): the figures of /work/shared/robots (README table and
# leg_facts.json of each robot).
FIGURES: dict[str, tuple[float, float, float]] = {
    "bez": (2.99, 0.089, 0.0866),
    "chape": (3.39, 0.093, 0.093),
    "darwin_op2": (3.107, 0.093, 0.093),
}
ROBOTS = tuple(FIGURES)
MASS_TOLERANCE = 0.03
"""Relative tolerance of the total mass."""
LENGTH_TOLERANCE = 0.002
"""[m] Tolerance of the thigh and shank lengths."""
STAND_SECONDS = 5.0
STAND_HEIGHT_FRACTION = 0.8
"""The trunk must stay above this share of ``standing_trunk_height`` while standing."""
TILT_LIMIT = 0.3
"""[rad] Largest |roll| and |pitch| of the trunk while standing."""
WALK_SECONDS = 10.0
WOLFGANG_SPEED = 0.15
"""[m/s] Wolfgang's forward speed in tests/evaluation/test_walking.py; scaled by height / 0.83 m."""
WALK_MIN_FRACTION = 0.75
"""Share of the commanded distance a 10 s walk must cover."""

HIP_PITCH, KNEE, ANKLE_PITCH = 2, 3, 4
"""Indices of the pitch joints in a leg chain (hip yaw, roll, pitch, knee, ankle pitch, roll)."""


def _roll_pitch(rotation: np.ndarray) -> tuple[float, float]:
    return (
        math.atan2(rotation[2, 1], rotation[2, 2]),
        math.asin(float(np.clip(-rotation[2, 0], -1.0, 1.0))),
    )


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_total_mass_matches_the_figure(robot_name: str) -> None:
    model = load_robot(robot_name).make_model()
    mass = float(model.body_subtreemass[0])
    assert mass == pytest.approx(FIGURES[robot_name][0], rel=MASS_TOLERANCE)


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_thigh_and_shank_lengths_at_q0(robot_name: str) -> None:
    """Hip pitch -> knee and knee -> ankle pitch distances between the compiled joint anchors."""
    robot = load_robot(robot_name)
    model = robot.make_model()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    _, thigh, shank = FIGURES[robot_name]
    for side in SIDES:
        chain = robot.leg_joints[side]
        anchor = {i: data.xanchor[model.joint(chain[i]).id] for i in (HIP_PITCH, KNEE, ANKLE_PITCH)}
        assert np.linalg.norm(anchor[KNEE] - anchor[HIP_PITCH]) == pytest.approx(
            thigh, abs=LENGTH_TOLERANCE
        )
        assert np.linalg.norm(anchor[ANKLE_PITCH] - anchor[KNEE]) == pytest.approx(
            shank, abs=LENGTH_TOLERANCE
        )


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_sensors_sites_and_servos(robot_name: str) -> None:
    robot = load_robot(robot_name)
    model = robot.make_model()
    sensors = {model.sensor(i).name for i in range(model.nsensor)}
    assert {"imu_quat", "imu_gyro", "imu_acc"} <= sensors
    for side in SIDES:
        assert set(robot.pressure_sensors[side]) <= sensors
        assert len(robot.pressure_sensors[side]) == len(PRESSURE_CORNERS)
        model.site(robot.sole_sites[side])
    model.site(robot.imu_site)
    model.camera("track")
    model.key("stand")
    assert model.opt.timestep == pytest.approx(0.002)
    # Position servos on every joint but the root, force limited, kp in 10-45 N m/rad.
    assert model.nu == model.njnt - 1
    assert np.all(model.actuator_forcelimited == 1)
    assert np.all((model.actuator_gainprm[:, 0] >= 10) & (model.actuator_gainprm[:, 0] <= 45))
    assert np.all(model.actuator_forcerange[:, 1] <= 3.1 + 1e-9)
    assert np.all(model.actuator_user[:, 0] > 0)


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_stand_keyframe_is_the_ik_seed_at_the_standing_height(robot_name: str) -> None:
    robot = load_robot(robot_name)
    model = robot.make_spec().compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stand").id)
    for joint, angle in {**robot.ik_seed, **robot.arm_pose}.items():
        assert data.qpos[model.jnt_qposadr[model.joint(joint).id]] == pytest.approx(angle, abs=1e-3)
    mujoco.mj_kinematics(model, data)
    trunk_z = data.xpos[model.body(robot.trunk_body).id][2]
    for side in SIDES:
        site = model.site(robot.sole_sites[side]).id
        assert trunk_z - data.site_xpos[site][2] == pytest.approx(
            robot.standing_trunk_height, abs=1e-3
        )
        # soles flat
        assert data.site_xmat[site].reshape(3, 3)[2, 2] == pytest.approx(1.0, abs=1e-4)


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_stands_5s_on_the_grass_holding_the_ik_seed(robot_name: str) -> None:
    robot = load_robot(robot_name)
    model = robot.make_model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stand").id)
    mujoco.mj_kinematics(model, data)
    soles = [model.site(robot.sole_sites[side]).id for side in SIDES]
    data.qpos[2] -= float(np.mean(data.site_xpos[soles, 2]))  # soles on the floor surface
    pose = {**robot.arm_pose, **robot.ik_seed}
    data.ctrl[:] = [pose[joint] for joint in robot.actuator_joints]
    mujoco.mj_forward(model, data)
    trunk = model.body(robot.trunk_body).id
    for _ in range(round(STAND_SECONDS / model.opt.timestep)):
        mujoco.mj_step(model, data)
        assert data.xpos[trunk][2] > STAND_HEIGHT_FRACTION * robot.standing_trunk_height
        roll, pitch = _roll_pitch(data.xmat[trunk].reshape(3, 3))
        assert abs(roll) < TILT_LIMIT and abs(pitch) < TILT_LIMIT


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_walks_forward_10s_with_its_defaults(robot_name: str) -> None:
    robot = load_robot(robot_name)
    vx = WOLFGANG_SPEED * robot.height / 0.83
    report = run_walk(robot_name, None, (vx, 0.0, 0.0), WALK_SECONDS)
    assert not report.fell
    assert report.sim_time == pytest.approx(WALK_SECONDS)
    commanded = vx * WALK_SECONDS
    assert report.displacement[0] / commanded >= WALK_MIN_FRACTION, (
        f"covered {report.displacement[0]:.3f} of {commanded:.3f} m"
    )
