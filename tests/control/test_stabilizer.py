"""The stabilizer: fused angles, PID, config files, and in MuJoCo phase reset, stability stop and
push recovery (real simulation, no mocks)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from qwalk.control.controller import WalkController
from qwalk.control.stabilizer import (
    PID,
    FusedAngles,
    PIDGains,
    Stabilizer,
    StabilizerConfig,
    fused_from_matrix,
    fused_from_quat,
    quat_from_fused,
    stabilizer_config,
)
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.errors import ParameterError, QwalkError
from qwalk.evaluation.push import (
    FIELD_EXTENT,
    FIELD_RESOLUTION,
    FLAT_START,
    PUSH_DURATION,
    grass_heightfield,
    push_benchmark,
    rough_ground_benchmark,
    tune_pid,
)
from qwalk.gait.engine import WalkEngine, WalkState
from qwalk.robots.robot import load_robot
from qwalk.terrain import GRASS, add_to_spec

PATCH_HEIGHT = 0.02
"""[m] Height of the floor patch raised under the right foot while it swings."""


def _quat(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    """(w, x, y, z) of a rotation by ``angle`` about the unit ``axis``."""
    s = math.sin(0.5 * angle)
    return np.array((math.cos(0.5 * angle), axis[0] * s, axis[1] * s, axis[2] * s))


def _mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Quaternion product a ⊗ b, (w, x, y, z)."""
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        (
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        )
    )


# --- fused angles ------------------------------------------------------------------------------

X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


@pytest.mark.parametrize(
    ("quat", "expected"),
    [
        ((1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1)),
        # A pure pitch / roll / yaw is its own fused angle.
        (_quat(Y, 0.3), (0.0, 0.3, 0.0, 1)),
        (_quat(X, -0.2), (0.0, 0.0, -0.2, 1)),
        (_quat(Z, 1.0), (1.0, 0.0, 0.0, 1)),
        # Yaw then pitch: Rz(0.5)·Ry(0.3) has fused yaw 0.5 and fused pitch 0.3.
        (_mul(_quat(Z, 0.5), _quat(Y, 0.3)), (0.5, 0.3, 0.0, 1)),
        # Ry(0.4)·Rx(0.3): fused pitch = asin(-R20) = 0.4, fused roll = asin(R21)
        # = asin(cos 0.4 · sin 0.3) = asin(0.92106 · 0.29552) = asin(0.27219) = 0.27567;
        # q = (c·c, c·s, s·c, -s·s) with halves 0.2, 0.15, so fused yaw = 2·atan2(z, w)
        # = -2·atan(tan 0.2 · tan 0.15) = -2·atan(0.20271 · 0.15114) = -0.06125 (not 0).
        (_mul(_quat(Y, 0.4), _quat(X, 0.3)), (-0.06125, 0.4, 0.27567, 1)),
        # Upside down (π about x): no tilt direction left, the lower hemisphere.
        (_quat(X, math.pi), (0.0, 0.0, 0.0, -1)),
        # Tilted by 2.0 rad about y: fused pitch asin(sin 2.0) = π - 2.0, lower hemisphere.
        (_quat(Y, 2.0), (0.0, math.pi - 2.0, 0.0, -1)),
    ],
)
def test_fused_angles_match_hand_computed_values(quat, expected) -> None:
    angles = fused_from_quat(quat)
    assert angles[:3] == pytest.approx(expected[:3], abs=1e-5)
    assert angles.hemi == expected[3]


def test_fused_angles_round_trip_and_agree_with_the_matrix() -> None:
    rng = np.random.default_rng(0)
    for quat in rng.normal(size=(50, 4)):
        quat /= np.linalg.norm(quat)
        angles = fused_from_quat(quat)
        back = quat_from_fused(angles)
        assert min(np.abs(back - quat).max(), np.abs(back + quat).max()) < 1e-9
        rotation = np.empty(9)
        mujoco.mju_quat2Mat(rotation, quat)
        assert fused_from_matrix(rotation.reshape(3, 3)) == pytest.approx(angles, abs=1e-9)


def test_fused_angles_of_a_zero_quaternion_is_an_error() -> None:
    with pytest.raises(ParameterError, match="zero quaternion"):
        fused_from_quat((0.0, 0.0, 0.0, 0.0))


def test_quat_from_fused_projects_impossible_tilts() -> None:
    quat = quat_from_fused(FusedAngles(0.0, 1.2, 1.2, 1))
    assert np.linalg.norm(quat) == pytest.approx(1.0)
    assert fused_from_quat(quat).pitch == pytest.approx(fused_from_quat(quat).roll)


# --- PID ---------------------------------------------------------------------------------------

DT = 0.008


def _ticks_to_sign_change(pid: PID, wind_seconds: float) -> int:
    """Wind ``pid`` up with error +1 for ``wind_seconds``, then count ticks of error -1 until the
    output is negative."""
    for _ in range(round(wind_seconds / DT)):
        pid.update(1.0, DT)
    ticks = 0
    while pid.update(-1.0, DT) >= 0.0:
        ticks += 1
    return ticks


def test_pid_anti_windup_unwinds_at_once() -> None:
    gains = {"p": 0.0, "i": 1.0, "d": 0.0, "i_clamp": 0.5, "limit": math.inf}
    with_antiwindup = PID(PIDGains(**gains, antiwindup=True))
    without = PID(PIDGains(**gains, antiwindup=False))
    # Integrating 1/s for 2 s: the clamped state unwinds in 0.5 s, the free one in 2 s.
    assert _ticks_to_sign_change(with_antiwindup, 2.0) * DT == pytest.approx(0.5, abs=2 * DT)
    assert _ticks_to_sign_change(without, 2.0) * DT == pytest.approx(2.0, abs=2 * DT)
    assert abs(with_antiwindup.integral) <= 0.5


def test_pid_anti_windup_stops_integrating_at_the_output_limit() -> None:
    pid = PID(PIDGains(p=0.0, i=1.0, i_clamp=10.0, limit=0.2))
    outputs = [pid.update(1.0, DT) for _ in range(500)]
    assert max(outputs) == pytest.approx(0.2)
    assert pid.integral == pytest.approx(0.2, abs=DT)


def test_pid_terms_and_reset() -> None:
    pid = PID(PIDGains(p=2.0, i=0.0, d=0.5, limit=math.inf))
    assert pid.update(0.1, DT) == pytest.approx(0.2)  # no derivative on the first tick
    assert pid.update(0.2, DT) == pytest.approx(0.4 + 0.5 * 0.1 / DT)
    pid.reset()
    assert pid.update(0.2, DT) == pytest.approx(0.4)


def test_the_pid_is_reset_when_the_walk_starts() -> None:
    robot = load_robot("wolfgang")
    config = StabilizerConfig().replace({"pid.pitch.i": 1.0, "pid.pitch.i_clamp": 0.01})
    stabilizer = Stabilizer(config, robot)
    engine = WalkEngine(robot.default_params)
    obs = {
        "imu_quat": np.array((1.0, 0.0, 0.0, 0.0)),
        "gyro": np.zeros(3),
        "accelerometer": np.array((0.0, 0.0, 9.81)),
        "foot_pressure": np.zeros(8),
    }
    idle = engine.update(DT, stop=True)
    stabilizer.update(engine, idle, obs, DT)
    stabilizer.pitch_pid.integral = 0.01
    walking = engine.update(DT, (0.1, 0.0, 0.0))
    assert walking.state is WalkState.START_MOVEMENT
    stabilizer.update(engine, walking, obs, DT)
    # Reset, then one tick of integration of the pitch error.
    assert abs(stabilizer.pitch_pid.integral) < 0.01 * DT * 100


# --- config ------------------------------------------------------------------------------------


def test_config_yaml_round_trip(tmp_path) -> None:
    config = StabilizerConfig().replace({"pid.mode": "orientation", "pid.roll.p": 0.25})
    path = config.to_yaml(tmp_path / "stabilizer.yaml")
    assert StabilizerConfig.from_yaml(path) == config
    (tmp_path / "empty.yaml").write_text("")
    assert StabilizerConfig.from_yaml(tmp_path / "empty.yaml") == StabilizerConfig()


def test_phase_rest_follows_the_reset_sources() -> None:
    assert StabilizerConfig().phase_rest
    assert not StabilizerConfig.off().phase_rest
    only_imu = StabilizerConfig.off().replace({"phase_reset.imu.active": True})
    assert only_imu.phase_rest


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "phase_reset:\n  pressure:\n    treshold: 3\n",
            "unknown stabilizer config key 'phase_reset.pressure.treshold' "
            "(valid: active, threshold, min_phase)",
        ),
        ("pid:\n  mode: sideways\n", "'pid.mode': must be one of orientation, translation"),
        ("pid:\n  pitch:\n    p: fast\n", "'pid.pitch.p': must be a number, got str 'fast'"),
        (
            "phase_reset:\n  imu:\n    min_phase: 1.5\n",
            "'phase_reset.imu.min_phase': = 1.5 is outside [0, 1]",
        ),
        ("stability_stop:\n  active: 1\n", "'stability_stop.active': must be true or false"),
        ("stability_stop: 3\n", "'stability_stop' must be a mapping, got int"),
        ("[1, 2]\n", "must be a mapping, got a list"),
        ("pid: {p: [\n", "is not valid YAML"),
    ],
)
def test_config_yaml_errors_name_the_key(tmp_path, text: str, message: str) -> None:
    path = tmp_path / "stabilizer.yaml"
    path.write_text(text)
    with pytest.raises(ParameterError, match="stabilizer") as error:
        StabilizerConfig.from_yaml(path)
    assert message in str(error.value)
    assert str(path) in str(error.value)


def test_config_file_not_found(tmp_path) -> None:
    with pytest.raises(ParameterError, match=r"stabilizer config file not found: .*nope\.yaml"):
        StabilizerConfig.from_yaml(tmp_path / "nope.yaml")


def test_config_replace_names_unknown_keys() -> None:
    with pytest.raises(ParameterError, match=r"unknown stabilizer config key 'pid\.pitch\.k'"):
        StabilizerConfig().replace({"pid.pitch.k": 1.0})
    with pytest.raises(ParameterError, match=r"'pid\.mode' is not a section"):
        StabilizerConfig().replace({"pid.mode.x": 1.0})


def test_cli_settings() -> None:
    assert stabilizer_config() is None
    config = stabilizer_config(sets=["pid.mode=orientation", "stability_stop.active=false"])
    assert config.pid.mode == "orientation"
    assert not config.stability_stop.active
    with pytest.raises(ParameterError, match=r"must be KEY=VALUE, got 'pid\.mode'"):
        stabilizer_config(sets=["pid.mode"])


def test_direct_construction_names_the_field() -> None:
    with pytest.raises(ParameterError, match="'i_clamp': = -1 is outside"):
        PIDGains(i_clamp=-1.0)


# --- in MuJoCo ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def wolfgang():
    return load_robot("wolfgang")


def test_a_stabilizer_switched_off_changes_nothing(wolfgang) -> None:
    env = QuinticWalkEnv(wolfgang)
    actions = []
    for config in (None, StabilizerConfig.off()):
        controller = WalkController(wolfgang, control_dt=env.dt, stabilizer=config)
        obs, _ = env.reset(seed=0, options={"command": (0.2, 0.0, 0.0)})
        run = []
        for _ in range(150):
            action = controller.act(obs)
            run.append(action)
            obs, *_ = env.step(action)
        actions.append(np.array(run))
    np.testing.assert_array_equal(actions[0], actions[1])


def _patch_model(robot) -> mujoco.MjModel:
    """The robot on grass with a box patch (hidden below the floor until it is raised)."""
    spec = robot.make_spec()
    add_to_spec(spec)
    spec.worldbody.add_geom(
        name="patch",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.15, 0.06, 0.5 * PATCH_HEIGHT],
        pos=[0.0, 0.0, -1.0],
        contype=1,
        conaffinity=3,
        condim=GRASS.condim,
        priority=GRASS.priority,
        friction=list(GRASS.friction),
        solref=list(GRASS.solref),
        solimp=list(GRASS.solimp),
    )
    return spec.compile()


def _half_steps_over_patch(robot, config: StabilizerConfig | None) -> tuple[list[float], int]:
    """Step in place; raise the patch under the right foot in its swing after 1 s. Returns the
    half-step durations [s] and the index of the half step in which the patch was raised."""
    model = _patch_model(robot)
    patch, sole = model.geom("patch").id, model.site("r_sole").id
    env = QuinticWalkEnv(robot, model=model)
    controller = WalkController(robot, control_dt=env.dt, stabilizer=config)
    obs, _ = env.reset(seed=0, options={"command": (0.0, 0.0, 0.0)})
    durations: list[float] = []
    raised, start, last = -1, None, None
    for tick in range(250):
        obs, _, fell, _, _ = env.step(controller.act(obs))
        assert not fell
        out = controller.last_output
        right_swings = out.left_support and not out.double_support and out.phase > 0.1
        if raised < 0 and tick * env.dt > 1.0 and right_swings:
            x, y, _ = env.data.site_xpos[sole]
            model.geom_pos[patch] = (x, y, 0.5 * PATCH_HEIGHT)
            raised = len(durations)
        if last is not None and out.left_support != last:
            if start is not None:
                durations.append((tick - start) * env.dt)
            start = tick
        last = out.left_support
    return durations, raised


def test_phase_reset_shortens_a_step_that_lands_early(wolfgang) -> None:
    half = 0.5 / wolfgang.default_params.freq
    only_reset = StabilizerConfig().replace(
        {
            "pid.active": False,
            "stability_stop.active": False,
            "footstep.active": False,
            "feedforward.active": False,
        }
    )
    open_loop, raised = _half_steps_over_patch(wolfgang, None)
    assert open_loop[raised] == pytest.approx(half, abs=0.01)
    with_reset, raised = _half_steps_over_patch(wolfgang, only_reset)
    # On flat grass the foot touches in the last few ticks; on the 2 cm patch much earlier.
    assert min(with_reset[:raised]) > 0.9 * half
    assert with_reset[raised] < 0.8 * half


def test_stability_stop_pauses_on_a_strong_push_and_walks_on(wolfgang) -> None:
    # As StabilityStopConfig says to use it: without the feed-forward and the mid-step replan.
    config = StabilizerConfig().replace(
        {"stability_stop.active": True, "feedforward.active": False, "footstep.replan": False}
    )
    env = QuinticWalkEnv(wolfgang)
    controller = WalkController(wolfgang, control_dt=env.dt, stabilizer=config)
    obs, info = env.reset(seed=0, options={"command": (0.2, 0.0, 0.0)})
    trunk = env.model.body(wolfgang.trunk_body).id
    push_ticks = round(PUSH_DURATION / env.dt)
    push_tick = round(2.0 / env.dt)
    states = []
    for tick in range(round(6.0 / env.dt)):
        force = 2.0 / PUSH_DURATION if push_tick <= tick < push_tick + push_ticks else 0.0
        env.data.xfrc_applied[trunk, 0] = force  # 2 N·s from behind
        obs, _, fell, _, info = env.step(controller.act(obs))
        assert not fell
        states.append(controller.last_output.state)
        if tick == push_tick:
            x_at_push = info["base_pos"][0]
    paused = [k for k, state in enumerate(states) if state is WalkState.PAUSED]
    assert paused and paused[0] >= push_tick
    assert controller.stabilizer.pauses > 0
    resumed = paused[-1] + 1
    assert all(state is WalkState.WALKING for state in states[resumed:])
    assert (len(paused)) * env.dt >= config.stability_stop.pause_duration - env.dt
    assert info["base_pos"][0] - x_at_push > 0.3  # walked on after the pause


def _steps_after_a_push(robot, config: StabilizerConfig) -> tuple[list[float], int]:
    """Walk at 0.2 m/s and push 2 N·s from behind just after a half step has begun (at its
    start the stabilizer has no offset yet). Returns the forward lengths [m] of the first two
    steps after the push (the one under way first) and the number of mid-step replans."""
    env = QuinticWalkEnv(robot)
    controller = WalkController(robot, control_dt=env.dt, stabilizer=config)
    obs, _ = env.reset(seed=0, options={"command": (0.2, 0.0, 0.0)})
    trunk = env.model.body(robot.trunk_body).id
    push_ticks = round(PUSH_DURATION / env.dt)
    push_tick, support, steps = None, None, []
    for tick in range(round(3.0 / env.dt)):
        obs, _, fell, _, _ = env.step(controller.act(obs))
        assert not fell
        out, engine = controller.last_output, controller.engine
        swing_begins = not out.double_support and out.phase % 0.5 < 0.05  # its first tenth
        if push_tick is None and tick * env.dt > 2.0 and swing_begins:
            push_tick, support = tick, engine.start_to_support
        if push_tick is None:
            continue
        pushing = tick < push_tick + push_ticks
        env.data.xfrc_applied[trunk, 0] = 2.0 / PUSH_DURATION if pushing else 0.0
        if len(steps) < 2 and not np.array_equal(engine.start_to_support, support):
            steps.append(float(np.linalg.solve(support, engine.start_to_support)[0, 3]))
            support = engine.start_to_support
    return steps, controller.stabilizer.replans


def test_footstep_replan_answers_a_push_in_the_step_under_way(wolfgang) -> None:
    params = wolfgang.default_params
    planned = 0.2 * 0.5 / params.freq * params.x_speed_multiplier + params.x_bias
    # Without the feed-forward: it lands the swing foot a few ticks earlier, so that the phase
    # reset ends the step a few millimetres short of its plan.
    no_lead = StabilizerConfig().replace({"feedforward.active": False})
    late, replans_off = _steps_after_a_push(wolfgang, no_lead.replace({"footstep.replan": False}))
    early, replans = _steps_after_a_push(wolfgang, no_lead)
    assert replans_off == 0 and replans > 0
    # Without the replan the step under way lands where it was planned before the push and only
    # the next one is lengthened; with it, the step under way already goes further.
    assert late[0] == pytest.approx(planned, abs=1e-3)
    assert late[1] > planned + 0.02
    assert early[0] > planned + 0.01


def test_stabilization_survives_larger_sideways_pushes(wolfgang) -> None:
    result = push_benchmark(wolfgang, trials=2, directions=("side",), resolution=0.2)
    side = result["impulse"]["side"]
    assert side["on"] > side["off"] > 0.0


def test_grass_heightfield_is_seeded_and_starts_flat() -> None:
    first, again, other = grass_heightfield(0), grass_heightfield(0), grass_heightfield(1)
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
    assert first.min() >= 0.0 and first.max() == pytest.approx(1.0)
    (x0, _), _ = FIELD_EXTENT
    columns_at_start = int((FLAT_START[0] - x0) / FIELD_RESOLUTION)
    assert np.all(first[:, :columns_at_start] == 0.0)


def test_rough_ground_and_pid_tuning_run(wolfgang) -> None:
    rough = rough_ground_benchmark(wolfgang, trials=1, seconds=2.0, resolution=0.01)
    assert set(rough["bump_height"]) == {"off", "on"}
    assert all(height > 0.0 for height in rough["bump_height"].values())
    tuned = tune_pid(wolfgang, p_values=(0.1,), d_values=(0.01,), trials=1, resolution=0.5)
    assert set(tuned["best"]) == {"pitch", "roll"}
    config = StabilizerConfig.from_dict(tuned["config"])
    assert (config.pid.pitch.p, config.pid.roll.d) == (0.1, 0.01)
    with pytest.raises(QwalkError, match="unknown PID mode 'sideways'"):
        tune_pid(wolfgang, mode="sideways")


def test_footstep_offset_is_added_to_the_command_as_a_velocity() -> None:
    robot = load_robot("wolfgang")
    params = robot.default_params
    half = 0.5 / params.freq
    stabilizer = Stabilizer(StabilizerConfig(), robot)
    assert stabilizer.adapt_command((0.2, 0.0, 0.1), params) == (0.2, 0.0, 0.1)
    stabilizer.step_offset = (0.05, -0.02)
    expected = (
        0.2 + 0.05 / (half * params.x_speed_multiplier),
        -0.02 / (2.0 * half * params.y_speed_multiplier),
        0.1,
    )
    assert stabilizer.adapt_command((0.2, 0.0, 0.1), params) == pytest.approx(expected)
    off = Stabilizer(StabilizerConfig().replace({"footstep.active": False}), robot)
    off.step_offset = (0.05, -0.02)
    command = (0.2, 0.0, 0.1)
    assert off.adapt_command(command, params) is command


def _mid_swing(robot):
    """An engine walking at 0.2 m/s, stopped mid-swing of a WALKING half step, and its output."""
    engine = WalkEngine(robot.default_params)
    for _ in range(1000):
        out = engine.update(DT, (0.2, 0.0, 0.0))
        if out.state is WalkState.WALKING and not out.double_support and out.phase % 0.5 > 0.3:
            return engine, out
    raise AssertionError("the engine never reached mid-swing")


@pytest.mark.parametrize(("tip", "levelled"), [(0.05, 0.05), (-0.05, 0.0), (-0.15, -0.02)])
def test_the_flying_foot_is_levelled_against_forward_tips_at_once(tip, levelled) -> None:
    """Default deadbands: none forward (the walk itself never tips forward), 0.13 rad backward
    (the walk itself tips back by up to 0.07 rad)."""
    robot = load_robot("wolfgang")
    engine, out = _mid_swing(robot)
    goal = fused_from_matrix(out.support_to_trunk[:3, :3])
    obs = {
        "imu_quat": quat_from_fused(FusedAngles(goal.yaw, goal.pitch + tip, goal.roll, 1)),
        "gyro": np.zeros(3),
        "accelerometer": np.array((0.0, 0.0, 9.81)),
        "foot_pressure": np.zeros(8),
        "command": np.array((0.2, 0.0, 0.0)),
    }
    stabilizer = Stabilizer(StabilizerConfig().replace({"footstep.replan": False}), robot)
    stabilizer.update(engine, out, obs, DT)
    turned = stabilizer.flying_target(out)[:3, :3] @ out.support_to_flying[:3, :3].T
    # A turn about the support frame's y axis by -levelled (toe up for a forward tip).
    assert math.atan2(-turned[2, 0], turned[0, 0]) == pytest.approx(-levelled, abs=1e-9)


def test_each_pid_has_its_own_output_limit() -> None:
    config = StabilizerConfig()
    assert (config.pid.pitch.limit, config.pid.roll.limit) == (0.034, 0.038)
    pitch, roll = PID(config.pid.pitch), PID(config.pid.roll)
    assert pitch.update(-1.0, DT) == pytest.approx(-0.034)
    assert roll.update(1.0, DT) == pytest.approx(0.038)


def test_feed_forward_leads_the_sagittal_joints_by_the_servo_lag(wolfgang) -> None:
    stabilizer = Stabilizer(StabilizerConfig(), wolfgang)
    first = np.zeros(len(wolfgang.actuator_joints))
    assert stabilizer.feed_forward(first, DT) is first  # nothing to lead on the first tick
    second = first + 0.01
    sent = stabilizer.feed_forward(second, DT)
    # Wolfgang's leg servos: damping 1.7 N·m·s/rad over kp 45 N·m/rad; gain 0.25.
    lead = 0.25 * (1.7 / 45.0) * 0.01 / DT
    led = {wolfgang.actuator_joints[i] for i in np.flatnonzero(sent != second)}
    assert led == {
        f"{side}{joint}" for side in "LR" for joint in ("HipPitch", "Knee", "AnklePitch")
    }
    np.testing.assert_allclose(sent[sent != second] - second[sent != second], lead)
    off = Stabilizer(StabilizerConfig().replace({"feedforward.active": False}), wolfgang)
    off.feed_forward(first, DT)
    assert off.feed_forward(second, DT) is second


def _sagittal_tracking_error(robot, config: StabilizerConfig) -> float:
    """Mean |joint angle − IK target| [rad] of the sagittal leg joints over 3 s at 0.2 m/s."""
    env = QuinticWalkEnv(robot)
    controller = WalkController(robot, control_dt=env.dt, stabilizer=config)
    legs = robot.leg_joints["left"] + robot.leg_joints["right"]
    names = [f"{side}{joint}" for side in "LR" for joint in ("HipPitch", "Knee", "AnklePitch")]
    in_legs = [legs.index(name) for name in names]
    in_actuators = [robot.actuator_joints.index(name) for name in names]
    obs, _ = env.reset(seed=0, options={"command": (0.2, 0.0, 0.0)})
    errors = []
    for tick in range(round(3.0 / env.dt)):
        obs, *_ = env.step(controller.act(obs))
        target = controller.last_ik.q[in_legs]
        if tick * env.dt > 1.0:  # the start-up steps are over
            errors.append(np.abs(obs["joint_pos"][in_actuators] - target).mean())
    return float(np.mean(errors))


def test_feed_forward_makes_the_legs_follow_their_targets_closer(wolfgang) -> None:
    with_lead = _sagittal_tracking_error(wolfgang, StabilizerConfig())
    without = _sagittal_tracking_error(
        wolfgang, StabilizerConfig().replace({"feedforward.active": False})
    )
    assert with_lead < 0.9 * without
