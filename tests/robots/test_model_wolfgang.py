"""The project's own MJCF of the Wolfgang-OP: structure, figures, sensors and standing.

The model is the MJCF as ``qwalk.robots`` builds it (with the servo figures of ``robot.yaml``)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from qwalk.robots import load_robot

MODEL_DIR = Path(__file__).resolve().parents[2] / "models" / "wolfgang"
MODEL_XML = MODEL_DIR / "wolfgang.xml"

LEG_JOINTS = [
    f"{s}{j}"
    for s in "LR"
    for j in ("HipYaw", "HipRoll", "HipPitch", "Knee", "AnklePitch", "AnkleRoll")
]
OTHER_JOINTS = [f"{s}{j}" for s in "LR" for j in ("ShoulderPitch", "ShoulderRoll", "Elbow")] + [
    "HeadPan",
    "HeadTilt",
]
# servo stall torque [N m] and no-load speed [rad/s] by joint, from the PROTO maxTorque/maxVelocity
SPEED = {
    **{j: 5.76 for j in LEG_JOINTS},
    "LKnee": 3.87,
    "RKnee": 3.87,
    **{j: 8.17 for j in OTHER_JOINTS},
}
FORCE = {
    **{f"{s}{j}": 10.0 for s in "LR" for j in ("HipYaw", "HipRoll", "HipPitch")},
    **{f"{s}{j}": 10.0 for s in "LR" for j in ("AnklePitch", "AnkleRoll")},
    "LKnee": 12.9,
    "RKnee": 12.9,
    **{j: 7.3 for j in OTHER_JOINTS},
}
CORNERS = {
    "lf": (1, 1),
    "lb": (-1, 1),
    "rf": (1, -1),
    "rb": (-1, -1),
}  # signs of x, y in sole frame
PRESSURE = [f"{f}_pressure_{c}" for f in "lr" for c in ("lf", "lb", "rf", "rb")]


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return load_robot("wolfgang").make_spec().compile()


@pytest.fixture(scope="module")
def data_q0(model: mujoco.MjModel) -> mujoco.MjData:
    data = mujoco.MjData(model)
    data.qpos[:] = 0.0
    data.qpos[3] = 1.0
    mujoco.mj_forward(model, data)
    return data


def _line_distance(p1, a1, p2, a2) -> float:
    """Distance between the lines p1 + t a1 and p2 + s a2."""
    n = np.cross(a1, a2)
    if np.linalg.norm(n) < 1e-9:  # parallel
        return float(np.linalg.norm(np.cross(p2 - p1, a1)) / np.linalg.norm(a1))
    return float(abs(np.dot(p2 - p1, n)) / np.linalg.norm(n))


def _axis(model, data, name):
    jid = model.joint(name).id
    return data.xanchor[jid].copy(), data.xaxis[jid].copy()


def test_joints(model):
    types = [model.jnt_type[i] for i in range(model.njnt)]
    assert types.count(mujoco.mjtJoint.mjJNT_FREE) == 1
    assert types.count(mujoco.mjtJoint.mjJNT_HINGE) == 20
    assert model.njnt == 21
    assert model.joint("root").type == mujoco.mjtJoint.mjJNT_FREE
    assert model.body(int(model.joint("root").bodyid[0])).name == "trunk"
    for name in LEG_JOINTS + OTHER_JOINTS:
        j = model.joint(name)
        assert j.type == mujoco.mjtJoint.mjJNT_HINGE
        assert j.limited and j.range[0] < j.range[1]


def test_actuators(model):
    assert model.nu == 20
    for name, force in FORCE.items():
        a = model.actuator(name)
        assert model.joint(int(a.trnid[0])).name == name
        assert a.forcerange == pytest.approx([-force, force])
        assert a.user[0] == pytest.approx(SPEED[name])
        assert model.joint(name).damping[0] == pytest.approx(force / SPEED[name])
        assert a.ctrlrange == pytest.approx(model.joint(name).range)
        kp = a.gainprm[0]
        assert 20.0 <= kp <= 60.0
        assert a.biasprm[1] == pytest.approx(-kp)  # position servo


def test_the_mjcf_carries_no_servo_figures():
    # robot.yaml is the single source of stall torques and speeds.
    spec = mujoco.MjSpec.from_file(str(MODEL_XML))
    assert all(joint.damping[0] == 0.0 for joint in spec.joints)
    assert all(a.forcelimited != mujoco.mjtLimited.mjLIMITED_TRUE for a in spec.actuators)
    assert spec.nuser_actuator in (0, -1)


def test_mass(model):
    total = float(np.sum(model.body_mass))
    assert total == pytest.approx(6.12, rel=0.03)


def test_leg_lengths(model, data_q0):
    for s in "LR":
        hip, ax_h = _axis(model, data_q0, f"{s}HipPitch")
        knee, ax_k = _axis(model, data_q0, f"{s}Knee")
        ankle, ax_a = _axis(model, data_q0, f"{s}AnklePitch")
        assert _line_distance(hip, ax_h, knee, ax_k) == pytest.approx(0.1688, abs=0.002)
        assert _line_distance(knee, ax_k, ankle, ax_a) == pytest.approx(0.170, abs=0.002)


def test_hip_axes_do_not_intersect(model, data_q0):
    for s in "LR":
        yaw, ax_y = _axis(model, data_q0, f"{s}HipYaw")
        pitch, ax_p = _axis(model, data_q0, f"{s}HipPitch")
        assert _line_distance(yaw, ax_y, pitch, ax_p) == pytest.approx(0.0231, abs=0.001)


def test_sites_at_q0(model, data_q0):
    root = data_q0.body("trunk").xpos
    for site in ("l_sole", "r_sole"):
        rel = data_q0.site(site).xpos - root
        assert rel[2] == pytest.approx(-0.42, abs=0.003)
    assert data_q0.site("l_sole").xpos[1] > 0 > data_q0.site("r_sole").xpos[1]
    assert data_q0.site("imu").xpos[2] - root[2] > 0.1  # the IMU sits in the trunk
    assert model.site("imu").bodyid == model.body("trunk").id


def test_sensors(model):
    def sensor(name):
        return model.sensor(name)

    assert sensor("imu_quat").type == mujoco.mjtSensor.mjSENS_FRAMEQUAT
    assert sensor("imu_quat").objtype == mujoco.mjtObj.mjOBJ_SITE
    assert model.site(int(sensor("imu_quat").objid[0])).name == "imu"
    assert sensor("imu_gyro").type == mujoco.mjtSensor.mjSENS_GYRO
    assert sensor("imu_acc").type == mujoco.mjtSensor.mjSENS_ACCELEROMETER
    for name in ("imu_gyro", "imu_acc"):
        assert model.site(int(sensor(name).objid[0])).name == "imu"
    for name in PRESSURE:
        assert sensor(name).type == mujoco.mjtSensor.mjSENS_TOUCH


def test_pressure_sites_at_foot_corners(model, data_q0):
    for foot in "lr":
        sole = data_q0.site(f"{foot}_sole")
        rot = sole.xmat.reshape(3, 3)
        for corner, (sx, sy) in CORNERS.items():
            site = data_q0.site(f"{foot}_pressure_{corner}")
            local = rot.T @ (site.xpos - sole.xpos)  # in the sole frame
            assert np.sign(local[0]) == sx and np.sign(local[1]) == sy
            assert abs(local[0]) > 0.08 and abs(local[1]) > 0.03
            assert abs(local[2]) < 0.005  # on the sole plane


def test_collision_convention(model):
    for g in range(model.ngeom):
        name = model.geom(g).name
        if name in ("l_foot", "r_foot"):
            assert (model.geom_contype[g], model.geom_conaffinity[g]) == (1, 1)
            assert model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX
        elif model.geom_contype[g] or model.geom_conaffinity[g]:
            assert (model.geom_contype[g], model.geom_conaffinity[g]) == (2, 0), name
        assert int(model.geom_type[g]) in (
            mujoco.mjtGeom.mjGEOM_BOX,
            mujoco.mjtGeom.mjGEOM_CAPSULE,
            mujoco.mjtGeom.mjGEOM_CYLINDER,
            mujoco.mjtGeom.mjGEOM_SPHERE,
        ), name
    assert not any(model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE for g in range(model.ngeom))
    # foot box: 0.199 x 0.106, bottom face on the sole plane
    for foot in "lr":
        size = model.geom(f"{foot}_foot").size
        assert 2 * size[:2] == pytest.approx([0.199, 0.106], abs=1e-3)


def test_stand_keyframe_knees_forward(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stand").id)
    mujoco.mj_forward(model, data)
    for s in "LR":
        hip = data.xanchor[model.joint(f"{s}HipPitch").id]
        knee = data.xanchor[model.joint(f"{s}Knee").id]
        ankle = data.xanchor[model.joint(f"{s}AnklePitch").id]
        t = (knee[2] - hip[2]) / (ankle[2] - hip[2])
        assert knee[0] > hip[0] + t * (ankle[0] - hip[0]) + 0.01  # knee ahead of hip-ankle line
    for site in ("l_sole", "r_sole"):
        assert data.site(site).xmat.reshape(3, 3)[:, 2] == pytest.approx([0, 0, 1], abs=1e-3)
        assert data.site(site).xpos[2] == pytest.approx(0.0, abs=1e-3)


def _roll_pitch(quat) -> tuple[float, float]:
    w, x, y, z = quat
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    return float(roll), float(pitch)


def test_stands_on_plane_with_own_servos():
    spec = load_robot("wolfgang").make_spec()
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[5.0, 5.0, 0.1],
        contype=1,
        conaffinity=3,
    )
    spec.option.timestep = 0.002
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stand").id)
    trunk = model.body("trunk").id
    for _ in range(int(3.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        roll, pitch = _roll_pitch(data.xquat[trunk])
        assert data.xpos[trunk][2] > 0.3
        assert abs(roll) < 0.3 and abs(pitch) < 0.3
    # both feet carry the weight: the eight pressure sensors sum to about m g
    pressure = np.concatenate([data.sensor(n).data for n in PRESSURE])
    weight = float(np.sum(model.body_mass)) * 9.81
    assert np.sum(pressure) == pytest.approx(weight, rel=0.15)
    assert np.sum(pressure[:4]) > 0.25 * weight and np.sum(pressure[4:]) > 0.25 * weight
    # the accelerometer reads gravity
    assert np.linalg.norm(data.sensor("imu_acc").data) == pytest.approx(9.81, rel=0.05)
