"""The MuJoCo spec of a robot: the generic steps every model goes through, and their inputs.

Every model goes through the same steps when its spec is made (:meth:`Robot.make_spec`), driven by
``robot.yaml`` only, so that no robot is a special case:

1. Load the MJCF with :class:`mujoco.MjSpec` (from a file of the folder or of a package).
2. ``model.strip_visual_meshes``: delete the visual-only mesh geoms (``contype = conaffinity = 0``)
   and the meshes no geom uses any more; the collision geoms left become the visible ones (group 1).
3. ``add_sites``: add the sites a model lacks (sole, IMU), each ``{body, pos, quat}``.
4. ``joint_limits``: set joint ranges ``[lo, hi]`` [rad] and clip the position servos' control
   ranges to them.
5. ``servos``: the servo model of :mod:`qwalk.robots.servos` (force range, joint damping and rated
   speed of every joint it covers); ``control_delay``: the actuators' delay in control ticks.
6. Give the trunk body a free joint if it has none.
7. Collision groups of ``docs/ARCHITECTURE.md``: the geoms of the foot bodies (those that carry the
   sole sites) get ``contype=1 conaffinity=1``, every other colliding geom ``contype=2
   conaffinity=0``; visual-only geoms stay out of collisions.
8. Sensors: whatever of ``imu_quat`` / ``imu_gyro`` / ``imu_acc`` (on the IMU site) and the four
   corner touch sensors per foot ``{l,r}_pressure_{lf,lb,rf,rb}`` is missing is added. A touch
   sensor sums the normal forces of the foot contacts inside a box site covering one quarter of the
   sole (from the sole site and ``foot_size``), 1 cm above and below the sole plane.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import RobotError
from qwalk.geometry import SIDES, quat_from_matrix
from qwalk.robots.servos import ServoModel, apply_control_delay, apply_servos, fit_delay_history

__all__ = [
    "IMU_SENSORS",
    "PRESSURE_CORNERS",
    "ModelSource",
    "SensorLayout",
    "SiteSpec",
    "build_spec",
    "colliding",
    "compile_spec",
    "mujoco_message",
    "pressure_sensor_names",
    "strip_visual_meshes",
]

PRESSURE_CORNERS: tuple[str, ...] = ("lf", "lb", "rf", "rb")
"""Corners of a foot with a touch sensor: left-front, left-back, right-front, right-back."""

_SIDE_PREFIX = {"left": "l", "right": "r"}
_CORNER_SIGNS = {"lf": (1.0, 1.0), "lb": (-1.0, 1.0), "rf": (1.0, -1.0), "rb": (-1.0, -1.0)}

IMU_SENSORS: dict[str, mujoco.mjtSensor] = {
    "imu_quat": mujoco.mjtSensor.mjSENS_FRAMEQUAT,
    "imu_gyro": mujoco.mjtSensor.mjSENS_GYRO,
    "imu_acc": mujoco.mjtSensor.mjSENS_ACCELEROMETER,
}
"""Sensor name -> type of the IMU sensors on the IMU site."""

PRESSURE_SITE_MARGIN = 0.005
"""[m] The corner sites reach this far beyond the sole outline (contacts on the edge count)."""
PRESSURE_SITE_HALF_HEIGHT = 0.01
"""[m] Half height of the corner sites about the sole plane (a sunk foot's contacts count)."""

VISIBLE_GROUP = 1
"""Geom group of the collision geoms that remain once the visual meshes are stripped."""
SENSOR_SITE_GROUP = 4
"""Geom group of the added sites (hidden by default in the viewer)."""


def pressure_sensor_name(side: str, corner: str) -> str:
    """Name of the touch sensor (and its site) at ``corner`` of the ``side`` foot."""
    return f"{_SIDE_PREFIX[side]}_pressure_{corner}"


def pressure_sensor_names() -> dict[str, tuple[str, ...]]:
    """Side ("left" / "right") -> the four touch sensors of that foot, in corner order."""
    return {side: tuple(pressure_sensor_name(side, c) for c in PRESSURE_CORNERS) for side in SIDES}


@dataclass(frozen=True, kw_only=True)
class SiteSpec:
    """A site that the model lacks and ``robot.yaml`` adds.

    Attributes:
        name: Site name.
        body: Name of the body it is attached to.
        pos: (x, y, z) [m] position in the body frame.
        quat: (w, x, y, z) orientation in the body frame.
    """

    name: str
    body: str
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if len(self.pos) != 3 or len(self.quat) != 4:
            raise RobotError(f"site {self.name!r}: pos needs 3 numbers and quat 4")


@dataclass(frozen=True, kw_only=True)
class ModelSource:
    """Where the MJCF of a robot comes from and what is changed in it before use.

    Attributes:
        path: The MJCF file, resolved (for an imported robot: the file it was imported from).
        builder: Makes the spec instead of reading ``path`` as MJCF (set by the URDF import,
            :mod:`qwalk.robots.urdf`); the generic steps run on its spec all the same.
        strip_visual_meshes: Delete the visual-only mesh geoms and the unused meshes.
        add_sites: Sites to add.
        joint_limits: Joint name -> (lo, hi) [rad] range to set.
        servos: The servo model applied to the joints it covers (None: the MJCF's own figures).
        control_delay: Control delay [ticks of :data:`~qwalk.robots.servos.CONTROL_PERIOD`].
    """

    path: Path
    builder: Callable[[], mujoco.MjSpec] | None = None
    strip_visual_meshes: bool = False
    add_sites: tuple[SiteSpec, ...] = ()
    joint_limits: dict[str, tuple[float, float]] = field(default_factory=dict)
    servos: ServoModel | None = None
    control_delay: int = 0


@dataclass(frozen=True, kw_only=True)
class SensorLayout:
    """What the generic build steps need to know of a robot (names as in :class:`Robot`)."""

    sole_sites: Mapping[str, str]
    imu_site: str
    trunk_body: str
    foot_size: tuple[float, float]


def mujoco_message(error: Exception) -> str:
    """MuJoCo's message of ``error`` on one line (its XML parser's messages span several)."""
    return " ".join(str(error).split())


def compile_spec(spec: mujoco.MjSpec, name: str) -> mujoco.MjModel:
    """The compiled model of robot ``name``'s spec (delay histories fitted to its timestep).

    Raises:
        RobotError: MuJoCo cannot compile it (its message follows).
    """
    fit_delay_history(spec)
    try:
        return spec.compile()
    except ValueError as error:
        raise RobotError(
            f"robot {name!r}: MuJoCo cannot compile the model: {mujoco_message(error)}"
        ) from None


def build_spec(source: ModelSource, layout: SensorLayout) -> mujoco.MjSpec:
    """The spec of ``source`` after the steps of the module docstring (no floor)."""
    spec = _read_spec(source)
    if source.strip_visual_meshes:
        strip_visual_meshes(spec)
    _add_sites(spec, source)
    _set_joint_limits(spec, source)
    if source.servos is not None:
        apply_servos(spec, source.servos)
    apply_control_delay(spec, source.control_delay)
    if spec.worldbody.geoms:
        raise RobotError(
            f"{source.path}: the MJCF has geoms on the world body (a floor?); "
            "give the robot alone, qwalk adds its own terrain"
        )
    _ensure_free_trunk(spec, layout.trunk_body, source.path)
    feet = _foot_bodies(spec, layout, source.path)
    _set_collision_groups(spec, feet)
    _ensure_sensors(spec, layout, feet, source.path)
    return spec


def _read_spec(source: ModelSource) -> mujoco.MjSpec:
    if source.builder is not None:
        return source.builder()
    try:
        return mujoco.MjSpec.from_file(str(source.path))
    except ValueError as error:
        raise RobotError(
            f"{source.path}: MuJoCo cannot read the MJCF: {mujoco_message(error)}"
        ) from None


def _add_sites(spec: mujoco.MjSpec, source: ModelSource) -> None:
    for site in source.add_sites:
        body = spec.body(site.body)
        if body is None:
            raise RobotError(
                f"{source.path}: cannot add site {site.name!r}: no body {site.body!r} "
                f"(bodies: {', '.join(b.name for b in spec.bodies if b.name)})"
            )
        if spec.site(site.name) is None:
            body.add_site(
                name=site.name, pos=list(site.pos), quat=list(site.quat), group=SENSOR_SITE_GROUP
            )


def strip_visual_meshes(spec: mujoco.MjSpec) -> None:
    """Delete visual-only mesh geoms and unused meshes; show the collision geoms instead."""
    for geom in list(spec.geoms):
        if geom.contype == 0 and geom.conaffinity == 0 and geom.type == mujoco.mjtGeom.mjGEOM_MESH:
            spec.delete(geom)
    used = {geom.meshname for geom in spec.geoms if geom.type == mujoco.mjtGeom.mjGEOM_MESH}
    for mesh in list(spec.meshes):
        if mesh.name not in used:
            spec.delete(mesh)
    for geom in spec.geoms:
        geom.group = VISIBLE_GROUP


def _set_joint_limits(spec: mujoco.MjSpec, source: ModelSource) -> None:
    for name, (lo, hi) in source.joint_limits.items():
        joint = spec.joint(name)
        if joint is None:
            raise RobotError(
                f"{source.path}: joint_limits names no joint {name!r} "
                f"(joints: {', '.join(j.name for j in spec.joints if j.name)})"
            )
        # The spec keeps angles in the MJCF's unit (degrees unless compiler angle="radian").
        angular = joint.type in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_BALL)
        scale = np.rad2deg(1.0) if angular and spec.compiler.degree else 1.0
        joint.range = [lo * scale, hi * scale]
        joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    for actuator in spec.actuators:
        limits = source.joint_limits.get(actuator.target)
        if limits is None or actuator.gaintype != mujoco.mjtGain.mjGAIN_FIXED:
            continue
        lo, hi = limits
        old_lo, old_hi = actuator.ctrlrange
        if actuator.ctrllimited == mujoco.mjtLimited.mjLIMITED_FALSE or old_lo >= old_hi:
            old_lo, old_hi = lo, hi
        actuator.ctrlrange = [max(lo, old_lo), min(hi, old_hi)]
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE


def _ensure_free_trunk(spec: mujoco.MjSpec, trunk_body: str, path: Path) -> None:
    body = spec.body(trunk_body)
    if body is None:
        raise RobotError(
            f"{path}: no trunk body {trunk_body!r} "
            f"(bodies: {', '.join(b.name for b in spec.bodies if b.name)})"
        )
    if body.parent.name != spec.worldbody.name:
        raise RobotError(f"{path}: trunk body {trunk_body!r} must be a child of the world body")
    if not any(j.type == mujoco.mjtJoint.mjJNT_FREE for j in body.joints):
        if body.joints:
            raise RobotError(f"{path}: trunk body {trunk_body!r} has joints but no free joint")
        body.add_freejoint()


def colliding(geom: mujoco.MjsGeom) -> bool:
    """Whether the geom takes part in collisions (the sole, foot and body geoms, not visuals)."""
    return geom.contype != 0 or geom.conaffinity != 0


def foot_body(spec: mujoco.MjSpec, site: mujoco.MjsSite, stop: str = "") -> mujoco.MjsBody | None:
    """The foot of a sole site: the site's body, or its nearest fixed ancestor that has colliding
    geoms; None if a moving joint, the body named ``stop`` or the world comes first."""
    body = site.parent
    while not any(colliding(g) for g in body.geoms):
        if body.joints or body.name in (stop, spec.worldbody.name):
            return None
        body = body.parent
    return body


def _foot_bodies(spec: mujoco.MjSpec, layout: SensorLayout, path: Path) -> dict[str, Any]:
    """The :func:`foot_body` of each sole site."""
    feet = {}
    for side in SIDES:
        site = spec.site(layout.sole_sites[side])
        if site is None:
            raise RobotError(
                f"{path}: missing sole site {layout.sole_sites[side]!r} "
                f"(sites: {', '.join(s.name for s in spec.sites if s.name) or 'none'})"
            )
        feet[side] = foot_body(spec, site, stop=layout.trunk_body)
        if feet[side] is None:
            raise RobotError(
                f"{path}: sole site {site.name!r} is not on a foot body with collision geoms"
            )
    return feet


def _set_collision_groups(spec: mujoco.MjSpec, feet: Mapping[str, Any]) -> None:
    foot_names = {body.name for body in feet.values()}
    for geom in spec.geoms:
        if not colliding(geom):
            continue
        is_foot = geom.parent.name in foot_names
        geom.contype = 1 if is_foot else 2
        geom.conaffinity = 1 if is_foot else 0


def _ensure_sensors(
    spec: mujoco.MjSpec, layout: SensorLayout, feet: Mapping[str, Any], path: Path
) -> None:
    """Add the IMU and foot-pressure sensors (and their sites) that the model lacks."""
    existing = {sensor.name for sensor in spec.sensors}
    if spec.site(layout.imu_site) is None:
        raise RobotError(
            f"{path}: missing imu site {layout.imu_site!r} "
            f"(sites: {', '.join(s.name for s in spec.sites if s.name) or 'none'})"
        )
    for name, kind in IMU_SENSORS.items():
        if name not in existing:
            spec.add_sensor(
                name=name, type=kind, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=layout.imu_site
            )
    wanted = [
        (side, corner, pressure_sensor_name(side, corner))
        for side in SIDES
        for corner in PRESSURE_CORNERS
    ]
    if all(name in existing for _, _, name in wanted):
        return
    sole_in_foot = _sole_poses_in_feet(spec, layout, feet)
    length, width = layout.foot_size
    half = np.array(
        [
            (length / 2 + PRESSURE_SITE_MARGIN) / 2,
            (width / 2 + PRESSURE_SITE_MARGIN) / 2,
            PRESSURE_SITE_HALF_HEIGHT,
        ]
    )
    for side, corner, name in wanted:
        if name in existing:
            continue
        if spec.site(name) is None:
            sole_pos, sole_rot = sole_in_foot[side]
            sx, sy = _CORNER_SIGNS[corner]
            offset = sole_rot @ np.array([sx * half[0], sy * half[1], 0.0])
            feet[side].add_site(
                name=name,
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=half.tolist(),
                pos=(sole_pos + offset).tolist(),
                quat=quat_from_matrix(sole_rot).tolist(),
                group=SENSOR_SITE_GROUP,
                rgba=[0.9, 0.2, 0.2, 0.3],
            )
        spec.add_sensor(
            name=name,
            type=mujoco.mjtSensor.mjSENS_TOUCH,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=name,
        )


def _sole_poses_in_feet(
    spec: mujoco.MjSpec, layout: SensorLayout, feet: Mapping[str, Any]
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(position (3,) [m], rotation (3, 3)) of each sole site in its foot body's frame, at q0."""
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    poses = {}
    for side in SIDES:
        site = model.site(layout.sole_sites[side]).id
        body = model.body(feet[side].name).id
        body_rot = data.xmat[body].reshape(3, 3)
        pos = body_rot.T @ (data.site_xpos[site] - data.xpos[body])
        rot = body_rot.T @ data.site_xmat[site].reshape(3, 3)
        poses[side] = (pos, rot)
    return poses
