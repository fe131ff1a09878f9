"""Legs of five joints (the Unitree H1 has no ankle roll) are refused in one line naming the
joint they lack: qwalk's IK places each sole in position and orientation, six constraints."""

from __future__ import annotations

from pathlib import Path

import pytest

from _cli import one_line_error
from _robots import menagerie_model, needs_menagerie
from _urdf import biped_urdf, write
from qwalk.errors import RobotError
from qwalk.robots import load_robot

NEEDS_SIX = (
    "qwalk needs 6 to place the sole in position and orientation (hip yaw, hip roll, hip pitch, "
    "knee, ankle pitch, ankle roll)"
)


def without(joint: str) -> str:
    """The test biped with ``joint`` of both legs made fixed."""
    text = biped_urdf()
    for side in "lr":
        revolute = f'<joint name="{side}_{joint}" type="revolute">'
        assert revolute in text
        text = text.replace(revolute, f'<joint name="{side}_{joint}" type="fixed">')
    return text


@pytest.mark.parametrize(
    ("joint", "role", "leg"),
    [
        ("ankle_roll", "ankle roll", "hip_yaw hip_roll hip_pitch knee ankle_pitch"),
        ("hip_roll", "hip roll", "hip_yaw hip_pitch knee ankle_pitch ankle_roll"),
        ("hip_yaw", "hip yaw", "hip_roll hip_pitch knee ankle_pitch ankle_roll"),
    ],
)
def test_a_five_joint_leg_is_refused_naming_the_missing_joint(
    tmp_path: Path, joint: str, role: str, leg: str
) -> None:
    urdf = write(tmp_path, without(joint))
    joints = [f"l_{name}" for name in leg.split()]
    with pytest.raises(RobotError) as error:
        load_robot(urdf)
    assert str(error.value) == f"{urdf}: the leg {joints} has 5 joints and no {role}; {NEEDS_SIX}"


def test_robot_check_refuses_a_five_joint_leg_with_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    urdf = write(tmp_path, without("ankle_roll"))
    line = one_line_error(capsys, ["robot-check", str(urdf)])
    assert "has 5 joints and no ankle roll" in line


@needs_menagerie
def test_the_unitree_h1_mjcf_is_refused_for_its_missing_ankle_roll() -> None:
    with pytest.raises(RobotError, match=r"'left_ankle'\] has 5 joints and no ankle roll; "):
        load_robot(menagerie_model("unitree_h1", "h1.xml"))
