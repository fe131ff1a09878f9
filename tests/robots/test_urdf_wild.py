"""Robot files as people publish them: URDF joints without position limits, effort or velocity,
continuous joints, joints in any order, and bad files through the command line."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from _cli import one_line_error
from _urdf import EFFORT, assert_stands_and_walks, biped_urdf, joint_xml, link_xml, write
from qwalk.cli.main import main
from qwalk.envs import QuinticWalkEnv
from qwalk.errors import RobotError, RobotWarning
from qwalk.robots import load_robot
from qwalk.robots.urdf import DEFAULT_RANGE

WOLFGANG_URDF = Path("/work/shared/robots/wolfgang/robot.urdf")
"""Wolfgang's URDF as the Bit-Bots publish it (third-party data, read at test time only)."""


def without_position_limits(text: str) -> str:
    """``text`` with every ``lower`` and ``upper`` attribute removed."""
    return re.sub(r'\s(lower|upper)="[^"]*"', "", text)


def test_joints_without_position_limits_get_the_default_range(tmp_path: Path) -> None:
    urdf = write(tmp_path, without_position_limits(biped_urdf()))
    with pytest.warns(RobotWarning) as caught:
        robot = load_robot(urdf)
    assert len(caught) == 1
    message = str(caught[0].message)
    assert "\n" not in message
    assert message.startswith(f"{urdf}: joint defaults: 14 joints (")
    assert message.endswith("without lower/upper get ±π rad")
    model = robot.make_model()
    for name in robot.actuator_joints:
        assert model.actuator(name).ctrlrange == pytest.approx(DEFAULT_RANGE)
        assert model.joint(name).range == pytest.approx(DEFAULT_RANGE)
    env = QuinticWalkEnv(robot)
    assert env.action_space.low == pytest.approx(np.full(model.nu, -np.pi))
    env.close()


def test_continuous_joints_are_revolute_without_limits(tmp_path: Path) -> None:
    text = biped_urdf().replace('type="revolute"', 'type="continuous"')
    with pytest.warns(RobotWarning, match=r"14 joints \(.*\) without lower/upper get ±π rad"):
        robot = load_robot(write(tmp_path, text))
    model = robot.make_model()
    # A continuous joint has no range even where the file gives one.
    assert model.actuator("l_knee").ctrlrange == pytest.approx(DEFAULT_RANGE)


@pytest.mark.parametrize("figure", ["", "0"])
def test_a_joint_without_effort_or_velocity_gets_the_defaults(tmp_path: Path, figure: str) -> None:
    knee = f'<limit lower="0.0" upper="2.5" effort="{EFFORT}" velocity="6.0"/>'
    attributes = ' effort="0" velocity="0"' if figure else ""
    text = biped_urdf().replace(knee, f'<limit lower="0.0" upper="2.5"{attributes}/>', 1)
    with pytest.warns(RobotWarning) as caught:
        robot = load_robot(write(tmp_path, text))
    assert str(caught[0].message).endswith(
        "joint defaults: 1 joint ('l_knee') without effort get 3.73 N m; "
        "1 joint ('l_knee') without velocity get 6 rad/s"
    )
    model = robot.make_model()
    weight = float(model.body_subtreemass[1]) * 9.81  # 3.8 kg
    assert model.actuator("l_knee").forcerange[1] == pytest.approx(0.1 * weight)
    assert robot.rated_speeds["l_knee"] == 6.0


def test_an_override_is_not_a_default(tmp_path: Path) -> None:
    knee = f'<limit lower="0.0" upper="2.5" effort="{EFFORT}" velocity="6.0"/>'
    urdf = write(tmp_path, biped_urdf().replace(knee, '<limit lower="0.0" upper="2.5"/>', 1))
    (tmp_path / "robot.urdf.yaml").write_text("effort: {l_knee: 5.0}\nvelocity: 4.0\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error", RobotWarning)
        robot = load_robot(urdf)
    assert robot.rated_speeds["l_knee"] == 4.0


def test_joints_in_any_order(tmp_path: Path) -> None:
    text = biped_urdf()
    joints = re.findall(r"<joint .*?</joint>", text)
    shuffled = re.sub(r"<joint .*?</joint>\n?", "", text).replace(
        "</robot>", "\n".join(reversed(joints)) + "\n</robot>"
    )
    assert shuffled != text and sorted(re.findall(r"<joint .*?</joint>", shuffled)) == sorted(
        joints
    )
    plain = load_robot(write(tmp_path, text, "plain.urdf"))
    reordered = load_robot(write(tmp_path, shuffled, "reordered.urdf"))
    assert reordered.leg_joints == plain.leg_joints
    assert set(reordered.actuator_joints) == set(plain.actuator_joints)
    # The derived stance is a numerical search, so only nearly the same in another body order.
    assert reordered.standing_trunk_height == pytest.approx(plain.standing_trunk_height, abs=1e-3)
    assert float(reordered.make_model().body_subtreemass[1]) == pytest.approx(
        float(plain.make_model().body_subtreemass[1])
    )


def test_a_prismatic_joint_needs_a_range(tmp_path: Path) -> None:
    slide = (
        '<link name="lid"><inertial><mass value="0.01"/>'
        '<inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>'
        '<joint name="lid_slide" type="prismatic"><parent link="torso"/><child link="lid"/>'
        '<axis xyz="0 0 1"/><limit effort="1" velocity="0.1"/></joint>'
    )
    urdf = write(tmp_path, biped_urdf(extra=slide))
    with pytest.raises(RobotError) as error:
        load_robot(urdf)
    assert str(error.value) == (
        f"{urdf}: prismatic joint 'lid_slide' has no limit lower < upper [m]; qwalk gives a "
        "default range to hinges only"
    )


@pytest.mark.skipif(not WOLFGANG_URDF.is_file(), reason=f"no {WOLFGANG_URDF}")
def test_wolfgang_urdf_without_position_limits_stands_and_walks(tmp_path: Path) -> None:
    text = without_position_limits(WOLFGANG_URDF.read_text())
    assert "lower=" not in text and "upper=" not in text
    with pytest.warns(RobotWarning, match=r"20 joints \(.*\) without lower/upper get ±π rad$"):
        robot = load_robot(write(tmp_path, text))
    assert_stands_and_walks(robot)


def test_the_command_line_prints_the_defaults_as_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    urdf = write(tmp_path, without_position_limits(biped_urdf()))
    argv = ["walk", "--robot", str(urdf), "--cmd", "0.05", "0", "0", "--seconds", "0.5", "--json"]
    assert main(argv) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"qwalk: warning: {urdf}: joint defaults: 14 joints ('r_shoulder', 'r_hip_yaw', "
        "'l_shoulder', 'l_hip_yaw', ...) without lower/upper get ±π rad"
    ]


# --- bad files through the command line -------------------------------------------------------


def _fixed(text: str, joints: tuple[str, ...]) -> str:
    """``text`` with the named joints of both legs made fixed."""
    for name in joints:
        text = re.sub(rf'(<joint name="[lr]_{name}" type=")revolute', r"\1fixed", text)
    return text


BIPED = biped_urdf()
BAD_FILES = {
    "not XML": ("hello", "not a readable URDF: Start tag expected"),
    "root fixed to the world": (biped_urdf(world="fixed"), "no floating root"),
    "one leg": (biped_urdf(legs=("l",)), "no two legs: 1 leaf link(s)"),
    "legs of 3 joints": (
        _fixed(BIPED, ("hip_yaw", "hip_roll", "ankle_roll")),
        "legs of fewer joints: 'l_foot' (3 joints), 'r_foot' (3 joints)",
    ),
    "a closed chain": (
        biped_urdf(extra=joint_xml("l_rod", "revolute", "l_thigh", "l_ankle", (0, 0, -0.24))),
        "parallel loop: link 'l_ankle' is the child of 2 joints",
    ),
    "zero-mass moving links": (
        biped_urdf(massless=("thigh",)),
        "zero masses: links ['l_thigh', 'r_thigh'] have no mass",
    ),
    "NaN in an inertia": (
        re.sub(r'(<mass value="0.3"/><inertia ixx=")[^"]*', r"\1nan", BIPED, count=1),
        "link 'l_thigh' <inertia> holds a non-finite number (nan or inf)",
    ),
    "NaN mass": (
        BIPED.replace('<mass value="0.3"/>', '<mass value="nan"/>', 1),
        "link 'l_thigh' has the mass nan; it must be >= 0",
    ),
    "duplicate joint names": (
        BIPED.replace('<joint name="r_knee"', '<joint name="l_knee"'),
        "duplicate joint names ['l_knee']: each must be unique",
    ),
    "duplicate link names": (
        BIPED.replace('<link name="r_shank">', '<link name="l_shank">'),
        "duplicate link names ['l_shank']: each must be unique",
    ),
    "a limit with lower > upper": (
        BIPED.replace('lower="0.0" upper="2.5"', 'lower="2.5" upper="0.0"', 1),
        "joint 'l_knee' has a limit with lower 2.5 > upper 0",
    ),
    "a zero joint axis": (
        BIPED.replace('<axis xyz="0 1 0"/>', '<axis xyz="0 0 0"/>', 1),
        "joint 'l_hip_pitch' has the axis 0 0 0",
    ),
}
"""Kind of bad robot file -> (its URDF, what the error line says after the path)."""


@pytest.mark.parametrize("kind", list(BAD_FILES))
def test_a_bad_robot_file_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], kind: str
) -> None:
    text, problem = BAD_FILES[kind]
    urdf = write(tmp_path, text)
    line = one_line_error(capsys, ["walk", "--robot", str(urdf), "--seconds", "0.1"])
    assert line.startswith(f"qwalk: error: {urdf}: ")
    assert problem in line


def test_a_missing_mesh_file_is_one_warning_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Not an error: published URDFs name package:// meshes that are seldom installed beside them;
    # the box of the link's inertia stands in (a foot gets its box sole all the same).
    urdf = write(tmp_path, biped_urdf(foot_mesh="meshes/foot.stl"))
    assert main(["walk", "--robot", str(urdf), "--seconds", "0.1", "--json"]) == 0
    assert capsys.readouterr().err.strip().splitlines() == [
        f"qwalk: warning: {urdf}: 1 collision mesh file(s) not found ('meshes/foot.stl'); "
        "the box of each such link's inertia stands in (without one, capsules to its child joints)"
    ]


def test_legs_that_hang_from_a_waist_load_with_the_waist_held(tmp_path: Path) -> None:
    # The hips hang from a pelvis below a waist yaw joint: both legs' chains start with it.
    text = biped_urdf().replace("</robot>", "")
    for side in ("l", "r"):
        text = text.replace(
            f'<parent link="torso"/><child link="{side}_hip_yaw_link"/>',
            f'<parent link="pelvis"/><child link="{side}_hip_yaw_link"/>',
        )
    text += link_xml("pelvis", 0.05, (0.02, 0.02, 0.02), collision=None)
    text += joint_xml("waist", "revolute", "torso", "pelvis", (0.0, 0.0, 0.0), "0 0 1")
    robot = load_robot(write(tmp_path, text + "</robot>"))
    assert robot.leg_joints["left"][0] == "l_hip_yaw"
    assert "waist" not in robot.leg_joints["left"] + robot.leg_joints["right"]
    assert robot.arm_pose["waist"] == 0.0
    assert_stands_and_walks(robot)
