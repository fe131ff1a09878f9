"""Perturbed models: what each setting changes in the compiled model, seeds, ranges, robot.yaml."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import mujoco
import numpy as np
import pytest

from qwalk.errors import RobotError
from qwalk.evaluation import ProtocolConfig
from qwalk.evaluation.runner import TrialRunner
from qwalk.robots import load_robot, models_dir
from qwalk.robots.perturb import ImuError, ModelPerturbation, Perturbation, parse_perturbation

WOLFGANG = load_robot("wolfgang")
NOMINAL = WOLFGANG.make_model()
JOINT = "LKnee"


def _actuator(model: mujoco.MjModel, joint: str) -> int:
    joint_id = model.joint(joint).id
    return int(np.flatnonzero(model.actuator_trnid[:, 0] == joint_id)[0])


def test_each_setting_changes_the_compiled_model_as_documented() -> None:
    perturbation = Perturbation(
        seed=0,
        mass_scale={"trunk": 1.1, "l_hip_1": 0.9},
        trunk_com_offset=(0.01, -0.005, 0.0),
        payload_share=0.02,
        friction=0.7,
        stall_torque_scale={JOINT: 0.8},
        no_load_speed_scale={JOINT: 0.9},
        kp_scale={JOINT: 1.2},
        latency_ticks=1,
        max_latency_ticks=2,
        joint_offset={JOINT: 0.01},
    )
    model = perturbation.apply(WOLFGANG)
    trunk, hip = NOMINAL.body("trunk").id, NOMINAL.body("l_hip_1").id
    payload = 0.02 * NOMINAL.body_subtreemass[0]
    assert model.body_mass[trunk] == pytest.approx(1.1 * NOMINAL.body_mass[trunk] + payload)
    assert model.body_inertia[trunk] == pytest.approx(1.1 * NOMINAL.body_inertia[trunk])
    assert model.body_ipos[trunk] == pytest.approx(NOMINAL.body_ipos[trunk] + [0.01, -0.005, 0])
    assert model.body_mass[hip] == pytest.approx(0.9 * NOMINAL.body_mass[hip])
    assert model.body_inertia[hip] == pytest.approx(0.9 * NOMINAL.body_inertia[hip])
    floor = NOMINAL.geom("floor").id
    assert model.geom_friction[floor] == pytest.approx([0.7, *NOMINAL.geom_friction[floor, 1:]])
    act, dof = _actuator(NOMINAL, JOINT), NOMINAL.joint(JOINT).dofadr[0]
    assert model.actuator_forcerange[act] == pytest.approx(0.8 * NOMINAL.actuator_forcerange[act])
    assert model.dof_damping[dof] == pytest.approx(NOMINAL.dof_damping[dof] * 0.8 / 0.9)
    assert model.actuator_user[act, 0] == pytest.approx(0.9 * NOMINAL.actuator_user[act, 0])
    kp = 1.2 * 0.8 * NOMINAL.actuator_gainprm[act, 0]  # kp_scale times stall_torque_scale
    assert model.actuator_gainprm[act, 0] == pytest.approx(kp)
    assert model.actuator_biasprm[act, :2] == pytest.approx([kp * 0.01, -kp])
    assert np.all(model.actuator_delay == pytest.approx(0.008))
    # Two ticks of 4 physics steps, plus the present one, for every sample of the set.
    assert np.all(model.actuator_history[:, 0] == 9)
    others = [i for i in range(NOMINAL.nu) if i != act]
    assert model.actuator_gainprm[others, 0] == pytest.approx(NOMINAL.actuator_gainprm[others, 0])
    assert model.actuator_forcerange[others] == pytest.approx(NOMINAL.actuator_forcerange[others])


def test_a_joint_offset_moves_where_the_servo_holds() -> None:
    # At q = target the offset servo pushes with kp δ: it holds q = target + δ.
    offset = math.radians(0.8)
    model = Perturbation(seed=0, joint_offset={JOINT: offset}).apply(WOLFGANG)
    data = mujoco.MjData(model)
    act = _actuator(model, JOINT)
    data.ctrl[act] = data.qpos[model.joint(JOINT).qposadr[0]] = 0.5
    mujoco.mj_forward(model, data)
    assert data.actuator_force[act] == pytest.approx(model.actuator_gainprm[act, 0] * offset)


def test_no_perturbation_compiles_the_nominal_model() -> None:
    model = Perturbation(seed=0).apply(WOLFGANG)
    for name in ("body_mass", "body_inertia", "body_ipos", "geom_friction", "dof_damping"):
        assert np.array_equal(getattr(model, name), getattr(NOMINAL, name)), name
    for name in ("actuator_gainprm", "actuator_biasprm", "actuator_forcerange", "actuator_user"):
        assert np.array_equal(getattr(model, name), getattr(NOMINAL, name)), name


def test_a_seed_gives_one_model_and_another_seed_another() -> None:
    ranges = WOLFGANG.perturbation
    first, again, other = (ranges.sample(WOLFGANG, seed) for seed in ((4, 0), (4, 0), (4, 1)))
    assert first == again and first != other
    models = [p.apply(WOLFGANG) for p in (first, again, other)]
    for name in ("body_mass", "geom_friction", "actuator_gainprm", "dof_damping"):
        assert np.array_equal(getattr(models[0], name), getattr(models[1], name))
        assert not np.array_equal(getattr(models[0], name), getattr(models[2], name))


def test_the_defaults_are_drawn_within_their_ranges() -> None:
    ranges = ModelPerturbation()
    draws = [ranges.sample(WOLFGANG, seed) for seed in range(20)]
    for name in ("mass_scale", "stall_torque_scale", "no_load_speed_scale", "kp_scale"):
        lo, hi = getattr(ranges, name)
        values = [v for draw in draws for v in getattr(draw, name).values()]
        assert values and lo <= min(values) and max(values) <= hi, name
    assert {draw.latency_ticks for draw in draws} == {0, 1, 2}
    assert all(0.35 <= draw.friction <= 0.8 for draw in draws)
    offsets = [abs(v) for draw in draws for v in draw.joint_offset.values()]
    assert max(offsets) <= math.radians(1.0)
    assert set(draws[0].stall_torque_scale) == set(WOLFGANG.servos.joints)  # type: ignore[union-attr]


def test_a_range_with_lower_above_upper_is_refused() -> None:
    with pytest.raises(RobotError, match=r"perturbation friction: lower 0.8 is above upper 0.35"):
        ModelPerturbation(friction=(0.8, 0.35))
    with pytest.raises(RobotError, match="latency_ticks must be whole numbers"):
        ModelPerturbation(latency_ticks=(0.0, 1.5))


def test_parse_names_the_setting_at_fault() -> None:
    assert parse_perturbation({"friction": [0.4, 0.6]}, "x").friction == (0.4, 0.6)
    with pytest.raises(RobotError, match=r"unknown settings \['mass'\]"):
        parse_perturbation({"mass": [0.9, 1.1]}, "x")
    with pytest.raises(RobotError, match=r"kp_scale must be \[lower, upper\]"):
        parse_perturbation({"kp_scale": "wide"}, "x")


def _robot_folder(tmp_path: Path, entry: str) -> Path:
    folder = tmp_path / "wolfgang"
    shutil.copytree(models_dir() / "wolfgang", folder)
    meta = folder / "robot.yaml"
    meta.write_text(meta.read_text() + entry)
    return folder


def test_a_robot_yaml_sets_its_perturbation(tmp_path: Path) -> None:
    folder = _robot_folder(tmp_path, "perturbation:\n  friction: [0.45, 0.55]\n")
    robot = load_robot(folder)
    assert robot.perturbation == ModelPerturbation(friction=(0.45, 0.55))
    assert WOLFGANG.perturbation == ModelPerturbation()


def test_a_robot_yaml_with_a_reversed_range_is_refused(tmp_path: Path) -> None:
    folder = _robot_folder(tmp_path, "perturbation:\n  mass_scale: [1.2, 0.8]\n")
    with pytest.raises(RobotError, match=r"mass_scale: lower 1\.2 is above upper 0\.8"):
        load_robot(folder)


def test_the_imu_error_biases_tilts_and_adds_noise() -> None:
    observation = {
        "imu_quat": np.array([1.0, 0.0, 0.0, 0.0]),
        "gyro": np.zeros(3),
        "accelerometer": np.array([0.0, 0.0, 9.81]),
    }
    rng = np.random.default_rng(0)
    assert ImuError().corrupt(observation, rng)["gyro"] == pytest.approx(np.zeros(3))
    tilt = math.radians(1.0)
    error = ImuError(tilt_bias=(tilt, 0.0), gyro_bias=(0.01, 0.0, 0.0), gyro_noise=0.001)
    sensed = [error.corrupt(observation, rng) for _ in range(200)]
    quat = sensed[0]["imu_quat"]
    assert 2.0 * math.atan2(quat[1], quat[0]) == pytest.approx(tilt)
    gyro = np.array([s["gyro"] for s in sensed])
    assert gyro.mean(axis=0) == pytest.approx([0.01, 0.0, 0.0], abs=3e-4)
    assert gyro.std(axis=0) == pytest.approx([0.001] * 3, rel=0.2)
    assert sensed[0]["accelerometer"] == pytest.approx(observation["accelerometer"])


def test_backlash_is_a_limited_passive_hinge_in_series_and_the_robot_still_walks() -> None:
    play = math.radians(1.0)
    assert ModelPerturbation().sample(WOLFGANG, 0).backlash == {}, "off by default"
    drawn = ModelPerturbation(backlash=(0.0, play)).sample(WOLFGANG, 0).backlash
    legs = [joint for side in ("left", "right") for joint in WOLFGANG.leg_joints[side]]
    assert set(drawn) == set(legs) and all(0.0 <= v <= play for v in drawn.values())
    model = Perturbation(seed=0, backlash=dict.fromkeys(legs, play)).apply(WOLFGANG)
    assert model.nv == NOMINAL.nv + len(legs)
    knee, hinge = model.joint(JOINT), model.joint(f"{JOINT}_play")
    assert hinge.bodyid == knee.bodyid and hinge.axis == pytest.approx(knee.axis)
    assert hinge.range == pytest.approx([-play / 2, play / 2]) and hinge.limited
    assert model.dof_damping[hinge.dofadr[0]] == 0.0, "the play itself is free"
    trial = TrialRunner(WOLFGANG, WOLFGANG.default_params, ProtocolConfig(), 0, model=model)
    try:
        trial.reinitialise()
        outcome = trial.run((0.2, 0.0, 0.0))
    finally:
        trial.close()
    assert not outcome.fell and outcome.translation[0] > 1.0
