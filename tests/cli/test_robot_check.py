"""``qwalk robot-check``: the report of what was detected, the picture, the stand and walk, and
the exit status (0 stands and walks, 1 does not, 2 a file qwalk cannot use)."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

from _cli import one_line_error
from _urdf import biped_urdf, write
from qwalk.cli.main import main
from qwalk.evaluation import check_robot, standing_picture
from qwalk.evaluation.check import MIN_WALK_SHARE, PICTURE_SIZE, WALK_SECONDS, first_rung
from qwalk.robots import load_robot

WALKER = "bez"
"""A built-in robot that walks the check's command (93 % of the distance)."""


def test_the_report_holds_what_the_robot_is_made_of() -> None:
    robot = load_robot(WALKER)
    report = check_robot(robot)
    assert [leg.joints for leg in report.legs] == [robot.leg_joints[s] for s in ("left", "right")]
    left = report.legs[0]
    assert (left.sole_site, left.sole_body) == ("l_sole", "left_foot")
    assert left.mass < report.mass / 2
    model = robot.make_model()
    knee = left.servos[3]
    actuator = robot.actuator_joints.index(knee.joint)
    assert knee.stall_torque == model.actuator_forcerange[actuator, 1]
    assert knee.no_load_speed == robot.rated_speeds[knee.joint]
    assert report.search_space == robot.search_space
    assert report.default_params["trunk_height"] == robot.default_params.trunk_height
    assert report.command == (first_rung(), 0.0, 0.0)
    assert report.commanded_distance == pytest.approx(first_rung() * WALK_SECONDS)
    assert report.stood and not report.fell and report.share >= MIN_WALK_SHARE
    assert report.passed


def test_the_picture_shows_the_sole_frames() -> None:
    image = standing_picture(load_robot(WALKER))
    assert image.shape == (PICTURE_SIZE[1], PICTURE_SIZE[0], 3)
    # The x axes of the soles are drawn red, which neither the grass nor the robot is.
    r, g, b = (image[..., i].astype(int) for i in range(3))
    assert ((r > g + 60) & (r > b + 60)).sum() > 100


def test_exit_0_for_a_robot_that_walks_with_json_and_picture(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    picture = tmp_path / "check.png"
    assert main(["robot-check", WALKER, "--out", str(picture), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["passed"] and report["stood"] and report["picture"] == str(picture)
    assert report["legs"][0]["servos"][0]["stall_torque"] > 0
    assert plt.imread(picture).shape[:2] == (PICTURE_SIZE[1], PICTURE_SIZE[0])


def test_the_tables_name_the_legs_and_the_verdict(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot-check", WALKER]) == 0
    out = capsys.readouterr().out
    assert "left_leg_motor_0" in out and "search range" in out
    assert out.strip().splitlines()[-1] == "bez stands and walks: 93% of the commanded distance"


def test_exit_1_for_a_robot_that_does_not_stand(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Servos of kp 0.3 N m/rad cannot hold the test biped up: it sinks while standing.
    urdf = write(tmp_path, biped_urdf())
    config = write(tmp_path, "kp: 0.3\n", "weak.yaml")
    assert main(["robot-check", str(urdf), "--robot-config", str(config), "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert not report["stood"] and not report["passed"]
    assert report["verdict"] == "does not stand: fell within 2 s"


def test_exit_1_for_a_walk_short_of_half_the_distance(capsys: pytest.CaptureFixture[str]) -> None:
    # Wolfgang's defaults drift back about 0.03 m/s: 24 % of the distance at 0.05 m/s.
    assert main(["robot-check", "wolfgang", "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["stood"] and not report["fell"] and report["share"] < MIN_WALK_SHARE


@pytest.mark.parametrize(
    ("name", "problem"),
    [
        ("robot.urdf", "not a readable URDF"),
        # MuJoCo's XML parser reports on two lines; qwalk's message is one.
        ("robot.xml", "MuJoCo cannot read the MJCF: XML parse error"),
    ],
)
def test_exit_2_for_a_bad_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str, problem: str
) -> None:
    bad = write(tmp_path, "<mujoco", name)
    line = one_line_error(capsys, ["robot-check", str(bad)])
    assert line.startswith(f"qwalk: error: {bad}: {problem}")


def test_a_speed_must_be_positive(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["robot-check", WALKER, "--speed", "0"])
    assert "needs a forward speed > 0 m/s" in line


def test_a_faster_speed_walks_wolfgang(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot-check", "wolfgang", "--speed", "0.15", "--json"]) == 0
    assert np.isclose(json.loads(capsys.readouterr().out)["command"][0], 0.15)


def test_the_walk_comes_with_its_plausibility_figures_and_the_protocols_verdict(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # Bez's defaults walk the first rung as the protocol counts walking; Wolfgang's defaults
    # slide 1.0 cm per stance there, which the check reports but does not judge.
    walker = check_robot(load_robot(WALKER))
    assert walker.plausibility is not None and walker.plausibility.stances > 0
    assert walker.protocol_verdict == ""
    assert main(["robot-check", "wolfgang", "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["plausibility"]["slide_per_stance"] > 0.5
    assert report["protocol_verdict"].startswith("skating: slide")
