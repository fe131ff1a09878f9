"""WalkEngine: state machine, continuity in the world frame, footsteps, odometry, kick, pause,
phase hooks and dt protections. Everything runs the real engine at 125 Hz."""

from __future__ import annotations

import math
from itertools import groupby, pairwise

import numpy as np
import pytest

from qwalk.errors import ParameterError
from qwalk.gait import WalkEngine, WalkOutput, WalkParams, WalkState
from qwalk.gait.engine import ZERO_DT
from qwalk.gait.halfstep import SETTLE_HALF_STEPS

DT = 0.008
"""Control period of the tests [s] (125 Hz, the Wolfgang rate)."""
PARAMS = WalkParams()
HALF = 0.5 / PARAMS.freq
"""Half-step duration of the default parameters [s]."""


def run(engine: WalkEngine, seconds: float, cmd=(0.0, 0.0, 0.0), stop=False) -> list[WalkOutput]:
    return [engine.update(DT, cmd, stop) for _ in range(round(seconds / DT))]


def states(outputs: list[WalkOutput]) -> list[WalkState]:
    """The sequence of distinct consecutive states."""
    return [state for state, _ in groupby(o.state for o in outputs)]


def world_poses(engine: WalkEngine, out: WalkOutput) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Trunk, left sole and right sole (4, 4) in the start frame."""
    start_to_support = engine.start_to_support
    start_to_flying = start_to_support @ out.support_to_flying
    left, right = (
        (start_to_support, start_to_flying)
        if out.left_support
        else (start_to_flying, start_to_support)
    )
    return start_to_support @ out.support_to_trunk, left, right


def rotation_angle(a: np.ndarray, b: np.ndarray) -> float:
    """Angle [rad] of the rotation between the orientations of two poses."""
    cos = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return math.acos(max(-1.0, min(1.0, cos)))


def cycle_samples(
    engine: WalkEngine, seconds: float, cmd: tuple[float, float, float]
) -> list[tuple[float, tuple[float, float, float]]]:
    """(time, odometry) at every tick where the phase wraps to a new cycle while WALKING."""
    samples = []
    last_phase = 0.0
    for i in range(round(seconds / DT)):
        out = engine.update(DT, cmd)
        if out.phase < last_phase and out.state is WalkState.WALKING:
            samples.append(((i + 1) * DT, engine.odometry))
        last_phase = out.phase
    return samples


# -- state machine ------------------------------------------------------------------------------


def test_idle_with_stop_stays_idle() -> None:
    engine = WalkEngine()
    first = engine.update(DT, (0.2, 0.0, 0.0), stop=True)
    outputs = run(engine, 1.0, (0.2, 0.0, 0.0), stop=True)
    assert {o.state for o in outputs} == {WalkState.IDLE}
    assert all(o is first for o in outputs)
    assert first.double_support and first.left_support and first.phase == 0.0
    assert engine.odometry == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)


def test_start_passes_start_movement_and_start_step_to_walking() -> None:
    engine = WalkEngine()
    outputs = run(engine, 2.0, (0.2, 0.0, 0.0))
    assert states(outputs) == [WalkState.START_MOVEMENT, WalkState.START_STEP, WalkState.WALKING]
    start_movement = [o for o in outputs if o.state is WalkState.START_MOVEMENT]
    # Both feet stay down for the whole start movement; the flying foot does not move.
    assert all(o.double_support for o in start_movement)
    assert {o.flying_xyzrpy for o in start_movement} == {(0.0, -PARAMS.foot_distance, *[0.0] * 4)}
    assert max(o.flying_xyzrpy[2] for o in outputs) == pytest.approx(PARAMS.foot_rise, abs=1e-3)


@pytest.mark.parametrize("cmd", [(0.2, 0.0, 0.0), (0.1, -0.05, -0.4), (0.0, 0.0, 0.0)])
def test_stop_ends_standing_with_feet_side_by_side(cmd: tuple[float, float, float]) -> None:
    engine = WalkEngine()
    run(engine, 2.0, cmd)
    outputs = run(engine, 2.0, cmd, stop=True)
    assert states(outputs) == [
        WalkState.WALKING,
        WalkState.STOP_STEP,
        WalkState.STOP_MOVEMENT,
        WalkState.IDLE,
    ]
    final = outputs[-1]
    side = 1.0 if final.left_support else -1.0
    fd = PARAMS.foot_distance
    assert final.flying_xyzrpy == pytest.approx((0.0, -side * fd, 0.0, 0.0, 0.0, 0.0), abs=1e-9)
    assert final.trunk_xyzrpy == pytest.approx(
        (
            PARAMS.trunk_x_offset,
            -side * fd / 2 + PARAMS.trunk_y_offset,
            PARAMS.trunk_height,
            0.0,
            PARAMS.trunk_pitch,
            0.0,
        ),
        abs=1e-9,
    )
    left, right = final.trunk_to_soles()
    assert np.linalg.norm(left[:3, 3] - right[:3, 3]) == pytest.approx(fd, abs=1e-9)
    np.testing.assert_allclose(left[:3, :3], right[:3, :3], atol=1e-12)


def test_zero_command_steps_in_place() -> None:
    engine = WalkEngine()
    outputs = run(engine, 3.0)
    assert outputs[-1].state is WalkState.WALKING
    assert max(o.flying_xyzrpy[2] for o in outputs[-100:]) == pytest.approx(PARAMS.foot_rise, 1e-3)
    x, y, yaw = engine.odometry
    assert (x, yaw) == pytest.approx((0.0, 0.0), abs=1e-9)
    assert abs(y) < PARAMS.foot_distance / 2  # only the lateral trunk swing


def test_single_step_makes_one_step_then_stops() -> None:
    engine = WalkEngine()
    engine.request_single_step()
    # The single step runs although stop is set; stop then keeps the engine in IDLE.
    outputs = run(engine, 2.0, (0.1, -0.04, 0.0), stop=True)
    assert states(outputs) == [
        WalkState.START_MOVEMENT,
        WalkState.START_STEP,
        WalkState.STOP_STEP,
        WalkState.STOP_MOVEMENT,
        WalkState.IDLE,
    ]
    # step_y < 0: the start movement stands on the right foot so that the right foot steps out.
    assert not outputs[0].left_support
    step = next(o for o in outputs if o.state is WalkState.START_STEP)
    assert step.left_support
    x, y, _ = engine.odometry
    assert x == pytest.approx(0.1 * HALF, abs=1e-9)
    assert y == pytest.approx(2 * -0.04 * HALF, abs=1e-9)  # one outward step


# -- continuity ---------------------------------------------------------------------------------

COMMANDS = [
    (0.2, 0.0, 0.0),
    (-0.15, 0.0, 0.0),
    (0.0, 0.1, 0.0),
    (0.0, -0.1, 0.0),
    (0.0, 0.0, 0.6),
    (0.0, 0.0, -0.6),
    (0.15, 0.05, 0.3),
    (0.1, -0.05, -0.4),
    None,  # stop
    (0.2, 0.0, 0.3),
    (0.0, 0.0, 0.0),
    (-0.1, 0.08, 0.0),
    (0.25, 0.0, 0.0),
    None,
    (0.1, 0.1, 0.5),
    (0.2, -0.1, 0.0),
    (0.3, 0.0, 0.0),
]
"""The command sequence of the 30 s continuity test, one entry per 1.7 s; None stops."""

# Bounds of the world-frame motion; about twice the largest values the default parameters give
# with these commands, and far below what a jump of 1 cm or 0.05 rad in one 8 ms tick gives
# (1.25 m/s, 156 m/s²; 6 rad/s, 780 rad/s²).
TRUNK_SPEED, TRUNK_ACC = 1.0, 25.0  # [m/s], [m/s²]
TRUNK_RATE, TRUNK_ANG_ACC = 2.5, 100.0  # [rad/s], [rad/s²]
FOOT_SPEED, FOOT_ACC = 2.0, 50.0
FOOT_RATE, FOOT_ANG_ACC = 4.0, 60.0


def test_world_poses_never_jump_over_30_s_of_changing_commands() -> None:
    engine = WalkEngine()
    poses = {"trunk": [], "left": [], "right": []}
    seen = []
    for i in range(round(30.0 / DT)):
        cmd = COMMANDS[int(i * DT / 1.7) % len(COMMANDS)]
        out = engine.update(DT, cmd or (0.0, 0.0, 0.0), stop=cmd is None)
        seen.append(out.state)
        for name, pose in zip(poses, world_poses(engine, out), strict=True):
            poses[name].append(pose)
    assert set(seen) == set(WalkState) - {WalkState.PAUSED, WalkState.KICK}
    assert seen.count(WalkState.START_MOVEMENT) > 0 and seen.count(WalkState.IDLE) > 0
    limits = {
        "trunk": (TRUNK_SPEED, TRUNK_ACC, TRUNK_RATE, TRUNK_ANG_ACC),
        "left": (FOOT_SPEED, FOOT_ACC, FOOT_RATE, FOOT_ANG_ACC),
        "right": (FOOT_SPEED, FOOT_ACC, FOOT_RATE, FOOT_ANG_ACC),
    }
    tolerance = 1e-9
    for name, series in poses.items():
        speed, acc, rate, ang_acc = limits[name]
        pose = np.array(series)
        position = pose[:, :3, 3]
        step = np.linalg.norm(np.diff(position, axis=0), axis=1)
        assert step.max() <= speed * DT + tolerance, name
        second = np.linalg.norm(np.diff(position, 2, axis=0), axis=1) / DT**2
        assert second.max() <= acc, name
        # Angular velocity as rotation vectors of successive relative rotations, in the world.
        relative = np.einsum("nij,nkj->nik", pose[1:, :3, :3], pose[:-1, :3, :3])
        cos = (np.trace(relative, axis1=1, axis2=2) - 1.0) / 2.0
        angles = np.arccos(np.clip(cos, -1.0, 1.0))
        assert angles.max() <= rate * DT + tolerance, name
        axis = np.stack(
            [
                relative[:, 2, 1] - relative[:, 1, 2],
                relative[:, 0, 2] - relative[:, 2, 0],
                relative[:, 1, 0] - relative[:, 0, 1],
            ],
            axis=1,
        )
        norms = np.linalg.norm(axis, axis=1, keepdims=True)
        omega = np.where(norms > 1e-12, axis / np.maximum(norms, 1e-12), 0.0) * angles[:, None]
        angular_second = np.linalg.norm(np.diff(omega, axis=0), axis=1) / DT**2
        assert angular_second.max() <= ang_acc, name


def test_support_foot_does_not_move_in_the_world_while_supporting() -> None:
    engine = WalkEngine()
    previous = None
    checked = 0
    for i in range(round(12.0 / DT)):
        cmd = COMMANDS[int(i * DT / 1.7) % len(COMMANDS)] or (0.0, 0.0, 0.0)
        out = engine.update(DT, cmd)
        _, left, right = world_poses(engine, out)
        support = left if out.left_support else right
        if previous is not None:
            prev_out, prev_left, prev_right = previous
            before = prev_left if out.left_support else prev_right
            if prev_out.left_support == out.left_support:
                np.testing.assert_allclose(support, before, atol=1e-12)
            else:
                # The foot that lands becomes the support where it was one tick before.
                assert np.linalg.norm(support[:3, 3] - before[:3, 3]) < 1e-3
                assert rotation_angle(support, before) < 1e-3
            checked += 1
        previous = (out, left, right)
    assert checked == round(12.0 / DT) - 1


# -- footsteps and odometry ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "cmd", [(0.2, 0.0, 0.0), (-0.15, 0.0, 0.0), (0.0, 0.1, 0.0), (0.0, -0.1, 0.0)]
)
def test_odometry_matches_straight_commands(cmd: tuple[float, float, float]) -> None:
    samples = cycle_samples(WalkEngine(), 12.0, cmd)
    (t0, start), (t1, end) = samples[1], samples[-1]
    duration = t1 - t0
    assert duration > 8.0
    expected = np.array(cmd[:2]) * duration
    travelled = np.array(end[:2]) - np.array(start[:2])
    assert np.linalg.norm(travelled - expected) <= 0.05 * np.linalg.norm(expected)
    assert end[2] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("cmd", [(0.0, 0.0, 0.6), (0.15, 0.05, 0.3)])
def test_odometry_matches_turning_commands(cmd: tuple[float, float, float]) -> None:
    samples = cycle_samples(WalkEngine(), 12.0, cmd)[1:]
    duration = samples[-1][0] - samples[0][0]
    yaws = [odometry[2] for _, odometry in samples]
    turned = sum(math.remainder(b - a, 2 * math.pi) for a, b in pairwise(yaws))
    assert turned == pytest.approx(cmd[2] * duration, rel=0.05)
    # Path length along the arc (chords of one cycle) against the commanded speed.
    path = sum(math.dist(a[:2], b[:2]) for (_, a), (_, b) in pairwise(samples))
    speed = math.hypot(cmd[0], cmd[1])
    if speed == 0.0:
        # Turning in place: the trunk circles the feet's pivot at its x offset; it stays there.
        first = samples[0][1]
        assert max(math.dist(first[:2], odometry[:2]) for _, odometry in samples) < 0.05
    else:
        assert path == pytest.approx(speed * duration, rel=0.05)


def test_footstep_pivot_and_outward_lateral_steps() -> None:
    engine = WalkEngine()
    cmd = (0.1, 0.06, 0.4)
    outputs = run(engine, 3.0, cmd)
    fd = PARAMS.foot_distance
    step_x, step_y, step_yaw = 0.1 * HALF, 2 * 0.06 * HALF, 0.4 * HALF
    landed = [a for a, b in pairwise(outputs) if a.left_support != b.left_support]
    walking = [o for o in landed if o.state is WalkState.WALKING]
    assert len(walking) >= 4
    for out in walking:
        x, y, z, _, _, yaw = out.flying_xyzrpy
        side = -1.0 if out.left_support else 1.0  # +1: the left foot flies
        outward = step_y if side > 0 else 0.0  # vy > 0: only the left foot steps sideways
        assert x == pytest.approx(step_x - side * math.sin(step_yaw / 2) * fd, abs=1e-4)
        assert y == pytest.approx(side * math.cos(step_yaw / 2) * fd + outward, abs=1e-4)
        assert (z, yaw) == pytest.approx((0.0, step_yaw), abs=1e-3)


def test_step_limits_clamp_the_footstep() -> None:
    params = PARAMS.replace(max_step_x=0.02, max_step_angular=0.05)
    engine = WalkEngine(params)
    outputs = run(engine, 3.0, (1.0, 0.0, 2.0))
    walking = [o for o in outputs if o.state is WalkState.WALKING]
    assert max(o.flying_xyzrpy[5] for o in walking) == pytest.approx(0.05, abs=1e-6)
    limited = PARAMS.replace(max_step_xy=0.03)
    engine = WalkEngine(limited)
    samples = cycle_samples(engine, 6.0, (1.0, 0.0, 0.0))
    per_cycle = (samples[-1][1][0] - samples[1][1][0]) / (len(samples) - 2)
    assert per_cycle == pytest.approx(2 * 0.03, rel=0.01)  # sampled at slightly varying phases


# -- kick, pause, phase hooks -------------------------------------------------------------------


@pytest.mark.parametrize("left", [True, False])
def test_kick_moves_the_requested_foot_kick_length_ahead(left: bool) -> None:
    engine = WalkEngine()
    cmd = (0.1, 0.0, 0.0)
    dt = 0.001  # fine sampling: the kick peak lasts a few milliseconds
    for _ in range(1500):
        engine.update(dt, cmd)
    engine.request_kick(left)
    outputs = [engine.update(dt, cmd) for _ in range(1500)]
    assert states(outputs)[:3] == [WalkState.WALKING, WalkState.KICK, WalkState.WALKING]
    kick = [o for o in outputs if o.state is WalkState.KICK]
    # The flying foot of the kick is the requested one.
    assert {o.left_support for o in kick} == {not left}
    target_x = 0.1 * HALF
    reach = max(o.flying_xyzrpy[0] for o in kick)
    assert reach >= target_x + PARAMS.kick_length - 1e-4
    assert reach < target_x + PARAMS.kick_length + 0.01
    assert kick[-1].flying_xyzrpy[0] == pytest.approx(target_x, abs=1e-3)
    normal = [o for o in outputs if o.state is WalkState.WALKING]
    assert max(o.flying_xyzrpy[0] for o in normal) == pytest.approx(target_x, abs=1e-6)
    assert max(o.flying_xyzrpy[2] for o in kick) == pytest.approx(
        PARAMS.foot_rise * PARAMS.kick_rise_factor, abs=1e-3
    )


def test_pause_settles_holds_the_pose_then_walks_on() -> None:
    params = PARAMS.replace(pause_duration=0.5)
    engine = WalkEngine(params)
    run(engine, 1.5, (0.2, 0.0, 0.0))
    engine.request_pause()
    trunk_before = None
    outputs, trunks = [], []
    for _ in range(round(2.0 / DT)):
        out = engine.update(DT, (0.2, 0.0, 0.0))
        trunk, _, _ = world_poses(engine, out)
        if out.state is WalkState.PAUSED and trunk_before is None:
            trunk_before = trunks[-1]
        outputs.append(out)
        trunks.append(trunk)
    paused = [i for i, o in enumerate(outputs) if o.state is WalkState.PAUSED]
    assert states(outputs)[:3] == [WalkState.WALKING, WalkState.PAUSED, WalkState.WALKING]
    assert len(paused) == pytest.approx(0.5 / DT, abs=1)
    first = outputs[paused[0]]
    # The trunk comes to rest within the settle time, smoothly (no step), and then holds.
    settle = round(SETTLE_HALF_STEPS * HALF / DT) + 1
    held = [outputs[i] for i in paused[settle:]]
    assert all(o.trunk_xyzrpy == held[0].trunk_xyzrpy for o in held)
    assert all(o.double_support for o in held)
    assert held[0].flying_xyzrpy[2:5] == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)  # flat
    steps = [np.linalg.norm(trunks[i][:3, 3] - trunks[i - 1][:3, 3]) for i in paused]
    assert max(steps) < TRUNK_SPEED * DT
    assert np.linalg.norm(trunks[paused[0]][:3, 3] - trunk_before[:3, 3]) < TRUNK_SPEED * DT
    after = outputs[paused[-1] + 1]
    assert np.linalg.norm(trunks[paused[-1] + 1][:3, 3] - trunks[paused[-1]][:3, 3]) < 1e-3
    assert after.left_support == first.left_support
    assert outputs[-1].flying_xyzrpy != first.flying_xyzrpy


def test_phase_rest_freezes_the_step_until_end_step() -> None:
    engine = WalkEngine()
    run(engine, 1.5, (0.2, 0.0, 0.0))
    engine.set_phase_rest(True)
    outputs = run(engine, 1.0, (0.2, 0.0, 0.0))
    frozen = outputs[-1]
    assert all(o is frozen for o in outputs[-30:])
    assert frozen.phase % 0.5 > 0.5 - PARAMS.freq * DT
    support = frozen.left_support
    engine.end_step()
    engine.set_phase_rest(False)
    out = engine.update(DT, (0.2, 0.0, 0.0))
    assert out.left_support != support
    assert out.half_step_time == pytest.approx(DT)
    assert out.state is WalkState.WALKING


def test_end_step_starts_the_next_half_step_from_the_current_pose() -> None:
    engine = WalkEngine()
    run(engine, 1.5, (0.2, 0.0, 0.0))
    while engine.update(DT, (0.2, 0.0, 0.0)).half_step_time < 0.7 * HALF:
        pass
    out = engine.update(DT, (0.2, 0.0, 0.0))
    trunk, left, right = world_poses(engine, out)
    landing = left if not out.left_support else right
    engine.end_step()
    after = engine.update(DT, (0.2, 0.0, 0.0))
    trunk_after, left_after, right_after = world_poses(engine, after)
    assert after.left_support != out.left_support
    support_after = left_after if after.left_support else right_after
    # The foot that was still flying is the support now, flat where it was (no jump).
    assert np.linalg.norm(support_after[:3, 3] - landing[:3, 3]) < 1e-9
    assert np.linalg.norm(trunk_after[:3, 3] - trunk[:3, 3]) < TRUNK_SPEED * DT


def _mid_swing(cmd: tuple[float, float, float]) -> WalkEngine:
    """An engine walking ``cmd`` for 1.5 s, then at 40 % of a half step (the foot in the air)."""
    engine = WalkEngine()
    run(engine, 1.5, cmd)
    while not 0.4 * HALF <= engine.update(DT, cmd).half_step_time < 0.4 * HALF + DT:
        pass
    return engine


def test_replan_step_moves_the_flying_foot_smoothly_to_the_new_target_in_time() -> None:
    walk = (0.2, 0.0, 0.0)
    engine, twin = _mid_swing(walk), _mid_swing(walk)
    out = engine.output
    assert out.state is WalkState.WALKING and not out.double_support
    left_flies = not out.left_support
    replan = (0.6, 0.1 if left_flies else -0.1, 0.0)  # longer and outwards
    assert engine.replan_step(replan)
    # Same position, velocity and acceleration as before the replan: after a short time h the
    # poses differ only by the jerk's share, O(h³) (1e-8 at the trunk's 5e4 m/s³ towards its
    # support apex, 30 ms ahead); a jump in velocity would show as O(h), in acceleration O(h²).
    h = 1e-4
    after, unchanged = engine.update(h, walk), twin.update(h, walk)
    for a, b in zip(world_poses(engine, after), world_poses(twin, unchanged), strict=True):
        assert np.abs(a - b).max() < 1e-7
    # The half step ends when it would have, and the foot lands on the new footstep.
    start_to_support = engine.start_to_support
    ticks = 0
    while engine.update(DT, walk).left_support == out.left_support:
        ticks += 1
        assert twin.update(DT, walk).left_support == out.left_support
    assert twin.update(DT, walk).left_support != out.left_support
    assert ticks * DT < 0.6 * HALF
    support_to_landed = np.linalg.solve(start_to_support, engine.start_to_support)
    side = 1.0 if left_flies else -1.0
    step_x = replan[0] * HALF * PARAMS.x_speed_multiplier + PARAMS.x_bias
    step_y = 2.0 * replan[1] * HALF * PARAMS.y_speed_multiplier
    assert support_to_landed[:3, 3] == pytest.approx(
        (step_x, side * PARAMS.foot_distance + step_y, 0.0), abs=1e-9
    )


def test_replan_step_only_acts_mid_swing_in_walking() -> None:
    engine = WalkEngine()
    assert not engine.replan_step((0.5, 0.0, 0.0))  # idle
    run(engine, 1.5, (0.2, 0.0, 0.0))
    while not engine.update(DT, (0.2, 0.0, 0.0)).double_support:
        pass
    assert engine.output.state is WalkState.WALKING
    assert not engine.replan_step((0.5, 0.0, 0.0))


# -- parameters and dt --------------------------------------------------------------------------


def test_new_params_take_effect_at_the_next_half_step() -> None:
    engine = WalkEngine()
    cmd = (0.1, 0.0, 0.0)
    previous = run(engine, 1.5, cmd)[-1]
    engine.params = PARAMS.replace(freq=1.5, foot_rise=0.04)
    assert engine.params.freq == 1.5
    while (out := engine.update(DT, cmd)).left_support == previous.left_support:
        assert out.phase - previous.phase == pytest.approx(PARAMS.freq * DT)
        previous = out
    following = engine.update(DT, cmd)
    assert following.phase - out.phase == pytest.approx(1.5 * DT)
    outputs = run(engine, 1.0, cmd)
    assert max(o.flying_xyzrpy[2] for o in outputs) == pytest.approx(0.04, abs=1e-3)
    with pytest.raises(ParameterError, match="params must be a WalkParams, got dict"):
        engine.params = {"freq": 1.0}  # type: ignore[assignment]


def test_dt_protections() -> None:
    engine = WalkEngine()
    run(engine, 1.0, (0.2, 0.0, 0.0))
    out = engine.update(DT, (0.2, 0.0, 0.0))
    assert engine.update(-DT, (0.2, 0.0, 0.0)) is out
    with pytest.warns(RuntimeWarning, match="longer than half a step"):
        assert engine.update(0.6 / PARAMS.freq, (0.2, 0.0, 0.0)) is out
    zero = engine.update(0.0, (0.2, 0.0, 0.0))
    assert (zero.phase - out.phase) % 1.0 == pytest.approx(ZERO_DT * PARAMS.freq)


def test_reset_returns_to_idle_at_the_origin() -> None:
    engine = WalkEngine()
    run(engine, 2.0, (0.2, 0.1, 0.3))
    engine.reset()
    assert engine.state is WalkState.IDLE
    assert engine.odometry == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)
    out = engine.update(DT, (0.0, 0.0, 0.0), stop=True)
    assert out.phase == 0.0 and out.left_support


def test_trunk_to_soles_inverts_the_support_frame_pose() -> None:
    engine = WalkEngine()
    out = run(engine, 1.3, (0.2, 0.05, 0.4))[-1]
    left, right = out.trunk_to_soles()
    support, flying = (left, right) if out.left_support else (right, left)
    np.testing.assert_allclose(out.support_to_trunk @ support, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(out.support_to_trunk @ flying, out.support_to_flying, atol=1e-12)
    rotation = out.support_to_trunk[:3, :3]
    np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-12)
    assert np.linalg.det(rotation) == pytest.approx(1.0)
