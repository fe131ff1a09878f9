"""Built-in models NUgus, RFC2016 and NAO (issue 7): mass, leg lengths, sensors, standing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from qwalk.robots import load_robot

# name -> (mass [kg], thigh [m], shank [m]) of the source figures (models/<name>/README.md).
# NUgus: the PROTO's hip-pitch -> knee -> ankle-pitch distances (0.2002 / 0.2002 m, the NUbots
# 0.2 / 0.2 m legs); see the README for why that is not the 0.214 of the reference table.
FIGURES = {
    "nugus": (7.17, 0.200, 0.200),
    "rfc2016": (4.75, 0.173, 0.173),
    "nao": (4.78, 0.100, 0.103),
}
ROBOTS = tuple(FIGURES)
STAND_SECONDS = 5.0


def _leg_anchors(model: mujoco.MjModel, data: mujoco.MjData, joints: tuple[str, ...]) -> list:
    return [data.xanchor[model.joint(name).id].copy() for name in joints]


def _roll_pitch(quat: np.ndarray) -> tuple[float, float]:
    w, x, y, z = quat
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    return float(roll), float(pitch)


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    return load_robot(request.param)


def test_mass_within_3_percent(robot) -> None:
    model = robot.make_model()
    mass = mujoco.mj_getTotalmass(model)
    assert mass == pytest.approx(FIGURES[robot.name][0], rel=0.03)


def test_thigh_and_shank_within_2_mm(robot) -> None:
    """Hip pitch -> knee -> ankle pitch joint anchors of the compiled model at q = 0."""
    model = robot.make_model()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    _, thigh, shank = FIGURES[robot.name]
    for side in ("left", "right"):
        hip_pitch, knee, ankle = _leg_anchors(model, data, robot.leg_joints[side][2:5])
        assert np.linalg.norm(knee - hip_pitch) == pytest.approx(thigh, abs=0.002)
        assert np.linalg.norm(ankle - knee) == pytest.approx(shank, abs=0.002)


def test_sensors_sites_and_keyframe(robot) -> None:
    model = robot.make_model()
    names = {model.sensor(i).name for i in range(model.nsensor)}
    assert {"imu_quat", "imu_gyro", "imu_acc"} <= names
    for side in ("left", "right"):
        assert set(robot.pressure_sensors[side]) <= names
    model.site(robot.imu_site)
    model.camera("track")
    key = model.key("stand")
    for joint, angle in {**robot.ik_seed, **robot.arm_pose}.items():
        assert key.qpos[model.jnt_qposadr[model.joint(joint).id]] == pytest.approx(angle, abs=1e-3)
    assert model.nu == len(robot.actuator_joints)
    assert np.all(model.actuator_gainprm[:, 0] >= 10.0)
    assert np.all(model.actuator_gainprm[:, 0] <= 60.0)


def test_standing_trunk_height_matches_keyframe(robot) -> None:
    """Forward kinematics of ik_seed + arm_pose: trunk origin above the (flat) soles."""
    model = robot.make_model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stand").id)
    mujoco.mj_kinematics(model, data)
    trunk_z = data.xpos[model.body(robot.trunk_body).id][2]
    for side in ("left", "right"):
        site = model.site(robot.sole_sites[side]).id
        sole_z = data.site_xpos[site][2]
        assert trunk_z - sole_z == pytest.approx(robot.standing_trunk_height, abs=1e-3)
        assert data.site_xmat[site][8] == pytest.approx(1.0, abs=1e-4)  # sole flat


def test_stands_five_seconds_on_grass(robot) -> None:
    model = robot.make_model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stand").id)
    mujoco.mj_kinematics(model, data)
    data.qpos[2] -= min(
        data.site_xpos[model.site(robot.sole_sites[side]).id][2] for side in ("left", "right")
    )
    pose = {**robot.ik_seed, **robot.arm_pose}
    data.ctrl[:] = [pose[joint] for joint in robot.actuator_joints]
    coupled = robot.name == "nao"
    if coupled:
        left = model.jnt_qposadr[model.joint("LHipYawPitch").id]
        right = model.jnt_qposadr[model.joint("RHipYawPitch").id]
    lowest = 0.8 * robot.standing_trunk_height
    for _ in range(round(STAND_SECONDS / model.opt.timestep)):
        mujoco.mj_step(model, data)
        roll, pitch = _roll_pitch(data.qpos[3:7])
        assert data.qpos[2] > lowest
        assert abs(roll) < 0.3 and abs(pitch) < 0.3
        if coupled:
            assert abs(data.qpos[left] - data.qpos[right]) < 1e-3


def test_nao_hip_yaw_pitch_is_one_coupled_joint() -> None:
    """The two HipYawPitch joints stay equal even when their servos are told different angles."""
    robot = load_robot("nao")
    model = robot.make_model()
    eq = model.equality("hip_yaw_pitch_coupling")
    assert model.eq_type[eq.id] == mujoco.mjtEq.mjEQ_JOINT
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stand").id)
    data.qpos[2] += 0.5  # in the air
    pose = {**robot.ik_seed, **robot.arm_pose}
    data.ctrl[:] = [pose[joint] for joint in robot.actuator_joints]
    actuators = list(robot.actuator_joints)
    data.ctrl[actuators.index("LHipYawPitch")] = -0.2
    data.ctrl[actuators.index("RHipYawPitch")] = 0.0
    model.opt.gravity[:] = 0.0
    for _ in range(500):
        mujoco.mj_step(model, data)
    left = data.qpos[model.jnt_qposadr[model.joint("LHipYawPitch").id]]
    right = data.qpos[model.jnt_qposadr[model.joint("RHipYawPitch").id]]
    assert left == pytest.approx(right, abs=1e-3)
    assert left == pytest.approx(-0.1, abs=0.02)  # the two half-motors meet halfway


@pytest.mark.parametrize("name", ["nugus", "rfc2016"])
def test_walks_forward_ten_seconds_with_defaults(name: str) -> None:
    from qwalk.evaluation import run_walk

    report = run_walk(name, None, (0.1, 0.0, 0.0), 10.0)
    assert not report.fell
    assert report.sim_time == pytest.approx(10.0, abs=0.05)
    assert report.mean_velocity[0] > 0.05
    assert abs(report.yaw) < 0.3
