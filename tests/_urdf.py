"""The hand-written test biped of the URDF tests and the stand-and-walk check they share.

Every URDF here is written by the tests (primitive shapes, one STL made with trimesh).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from _robots import stand_idle
from qwalk.evaluation import run_walk
from qwalk.robots import Robot

STAND_SECONDS = 5.0
WALK_SECONDS = 10.0
WALK_COMMAND = (0.05, 0.0, 0.0)
MIN_FORWARD = 0.5 * WALK_COMMAND[0] * WALK_SECONDS
"""[m] A forward walk must cover half the commanded distance."""
STAND_DRIFT = 0.02
"""[m] How far the trunk may move while standing."""
EFFORT, VELOCITY = 6.0, 6.0  # [N m], [rad/s] of the leg servos
ARM_EFFORT = 2.0
LEG = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
LINK_MASSES = {
    "torso": 1.6,
    "hip_yaw_link": 0.1,
    "hip_roll_link": 0.1,
    "thigh": 0.3,
    "shank": 0.25,
    "ankle": 0.05,
    "foot": 0.15,
    "upper_arm": 0.15,
}


def xyz_text(v: tuple[float, float, float]) -> str:
    return " ".join(f"{x:g}" for x in v)


def inertial_xml(mass: float, size: tuple[float, float, float], xyz=(0.0, 0.0, 0.0)) -> str:
    x, y, z = size
    ixx, iyy, izz = (mass * (b * b + c * c) / 12 for b, c in ((y, z), (x, z), (x, y)))
    return (
        f'<inertial><origin xyz="{xyz_text(xyz)}"/><mass value="{mass:g}"/>'
        f'<inertia ixx="{ixx:.6g}" iyy="{iyy:.6g}" izz="{izz:.6g}" ixy="0" ixz="0" iyz="0"/>'
        "</inertial>"
    )


def link_xml(
    name: str, mass: float, size, xyz=(0.0, 0.0, 0.0), collision: str | None = "box"
) -> str:
    inertial = inertial_xml(mass, size, xyz) if mass > 0 else ""
    geometry = f'<box size="{xyz_text(size)}"/>' if collision == "box" else collision
    shape = (
        f'<collision><origin xyz="{xyz_text(xyz)}"/><geometry>{geometry}</geometry></collision>'
        if geometry
        else ""
    )
    return f'<link name="{name}">{inertial}{shape}</link>'


def joint_xml(
    name, kind, parent, child, xyz, axis="0 1 0", lo=-1.5, hi=1.5, effort=EFFORT, extra=""
):
    limit = f'<limit lower="{lo}" upper="{hi}" effort="{effort}" velocity="{VELOCITY}"/>'
    body = f'<axis xyz="{axis}"/>{limit}' if kind != "fixed" else ""
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz_text(xyz)}"/>{body}{extra}</joint>'
    )


def biped_urdf(
    *,
    name: str = "biped",
    offset_hips: bool = False,
    foot_mesh: str | None = None,
    thigh_mesh: str | None = None,
    legs: tuple[str, ...] = ("l", "r"),
    world: str | None = None,
    massless: tuple[str, ...] = (),
    extra: str = "",
) -> str:
    """A 14-DoF biped (6 joints per leg, a shoulder per arm), trunk origin 0.31 m above the soles.

    With ``offset_hips`` the hip pitch axis lies 25 mm below and 10 mm in front of the yaw and
    roll axes (which then do not intersect either: roll sits 30 mm below yaw).
    """
    parts = [
        f'<robot name="{name}">',
        link_xml("torso", LINK_MASSES["torso"], (0.10, 0.16, 0.18), (0.0, 0.0, 0.1)),
        '<link name="imu_link"/>',
        joint_xml("imu_joint", "fixed", "torso", "imu_link", (0.0, 0.0, 0.05)),
    ]
    if world:
        parts += [
            '<link name="world"/>',
            joint_xml("world_joint", world, "world", "torso", (0, 0, 0)),
        ]
    for p in legs:
        sy = 1.0 if p == "l" else -1.0

        def mass(link: str) -> float:
            return 0.0 if link in massless else LINK_MASSES[link]

        foot = f'<mesh filename="{foot_mesh}"/>' if foot_mesh else "box"
        thigh = f'<mesh filename="{thigh_mesh}"/>' if thigh_mesh else "box"
        parts += [
            link_xml(f"{p}_hip_yaw_link", mass("hip_yaw_link"), (0.03,) * 3, collision=None),
            joint_xml(f"{p}_hip_yaw", "revolute", "torso", f"{p}_hip_yaw_link",
                   (0.0, sy * 0.05, -0.03), "0 0 1", -1.0, 1.0),
            link_xml(f"{p}_hip_roll_link", mass("hip_roll_link"), (0.03,) * 3, collision=None),
            joint_xml(f"{p}_hip_roll", "revolute", f"{p}_hip_yaw_link", f"{p}_hip_roll_link",
                   (0.0, 0.0, -0.03 if offset_hips else 0.0), "1 0 0", -0.8, 0.8),
            link_xml(f"{p}_thigh", mass("thigh"), (0.04, 0.04, 0.12), (0.0, 0.0, -0.06), thigh),
            joint_xml(f"{p}_hip_pitch", "revolute", f"{p}_hip_roll_link", f"{p}_thigh",
                   (0.01, 0.0, -0.025) if offset_hips else (0.0, 0.0, 0.0), "0 1 0", -1.6, 1.6),
            link_xml(f"{p}_shank", mass("shank"), (0.04, 0.04, 0.12), (0.0, 0.0, -0.06)),
            joint_xml(f"{p}_knee", "revolute", f"{p}_thigh", f"{p}_shank",
                   (0.0, 0.0, -0.12), "0 1 0", 0.0, 2.5),
            link_xml(f"{p}_ankle", mass("ankle"), (0.02,) * 3, collision=None),
            joint_xml(f"{p}_ankle_pitch", "revolute", f"{p}_shank", f"{p}_ankle",
                   (0.0, 0.0, -0.12), "0 1 0"),
            link_xml(f"{p}_foot", mass("foot"), (0.14, 0.08, 0.02), (0.01, 0.0, -0.03), foot),
            joint_xml(f"{p}_ankle_roll", "revolute", f"{p}_ankle", f"{p}_foot",
                   (0.0, 0.0, 0.0), "1 0 0", -0.8, 0.8),
            link_xml(f"{p}_upper_arm", mass("upper_arm"), (0.03, 0.03, 0.14), (0.0, 0.0, -0.07)),
            joint_xml(f"{p}_shoulder", "revolute", "torso", f"{p}_upper_arm",
                   (0.0, sy * 0.1, 0.15), "0 1 0", -3.0, 3.0, ARM_EFFORT),
        ]  # fmt: skip
    parts += [extra, "</robot>"]
    return "\n".join(parts)


def write(tmp: Path, text: str, name: str = "robot.urdf") -> Path:
    path = tmp / name
    path.write_text(text)
    return path


def foot_stl(folder: Path) -> str:
    """An STL of the foot box (0.14 x 0.08 x 0.02 m; the collision origin puts it in place)."""
    mesh = trimesh.creation.box(extents=(0.14, 0.08, 0.02))
    mesh.export(folder / "foot.stl")
    return "foot.stl"


def assert_stands_and_walks(robot: Robot) -> None:
    """``robot`` stands STAND_SECONDS on its feet (drifting less than STAND_DRIFT, its weight on
    the pressure sensors) and walks WALK_COMMAND for WALK_SECONDS, at least MIN_FORWARD ahead."""
    stood = stand_idle(robot, STAND_SECONDS)
    stood.env.close()
    assert np.linalg.norm(stood.info["base_pos"] - stood.start["base_pos"]) < STAND_DRIFT
    weight = float(stood.env.model.body_subtreemass[1]) * 9.81
    assert stood.obs["foot_pressure"].sum() == pytest.approx(weight, rel=0.1)

    report = run_walk(robot, None, WALK_COMMAND, WALK_SECONDS)
    assert not report.fell
    assert report.sim_time == pytest.approx(WALK_SECONDS)
    assert report.displacement[0] > MIN_FORWARD
    assert abs(report.yaw) < 0.2
