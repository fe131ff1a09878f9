"""Both robots stand and walk in MuJoCo under the WalkController with their default parameters."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from _robots import stand_idle
from qwalk.control import WalkController
from qwalk.errors import QwalkError
from qwalk.evaluation import run_walk
from qwalk.evaluation.video import (
    VIDEO_FPS,
    SpeedMeter,
    VideoOptions,
    draw_overlay,
    overlay_lines,
)
from qwalk.robots import load_robot

ROBOTS = ("wolfgang", "op3")
WALK_SECONDS = 10.0
STAND_SECONDS = 5.0
MIN_FRACTION = 0.75
"""Share of the commanded distance (or angle) a walk must cover."""
OVERLAY_ROWS = 80
"""Rows of a 240-row frame that the overlay's three lines of text take at most [px]."""
OVERLAY_WHITE = 200
"""Every channel of a pixel of the overlay's letters is above this (MP4 blurs them a little)."""
OVERLAY_MIN_PIXELS = 200
"""Pixels of three lines of letters at least."""
WOLFGANG_HEIGHT = 0.83
"""[m] The speeds below are Wolfgang's; another robot's linear speeds scale with its height."""
WALKS: dict[str, tuple[tuple[float, float, float], int, float]] = {
    "forward": ((0.15, 0.0, 0.0), 0, 1.0),
    "backward": ((-0.1, 0.0, 0.0), 0, -1.0),
    "sideways": ((0.0, 0.05, 0.0), 1, 1.0),
    "turning": ((0.0, 0.0, 0.5), 2, 1.0),
}
"""Name -> (command (vx [m/s], vy [m/s], wz [rad/s]) for Wolfgang, measured axis
(0 forward, 1 left, 2 yaw), sign along it)."""
STAND_DRIFT_LIMIT = 0.02
"""[m] How far the trunk may drift while standing 5 s."""
IK_POSITION_LIMIT = 1e-3
"""[m] Sole position error of the IK over a walk, by forward kinematics."""
IK_ROTATION_LIMIT = 0.01
"""[rad] Sole rotation error of the IK over a walk."""
IK_WALK_SECONDS = 3.0


def scaled_command(robot_name: str, command: tuple[float, float, float]) -> tuple[float, ...]:
    """Wolfgang's command for ``robot_name``: vx, vy times height / 0.83 m; wz unchanged."""
    scale = load_robot(robot_name).height / WOLFGANG_HEIGHT
    vx, vy, wz = command
    return (vx * scale, vy * scale, wz)


def test_op3_speed_scale() -> None:
    """The OP3 walks at 0.61 of Wolfgang's linear speeds (0.51 m / 0.83 m); turning unscaled."""
    expected = (0.0922, 0.0307, 0.5)
    assert scaled_command("op3", (0.15, 0.05, 0.5)) == pytest.approx(expected, abs=1e-4)


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_stands_on_grass_with_the_walk_idle(robot_name: str) -> None:
    stood = stand_idle(load_robot(robot_name), STAND_SECONDS)
    stood.env.close()
    start, info = stood.start["base_pos"], stood.info
    assert info["sim_time"] == pytest.approx(STAND_SECONDS)
    assert np.linalg.norm(info["base_pos"][:2] - start[:2]) < STAND_DRIFT_LIMIT
    assert info["base_pos"][2] == pytest.approx(start[2], abs=STAND_DRIFT_LIMIT)
    assert stood.controller.last_output.state.name == "IDLE"


@pytest.mark.parametrize("walk", WALKS)
@pytest.mark.parametrize("robot_name", ROBOTS)
def test_walks_and_covers_the_commanded_distance(robot_name: str, walk: str) -> None:
    wolfgang_command, axis, sign = WALKS[walk]
    command = scaled_command(robot_name, wolfgang_command)
    report = run_walk(robot_name, None, command, WALK_SECONDS)
    assert not report.fell
    assert report.sim_time == pytest.approx(WALK_SECONDS)
    achieved = (*report.displacement, report.yaw)[axis]
    commanded = command[axis] * WALK_SECONDS
    assert sign * commanded > 0
    assert achieved / commanded >= MIN_FRACTION, f"covered {achieved:.3f} of {commanded:.3f}"


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_ik_reaches_the_engine_targets_over_a_walk(robot_name: str) -> None:
    """Every tick of a walk in all four directions: FK of the IK angles vs the engine's soles."""
    robot = load_robot(robot_name)
    controller = WalkController(robot)
    model = robot.make_model()
    data = mujoco.MjData(model)
    legs = robot.leg_joints["left"] + robot.leg_joints["right"]
    leg_qpos = [model.joint(name).qposadr[0] for name in legs]
    trunk = model.body(robot.trunk_body).id
    soles = [model.site(robot.sole_sites[side]).id for side in ("left", "right")]
    worst_position = worst_rotation = 0.0
    for wolfgang_command, _, _ in WALKS.values():
        command = np.array(scaled_command(robot_name, wolfgang_command))
        controller.reset()
        for _ in range(round(IK_WALK_SECONDS / controller.control_dt)):
            controller.act({"command": command})
            data.qpos[leg_qpos] = controller.last_ik.q
            mujoco.mj_kinematics(model, data)
            world_to_trunk = _pose(data.xpos[trunk], data.xmat[trunk])
            targets = controller.last_output.trunk_to_soles()
            for site, target in zip(soles, targets, strict=True):
                trunk_to_sole = np.linalg.inv(world_to_trunk) @ _pose(
                    data.site_xpos[site], data.site_xmat[site]
                )
                worst_position = max(
                    worst_position, float(np.linalg.norm(trunk_to_sole[:3, 3] - target[:3, 3]))
                )
                worst_rotation = max(worst_rotation, _angle(trunk_to_sole[:3, :3], target[:3, :3]))
    assert worst_position < IK_POSITION_LIMIT
    assert worst_rotation < IK_ROTATION_LIMIT


@pytest.mark.parametrize("robot_name", [*ROBOTS, "nao"])
def test_plan_gives_the_targets_of_act_tick_by_tick(robot_name: str) -> None:
    """The trial's batched open-loop path: one `plan` per chunk equals an `act` per tick."""
    robot = load_robot(robot_name)
    acting, planning = WalkController(robot), WalkController(robot)
    for command, stop in (((0.2, 0.05, 0.3), False), ((0.1, 0.0, 0.0), False), ((0, 0, 0), True)):
        acting.stop = planning.stop = stop
        expected = np.array([acting.act({"command": command}) for _ in range(150)])
        actions, ik_errors = planning.plan(150, command)
        assert actions.shape == expected.shape
        assert np.abs(actions - expected).max() < 2e-3
        assert ik_errors.max() < IK_POSITION_LIMIT
    assert planning.engine.odometry == pytest.approx(acting.engine.odometry, abs=1e-12)


def test_run_walk_writes_a_video(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "walk.mp4"
    report = run_walk("wolfgang", None, (0.1, 0.0, 0.0), 0.4, video=path)
    assert path.stat().st_size > 0
    assert report.video == str(path)
    assert report.ticks == 50
    assert report.to_dict()["real_time_factor"] == pytest.approx(report.real_time_factor)
    assert "wolfgang" in report.summary()
    assert _frames(path)[0].shape == (480, 640, 3)


def test_a_video_of_another_size_camera_and_overlay(tmp_path) -> None:  # type: ignore[no-untyped-def]
    options = VideoOptions(
        path=tmp_path / "side.mp4", width=320, height=240, camera="side", overlay=True
    )
    report = run_walk("wolfgang", None, (0.1, 0.0, 0.0), 0.4, video=options)
    frames = _frames(options.path)
    assert report.video == str(options.path)
    assert len(frames) == round(0.4 * VIDEO_FPS) and frames[0].shape == (240, 320, 3)
    # The overlay's white text in the top left corner, on the black sky of the side view.
    corner = frames[-1][:OVERLAY_ROWS, : options.width // 2]
    assert (corner > OVERLAY_WHITE).all(axis=-1).any()
    with pytest.raises(QwalkError, match="camera must be one of"):
        VideoOptions(path=tmp_path / "x.mp4", camera="top")


def _frames(path) -> list[np.ndarray]:  # type: ignore[no-untyped-def]
    import imageio.v2 as imageio

    with imageio.get_reader(str(path)) as reader:
        return list(reader.iter_data())  # list(reader) asks for its length: unknown (inf)


def test_the_speed_meter_turns_the_window_into_the_heading_frame() -> None:
    meter = SpeedMeter(window=1.0)
    assert meter.velocity() == (0.0, 0.0, 0.0)
    # 0.2 m/s along world +y, turning at 0.1 rad/s to face +y at the end: 0.2 m/s forward.
    for k in range(21):
        t = 0.1 * k
        meter.add(t, 0.0, 0.2 * t, 0.5 * math.pi + 0.1 * (t - 2.0))
    vx, vy, wz = meter.velocity()
    assert (vx, vy, wz) == pytest.approx((0.2, 0.0, 0.1), abs=1e-9)


def test_the_overlay_writes_into_the_frame() -> None:
    frame = np.zeros((240, 320, 3), dtype=np.uint8)
    drawn = draw_overlay(frame, overlay_lines(np.array([0.2, 0.0, 0.1]), (0.19, 0.01, 0.1), 1.5))
    assert drawn.shape == frame.shape and not frame.any()
    assert (drawn[:OVERLAY_ROWS] > OVERLAY_WHITE).all(axis=-1).sum() > OVERLAY_MIN_PIXELS
    assert not drawn[OVERLAY_ROWS:].any()


def _pose(position: np.ndarray, xmat: np.ndarray) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = xmat.reshape(3, 3)
    pose[:3, 3] = position
    return pose


def _angle(rotation: np.ndarray, target: np.ndarray) -> float:
    """[rad] Angle of the rotation between two rotation matrices."""
    cos = (np.trace(rotation.T @ target) - 1.0) / 2.0
    return math.acos(max(-1.0, min(1.0, cos)))


def test_a_ramped_walk_starts_from_standstill_and_reaches_the_command() -> None:
    ramped = run_walk("wolfgang", None, (0.2, 0.0, 0.0), 4.0, ramp=2.0)
    held = run_walk("wolfgang", None, (0.2, 0.0, 0.0), 4.0)
    assert not ramped.fell and not held.fell
    # Over the ramp it covers half the command's distance, then walks as the held command does.
    assert 0.5 * held.displacement[0] < ramped.displacement[0] < 0.9 * held.displacement[0]
    with pytest.raises(QwalkError, match="ramp must not be negative"):
        run_walk("wolfgang", None, (0.2, 0.0, 0.0), 1.0, ramp=-1.0)
