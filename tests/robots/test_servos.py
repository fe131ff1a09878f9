"""Tests of qwalk.robots.servos: the servo model of every built-in robot, its envelope in MuJoCo
(no-load speed, stall torque, linear fall in between), the control delay, and bad robot.yaml
servo figures (one line, exit 2)."""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pytest
import yaml

from qwalk.cli.main import main
from qwalk.errors import RobotError
from qwalk.robots import (
    CONTROL_PERIOD,
    Robot,
    ServoSpec,
    fill_control_history,
    list_robots,
    load_robot,
    models_dir,
)
from qwalk.terrain import GRASS

SPEED_TOLERANCE = 0.05
"""Relative: a saturated servo runs within 5 % of its no-load speed."""
WOLFGANG_JOINTS = {"LKnee": "XH540-W270", "LHipPitch": "MX-106"}
LOW = {"LKnee": -0.15, "LHipPitch": -0.7}
"""[rad] Start angles near the lower limit: room to reach full speed towards the upper one."""
MIDDLE = {"LKnee": 1.3, "LHipPitch": 1.0}
"""[rad] Start angles with room either way (a load may back-drive the servo)."""
RUN_SECONDS = 0.4
"""[s] Long enough for the hip's ~60 ms time constant; the mean of the last 0.1 s is steady."""


@pytest.fixture(scope="module")
def wolfgang() -> Robot:
    return load_robot("wolfgang")


def in_the_air(robot: Robot) -> mujoco.MjModel:
    """``robot`` with its trunk fixed to the world, no gravity, no floor."""
    spec = robot.make_spec()
    for joint in list(spec.body(robot.trunk_body).joints):
        spec.delete(joint)
    for key in list(spec.keys):
        spec.delete(key)
    spec.option.gravity = [0.0, 0.0, 0.0]
    return spec.compile()


def drive(
    model: mujoco.MjModel, joint: str, start: float, *, load: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Drive ``joint`` from ``start`` [rad] towards its upper limit against a constant opposing
    ``load`` [N m] for :data:`RUN_SECONDS`, every other joint held at 0; (joint speed [rad/s],
    actuator force [N m]) per physics step."""
    data = mujoco.MjData(model)
    joint_id = model.joint(joint).id
    actuator = model.actuator(joint).id
    dof, adr = model.jnt_dofadr[joint_id], model.jnt_qposadr[joint_id]
    data.qpos[adr] = start
    data.ctrl[actuator] = model.jnt_range[joint_id, 1]
    data.qfrc_applied[dof] = -load
    speeds, forces = [], []
    for _ in range(round(RUN_SECONDS / model.opt.timestep)):
        mujoco.mj_step(model, data)
        speeds.append(data.qvel[dof])
        forces.append(data.actuator_force[actuator])
    return np.array(speeds), np.array(forces)


def steady(values: np.ndarray, model: mujoco.MjModel) -> float:
    """Mean over the last 0.1 s of a run."""
    return float(np.mean(values[-round(0.1 / model.opt.timestep) :]))


# --- the model of every built-in robot --------------------------------------------------------


@pytest.mark.parametrize("name", list_robots())
def test_every_actuated_joint_gets_its_servo(name: str) -> None:
    robot = load_robot(name)
    servos = robot.servos
    assert servos is not None, "every built-in robot has a servos section"
    assert set(servos.joints) == set(robot.actuator_joints)
    assert robot.control_delay == 0
    model = robot.make_model()
    assert model.nuser_actuator >= 1
    for joint in robot.actuator_joints:
        servo = servos.servo(joint)
        scale = servos.supply_voltage / servo.voltage
        actuator = model.actuator(robot.actuator_joints.index(joint))
        torque = servo.stall_torque * scale
        assert actuator.forcerange == pytest.approx([-torque, torque])
        assert model.dof_damping[model.joint(joint).dofadr[0]] == pytest.approx(
            servo.stall_torque / servo.no_load_speed
        )
        assert actuator.user[0] == pytest.approx(servo.no_load_speed * scale)
        assert robot.rated_speeds[joint] == pytest.approx(servo.no_load_speed * scale)
        assert servo.source


def test_wolfgang_figures_are_the_proto_ones(wolfgang: Robot) -> None:
    servos = wolfgang.servos
    assert servos is not None and servos.supply_voltage == 14.8
    knee = servos.servo("LKnee")
    assert (knee.name, knee.stall_torque, knee.no_load_speed) == ("XH540-W270", 12.9, 3.87)
    assert knee.damping == pytest.approx(3.333, abs=1e-3)  # was 1.7: the knee ran 7.6 rad/s
    assert servos.servo("LHipPitch").damping == pytest.approx(10.0 / 5.76)
    assert servos.servo("LElbow").damping == pytest.approx(7.3 / 8.17)


def test_op3_keeps_its_torque_and_gets_the_xm430_speed() -> None:
    robot = load_robot("op3")
    model = robot.make_model()
    knee = model.actuator(robot.actuator_joints.index("l_knee"))
    assert knee.forcerange == pytest.approx([-5.0, 5.0])
    assert robot.rated_speeds["l_knee"] == pytest.approx(4.82)
    assert model.dof_damping[model.joint("l_knee").dofadr[0]] == pytest.approx(5.0 / 4.82)


def test_supply_voltage_scales_torque_and_speed_not_damping(tmp_path: Path) -> None:
    folder = copy_wolfgang(tmp_path, lambda meta: meta["servos"].update(supply_voltage=12.0))
    robot = load_robot(folder)
    model = robot.make_model()
    assert model.actuator("LKnee").forcerange[1] == pytest.approx(12.9 * 12.0 / 14.8)
    assert robot.rated_speeds["LKnee"] == pytest.approx(3.87 * 12.0 / 14.8)
    assert model.dof_damping[model.joint("LKnee").dofadr[0]] == pytest.approx(12.9 / 3.87)


def test_servo_spec_validates() -> None:
    spec = ServoSpec(name="X", stall_torque=2.0, no_load_speed=4.0, voltage=12.0, source="s")
    assert (spec.damping, spec.torque_at(6.0), spec.speed_at(6.0)) == (0.5, 1.0, 2.0)
    with pytest.raises(RobotError, match=r"^servo type 'X': no_load_speed must be > 0, got nan$"):
        dataclasses.replace(spec, no_load_speed=float("nan"))


# --- the envelope in MuJoCo -------------------------------------------------------------------


@pytest.mark.parametrize("joint", sorted(WOLFGANG_JOINTS))
def test_a_free_servo_saturates_at_its_no_load_speed(wolfgang: Robot, joint: str) -> None:
    model = in_the_air(wolfgang)
    speeds, forces = drive(model, joint, LOW[joint])
    rated = wolfgang.rated_speeds[joint]
    assert wolfgang.servos is not None
    assert wolfgang.servos.joints[joint] == WOLFGANG_JOINTS[joint]
    assert steady(speeds, model) == pytest.approx(rated, rel=SPEED_TOLERANCE)
    assert speeds.max() <= (1.0 + SPEED_TOLERANCE) * rated
    assert speeds.max() >= (1.0 - SPEED_TOLERANCE) * rated
    stall = model.actuator(joint).forcerange[1]
    assert steady(forces, model) == pytest.approx(stall), "the servo is saturated throughout"


@pytest.mark.parametrize("joint", sorted(WOLFGANG_JOINTS))
def test_torque_falls_linearly_with_speed(wolfgang: Robot, joint: str) -> None:
    model = in_the_air(wolfgang)
    stall = float(model.actuator(joint).forcerange[1])
    rated = wolfgang.rated_speeds[joint]
    half, _ = drive(model, joint, MIDDLE[joint], load=0.5 * stall)
    assert steady(half, model) == pytest.approx(0.5 * rated, rel=2 * SPEED_TOLERANCE)


@pytest.mark.parametrize("joint", sorted(WOLFGANG_JOINTS))
def test_held_against_a_load_it_saturates_at_its_stall_torque(wolfgang: Robot, joint: str) -> None:
    model = in_the_air(wolfgang)
    stall = float(model.actuator(joint).forcerange[1])
    rated = wolfgang.rated_speeds[joint]
    # A load above the stall torque back-drives the servo: its torque stays at the stall torque,
    # and the back-EMF brakes (speed -(load - stall) / damping).
    speeds, forces = drive(model, joint, MIDDLE[joint], load=1.2 * stall)
    assert steady(forces, model) == pytest.approx(stall)
    assert steady(speeds, model) == pytest.approx(-0.2 * rated, rel=0.25)
    # Exactly at the stall torque it holds still.
    speeds, forces = drive(model, joint, MIDDLE[joint], load=stall)
    assert abs(steady(speeds, model)) < 0.01 * rated
    assert steady(forces, model) == pytest.approx(stall)


# --- control delay ----------------------------------------------------------------------------


def knee_response(robot: Robot) -> np.ndarray:
    """Knee angle [rad] per physics step after its target steps by 0.5 rad at t = 0."""
    model = in_the_air(robot)
    data = mujoco.MjData(model)
    knee = model.jnt_qposadr[model.joint("LKnee").id]
    data.qpos[knee] = MIDDLE["LKnee"]
    data.ctrl[model.actuator("LKnee").id] = MIDDLE["LKnee"]
    fill_control_history(model, data)
    data.ctrl[model.actuator("LKnee").id] = MIDDLE["LKnee"] + 0.5
    angles = []
    for _ in range(50):
        mujoco.mj_step(model, data)
        angles.append(data.qpos[knee])
    return np.array(angles)


def test_a_delay_of_one_tick_shifts_the_servo_response_by_8_ms(
    wolfgang: Robot, tmp_path: Path
) -> None:
    delayed = load_robot(copy_wolfgang(tmp_path, lambda meta: meta.update(control_delay=1)))
    assert delayed.control_delay == 1
    now, late = knee_response(wolfgang), knee_response(delayed)
    shift = round(CONTROL_PERIOD / 0.002)
    assert np.all(late[:shift] == pytest.approx(MIDDLE["LKnee"]))
    assert late[shift:] == pytest.approx(now[:-shift], abs=1e-9)
    assert now[shift] > MIDDLE["LKnee"] + 1e-3


def test_the_env_starts_a_delayed_servo_at_its_standing_target(tmp_path: Path) -> None:
    from qwalk.envs import QuinticWalkEnv

    delayed = load_robot(copy_wolfgang(tmp_path, lambda meta: meta.update(control_delay=1)))
    env = QuinticWalkEnv(delayed)
    env.reset(seed=0)
    model, data = env.model, env.data
    knee = model.actuator("LKnee").id
    seen = mujoco.mj_readCtrl(model, data, knee, data.time - CONTROL_PERIOD, np.zeros((1, 1)), 0)
    assert data.ctrl[knee] > 0.5  # the standing pose bends the knee
    assert float(np.ravel(seen)[0]) == pytest.approx(data.ctrl[knee])
    env.close()


def test_the_delay_history_fits_a_finer_timestep(tmp_path: Path) -> None:
    delayed = load_robot(copy_wolfgang(tmp_path, lambda meta: meta.update(control_delay=2)))
    fine = delayed.make_model(dataclasses.replace(GRASS, timestep=0.001))
    assert np.all(fine.actuator_delay == pytest.approx(2 * CONTROL_PERIOD))
    assert np.all(fine.actuator_history[:, 0] >= 2 * CONTROL_PERIOD / 0.001)


# --- bad input --------------------------------------------------------------------------------


def copy_wolfgang(tmp_path: Path, edit: Any) -> Path:
    """A copy of the Wolfgang folder in ``tmp_path`` with ``edit(meta)`` applied to robot.yaml."""
    folder = tmp_path / "wolfgang"
    folder.mkdir(exist_ok=True)
    shutil.copy(models_dir() / "wolfgang" / "wolfgang.xml", folder)
    meta = yaml.safe_load((models_dir() / "wolfgang" / "robot.yaml").read_text())
    edit(meta)
    (folder / "robot.yaml").write_text(yaml.safe_dump(meta, sort_keys=False))
    return folder


def _type(name: str, **figures: Any) -> Any:
    return lambda meta: meta["servos"]["types"][name].update(figures)


def _drop(name: str, key: str) -> Any:
    return lambda meta: meta["servos"]["types"][name].pop(key)


def _add_joint(kind: str, joint: str) -> Any:
    return lambda meta: meta["servos"]["joints"][kind].append(joint)


def _add_type(meta: dict[str, Any]) -> None:
    meta["servos"]["types"]["MX-28"] = dict(
        stall_torque=3.1, no_load_speed=7.02, voltage=14.8, source="datasheet"
    )


BAD_SERVOS = {
    "missing figure": (
        _drop("MX-106", "no_load_speed"),
        "servo type 'MX-106': missing ['no_load_speed'] "
        "(keys: stall_torque, no_load_speed, voltage, source)",
    ),
    "negative torque": (
        _type("XH540-W270", stall_torque=-12.9),
        "servo type 'XH540-W270': stall_torque must be > 0, got -12.9",
    ),
    "zero speed": (
        _type("MX-64", no_load_speed=0),
        "servo type 'MX-64': no_load_speed must be > 0, got 0.0",
    ),
    "not a number": (
        _type("MX-64", stall_torque="strong"),
        "servo type 'MX-64': stall_torque must be a number, got 'strong'",
    ),
    "zero voltage": (
        _type("MX-106", voltage=0.0),
        "servo type 'MX-106': voltage must be > 0, got 0.0",
    ),
    "negative supply": (
        lambda meta: meta["servos"].update(supply_voltage=-14.8),
        "servos: supply_voltage must be > 0, got -14.8",
    ),
    "joint in two types": (
        _add_joint("MX-106", "LKnee"),
        "servos: joint 'LKnee' is in two types ('MX-106' and 'XH540-W270')",
    ),
    "type without joints": (_add_type, "servo type 'MX-28' has no joints"),
    "unknown type": (
        lambda meta: meta["servos"]["joints"].update({"MX-28": ["Neck"]}),
        "servos: joint 'Neck' uses the unknown type 'MX-28' (types: MX-106, XH540-W270, MX-64)",
    ),
    "not an actuated joint": (
        _add_joint("MX-64", "Neck"),
        "servo type 'MX-64': joint 'Neck' is not an actuated joint (actuated: ",
    ),
    "missing section key": (
        lambda meta: meta["servos"].pop("joints"),
        "servos: missing keys ['joints'], unknown keys [] (keys: supply_voltage, types, joints)",
    ),
    "fractional delay": (
        lambda meta: meta.update(control_delay=0.5),
        "control_delay must be a whole number of 8 ms ticks >= 0, got 0.5",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_SERVOS))
def test_bad_servo_figures_are_one_line_and_exit_2(
    case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    edit, problem = BAD_SERVOS[case]
    folder = copy_wolfgang(tmp_path, edit)
    assert main(["walk", "--robot", str(folder), "--seconds", "0.1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert err.startswith(f"qwalk: error: robot 'wolfgang': {problem}"), err
