"""URDF import: ``load_robot("path/to/robot.urdf")`` for a robot of your own.

The URDF is parsed with `yourdfpy` and turned into a MuJoCo model with :class:`mujoco.MjSpec`:

- one body per link (link names kept), the trunk as the free-floating root; a link fixed to its
  parent is a body without joint, and its mass is lumped into the moving body it is fixed to;
- hinge / slide joints with the URDF axes and limits; ``mimic`` joints outside the legs follow
  their leader through an equality constraint;
- a position servo per moving joint: ``kp = effort / SERVO_SATURATION_ERROR``, force limit
  ``effort``, joint damping ``effort / velocity`` (the back-EMF that caps the speed of a saturated
  servo at the URDF velocity limit), armature ``ARMATURE_PER_TORQUE * effort``; all overridable;
- primitive collisions: URDF boxes, cylinders and spheres as they are; a mesh collision becomes
  the box of the mesh's bounds if the file exists, else capsules from the link origin to its child
  joints; each foot gets a box sole (its boxes as they are, or one box around its geometry).

The legs are found at q = 0: the feet are the leaf links lowest above the ground (within
:data:`GROUND_TOLERANCE`), each at the end of a chain of at least :data:`MIN_LEG_JOINTS` moving
joints from the trunk; the one at +y is the left leg. The sole site is put at the centre of the
bottom face of the foot's box, x forward and z up; the IMU site at the origin of a link fixed to
the trunk whose name contains ``imu``, else at the trunk origin. The sensors, sites and collision
groups are then added by the generic steps of :mod:`qwalk.robots.robot`.

Default walk parameters and the robot-specific search ranges come from the kinematics
(:mod:`qwalk.robots.derive`). Where detection fails or a figure needs changing, a small YAML beside
the URDF (``robot.urdf.yaml`` or ``robot.qwalk.yaml`` for ``robot.urdf``) overrides it::

    trunk: torso                         # a link fixed to the root (default: the root link)
    soles: {left: l_foot, right: r_foot} # the foot links (or name the legs' joints: legs:)
    imu: imu_link
    team: My Team
    height: 0.62                         # [m]
    arm_pose: {l_shoulder_roll: 1.2, r_shoulder_roll: -1.2}
    kp: 30.0                             # or {joint: kp}; also damping:, armature:
    default_params: {freq: 2.2}
    search_space: {foot_rise: [0.03, 0.08]}
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import yaml
import yourdfpy
from lxml import etree

from qwalk.errors import ParameterError, RobotError
from qwalk.gait.params import WalkParams
from qwalk.robots.robot import (
    PRESSURE_CORNERS,
    ROBOT_SEARCH_KEYS,
    SIDES,
    ModelSource,
    Robot,
    SiteSpec,
    finalize_robot,
    merge_search_space,
)

__all__ = [
    "ARMATURE_PER_TORQUE",
    "GROUND_TOLERANCE",
    "MIN_LEG_JOINTS",
    "OVERRIDE_KEYS",
    "SERVO_SATURATION_ERROR",
    "load_urdf_robot",
    "override_path",
]

SERVO_SATURATION_ERROR = 0.22
"""[rad] Position error at which a servo reaches its effort limit: kp = effort / this.
(Wolfgang's MX-106: 10 N m / 45 N m/rad.)"""
ARMATURE_PER_TORQUE = 0.0025
"""[kg m² / (N m)] Reflected rotor inertia per newton metre of effort (MX-106: 0.025 kg m²)."""
DEFAULT_EFFORT_PER_WEIGHT = 0.1
"""[m] Effort of a joint without a URDF effort limit: the robot's weight times this lever."""
DEFAULT_VELOCITY = 6.0
"""[rad/s] Speed of a joint without a URDF velocity limit."""
MIN_LEG_JOINTS = 5
"""Moving joints a leg needs between the trunk and its foot."""
GROUND_TOLERANCE = 0.01
"""[m] A leaf link whose lowest point is this close to the robot's lowest point touches the
ground at q = 0."""
MIN_MASS = 1e-6
"""[kg] A moving body lighter than this (with the links fixed to it) has no mass."""
MIN_INERTIA = 1e-8
"""[kg m²] Lower bound of the principal inertias (a point mass of a URDF becomes a tiny ball)."""
PITCH_AXIS_ALIGNMENT = 0.7
"""|axis . y| above which a leg joint at q = 0 counts as a pitch joint (hip, knee, ankle)."""
SEED_KNEE_BEND = 0.8
"""[rad] Knee bend of the first IK seed (hip and ankle pitch take half of it each)."""
CAPSULE_RADIUS_RATIO = 0.1
"""Radius of a capsule that stands in for a missing mesh, per length of the capsule."""
MIN_CAPSULE_RADIUS = 0.005
"""[m] Smallest radius of such a capsule."""
FALLBACK_FOOT = (0.35, 0.2, 0.04)
"""Length, width and height of the box sole of a foot without geometry, in leg lengths."""

SOLE_SITES = {"left": "l_sole", "right": "r_sole"}
IMU_SITE = "imu"
_SIDE_PREFIX = {"left": "l", "right": "r"}

OVERRIDE_KEYS = (
    "name",
    "team",
    "height",
    "licence",
    "source",
    "trunk",
    "soles",
    "legs",
    "imu",
    "arm_pose",
    "kp",
    "damping",
    "armature",
    "default_params",
    "search_space",
)
"""Keys of the override YAML beside a URDF."""

_GEOM = mujoco.mjtGeom
_MOVING_TYPES = {"revolute": "hinge", "continuous": "hinge", "prismatic": "slide"}


# --- the imported model -----------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class _Geom:
    """A primitive collision geom in its body frame (MuJoCo sizes: half extents, radii)."""

    name: str
    type: int
    size: tuple[float, ...]
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]


@dataclass(frozen=True, kw_only=True)
class _Joint:
    """A moving joint and its servo."""

    name: str
    slide: bool
    axis: tuple[float, float, float]
    range: tuple[float, float] | None
    effort: float
    velocity: float
    damping: float
    frictionloss: float
    armature: float
    kp: float
    mimic: tuple[str, float, float] | None
    """(leader joint, multiplier, offset) or None."""


@dataclass(frozen=True, kw_only=True)
class _Body:
    """One link as a body: pose in its parent body, the joint it moves on, lumped inertia."""

    name: str
    parent: int
    """Index of the parent body in the body list, -1 for the trunk."""
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]
    joint: _Joint | None
    mass: float
    ipos: tuple[float, float, float]
    fullinertia: tuple[float, ...]
    """(ixx, iyy, izz, ixy, ixz, iyz) [kg m²] about the centre of mass, in the body frame."""
    geoms: tuple[_Geom, ...]


@dataclass(frozen=True, kw_only=True)
class _Description:
    """Everything needed to build the MuJoCo spec of an imported URDF (plain, picklable data)."""

    name: str
    bodies: tuple[_Body, ...]


def _build_spec(description: _Description) -> mujoco.MjSpec:
    """The MjSpec of an imported URDF: bodies, joints, inertias, geoms and position servos."""
    spec = mujoco.MjSpec()
    spec.modelname = description.name
    spec.compiler.degree = False
    spec.compiler.boundinertia = MIN_INERTIA
    spec.compiler.balanceinertia = True
    created: list[Any] = []
    for body in description.bodies:
        parent = spec.worldbody if body.parent < 0 else created[body.parent]
        new = parent.add_body(name=body.name, pos=list(body.pos), quat=list(body.quat))
        if body.mass > 0.0:
            new.mass = body.mass
            new.ipos = list(body.ipos)
            new.fullinertia = list(body.fullinertia)
            new.explicitinertial = True
        joint = body.joint
        if joint is not None:
            new.add_joint(
                name=joint.name,
                type=mujoco.mjtJoint.mjJNT_SLIDE if joint.slide else mujoco.mjtJoint.mjJNT_HINGE,
                axis=list(joint.axis),
                range=list(joint.range or (0.0, 0.0)),
                limited=(
                    mujoco.mjtLimited.mjLIMITED_TRUE
                    if joint.range
                    else mujoco.mjtLimited.mjLIMITED_FALSE
                ),
                damping=joint.damping,
                frictionloss=joint.frictionloss,
                armature=joint.armature,
            )
        for geom in body.geoms:
            new.add_geom(
                name=geom.name,
                type=geom.type,
                size=list(geom.size) + [0.0] * (3 - len(geom.size)),
                pos=list(geom.pos),
                quat=list(geom.quat),
                rgba=[0.45, 0.47, 0.52, 1.0],
            )
        created.append(new)
    for body in description.bodies:
        joint = body.joint
        if joint is None:
            continue
        if joint.mimic is not None:
            leader, multiplier, offset = joint.mimic
            spec.add_equality(
                name=f"{joint.name}_mimic",
                type=mujoco.mjtEq.mjEQ_JOINT,
                objtype=mujoco.mjtObj.mjOBJ_JOINT,
                name1=joint.name,
                name2=leader,
                data=[offset, multiplier] + [0.0] * 10,
            )
            continue
        actuator = spec.add_actuator(
            name=joint.name, target=joint.name, trntype=mujoco.mjtTrn.mjTRN_JOINT
        )
        actuator.set_to_position(kp=joint.kp)
        actuator.forcerange = [-joint.effort, joint.effort]
        actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        if joint.range:
            actuator.ctrlrange = list(joint.range)
            actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    return spec


# --- small geometry helpers -------------------------------------------------------------------


def _quat(rotation: np.ndarray) -> tuple[float, float, float, float]:
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation).ravel())
    return tuple(float(q) for q in quat)  # type: ignore[return-value]


def _vec(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _inverse(transform: np.ndarray) -> np.ndarray:
    inverse = np.eye(4)
    inverse[:3, :3] = transform[:3, :3].T
    inverse[:3, 3] = -transform[:3, :3].T @ transform[:3, 3]
    return inverse


def _box_corners(half: np.ndarray) -> np.ndarray:
    """(8, 3) corners of a box of half extents `half` about the origin."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return signs * half


def _geom_corners(geom: _Geom) -> np.ndarray:
    """(8, 3) corners of the geom's bounding box, in its body frame."""
    size = np.array(geom.size)
    if geom.type == _GEOM.mjGEOM_BOX:
        half = size
    elif geom.type == _GEOM.mjGEOM_CYLINDER:
        half = np.array([size[0], size[0], size[1]])
    elif geom.type == _GEOM.mjGEOM_CAPSULE:
        half = np.array([size[0], size[0], size[1] + size[0]])
    else:
        half = np.full(3, size[0])
    rotation = np.empty(9)
    mujoco.mju_quat2Mat(rotation, np.array(geom.quat))
    return _box_corners(half) @ rotation.reshape(3, 3).T + np.array(geom.pos)


def _z_to(direction: np.ndarray) -> np.ndarray:
    """A rotation that turns +z onto the unit vector `direction`."""
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, direction)
    sin, cos = np.linalg.norm(axis), float(z @ direction)
    if sin < 1e-12:
        return np.eye(3) if cos > 0 else np.diag([1.0, -1.0, -1.0])
    axis /= sin
    angle = math.atan2(sin, cos)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


# --- override YAML ----------------------------------------------------------------------------


def override_path(urdf: Path) -> Path | None:
    """The override YAML of a URDF, if any: ``robot.urdf.yaml`` or ``robot.qwalk.yaml``."""
    for candidate in (urdf.with_name(urdf.name + ".yaml"), urdf.with_suffix(".qwalk.yaml")):
        if candidate.is_file():
            return candidate
    return None


def _read_overrides(urdf: Path) -> tuple[dict[str, Any], Path | None]:
    path = override_path(urdf)
    if path is None:
        return {}, None
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as error:
        raise RobotError(f"{path}: not valid YAML: {str(error).splitlines()[0]}") from None
    if not isinstance(data, dict):
        raise RobotError(f"{path}: expected a mapping of keys ({', '.join(OVERRIDE_KEYS)})")
    unknown = sorted(set(data) - set(OVERRIDE_KEYS))
    if unknown:
        raise RobotError(f"{path}: unknown keys {unknown} (keys: {', '.join(OVERRIDE_KEYS)})")
    for key in ("soles", "legs"):
        if key in data and (not isinstance(data[key], dict) or set(data[key]) != set(SIDES)):
            raise RobotError(f"{path}: {key} needs the keys left and right")
    return data, path


def _per_joint(value: Any, joint: str, default: float, where: Path | None, key: str) -> float:
    """An override that is one number for every joint or a mapping joint -> number."""
    if value is None:
        return default
    if isinstance(value, Mapping):
        value = value.get(joint, default)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise RobotError(f"{where}: {key} must be a number or map joint names to numbers") from None


# --- parsing and checks -----------------------------------------------------------------------


def _parse(path: Path) -> yourdfpy.URDF:
    """The parsed URDF; strict XML (yourdfpy would log and retry broken XML in recover mode)."""
    try:
        etree.parse(str(path))
    except etree.XMLSyntaxError as error:
        raise RobotError(f"{path}: not a readable URDF: {error}") from None
    try:
        return yourdfpy.URDF.load(
            str(path),
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
        )
    except (yourdfpy.URDFError, KeyError, ValueError, TypeError, AttributeError) as error:
        first = str(error).splitlines()[0] if str(error) else type(error).__name__
        if isinstance(error, KeyError):
            first = f"an element lacks the attribute {first}"
        raise RobotError(f"{path}: not a readable URDF: {first}") from None


def _tree_root(path: Path, urdf: yourdfpy.URDF) -> tuple[str, set[str]]:
    """The floating root link and the joints to leave out (a floating joint to ``world``).

    Raises:
        RobotError: unknown links, a link with two parents or a closed chain (a parallel loop),
            several roots, or a root fixed to the world.
    """
    links = {link.name for link in urdf.robot.links}
    parents: dict[str, list[str]] = {}
    for joint in urdf.robot.joints:
        for end in (joint.parent, joint.child):
            if end not in links:
                raise RobotError(f"{path}: joint {joint.name!r} names an unknown link {end!r}")
        parents.setdefault(joint.child, []).append(joint.name)
    for child, joints in parents.items():
        if len(joints) > 1:
            names = ", ".join(repr(j) for j in joints)
            raise RobotError(
                f"{path}: parallel loop: link {child!r} is the child of {len(joints)} joints "
                f"({names}); qwalk walks non-parallel robots only (the URDF must be a tree)"
            )
    roots = sorted(links - set(parents))
    if not roots:
        raise RobotError(
            f"{path}: parallel loop: the joints form a closed chain (no root link); qwalk walks "
            "non-parallel robots only (the URDF must be a tree)"
        )
    if len(roots) > 1:
        raise RobotError(f"{path}: several root links {roots}: the URDF must be one tree")
    root = roots[0]
    if root != "world":
        return root, set()
    below = [j for j in urdf.robot.joints if j.parent == root]
    if len(below) == 1 and below[0].type == "floating":
        return below[0].child, {below[0].name}
    fixed = ", ".join(f"{j.child!r} by the {j.type} joint {j.name!r}" for j in below)
    raise RobotError(
        f"{path}: no floating root: the root link 'world' holds {fixed or 'nothing'}; qwalk "
        "gives the trunk a free joint itself, so delete the link 'world' and its joint"
    )


@dataclass
class _Node:
    """A link in the body tree rooted at the trunk (mutable while the import runs)."""

    link: Any
    parent: int
    to_parent: np.ndarray
    """(4, 4) pose of this link in its parent link."""
    joint: Any
    """The yourdfpy joint that moves this link, None when it is fixed (or the trunk)."""
    head: int = 0
    """Index of the moving body this link is fixed to (itself when it moves)."""
    world: Any = None
    """(4, 4) pose in the trunk frame at q = 0."""
    geoms: list[_Geom] | None = None


def _body_tree(path: Path, urdf: yourdfpy.URDF, trunk: str, skip: set[str]) -> list[_Node]:
    """The links in depth-first order from `trunk`; a fixed joint may be walked backwards."""
    links = {link.name: link for link in urdf.robot.links}
    if trunk not in links:
        raise RobotError(f"{path}: no trunk link {trunk!r} (links: {', '.join(sorted(links))})")
    edges: dict[str, list[tuple[Any, bool]]] = {}
    for joint in urdf.robot.joints:
        if joint.name in skip:
            continue
        edges.setdefault(joint.parent, []).append((joint, True))
        edges.setdefault(joint.child, []).append((joint, False))
    nodes = [_Node(link=links[trunk], parent=-1, to_parent=np.eye(4), joint=None)]
    seen = {trunk}
    stack = [0]
    while stack:
        index = stack.pop()
        name = nodes[index].link.name
        for joint, forward in reversed(edges.get(name, [])):
            other = joint.child if forward else joint.parent
            if other in seen:
                continue
            origin = np.array(joint.origin if joint.origin is not None else np.eye(4), float)
            if not forward and joint.type != "fixed":
                raise RobotError(
                    f"{path}: trunk {trunk!r} must be the root link or fixed to it, but the "
                    f"{joint.type} joint {joint.name!r} lies between them"
                )
            moving = forward and joint.type != "fixed"
            if moving and joint.type not in _MOVING_TYPES:
                raise RobotError(
                    f"{path}: joint {joint.name!r} is {joint.type}; qwalk imports revolute, "
                    "continuous, prismatic and fixed joints"
                )
            seen.add(other)
            nodes.append(
                _Node(
                    link=links[other],
                    parent=index,
                    to_parent=origin if forward else _inverse(origin),
                    joint=joint if moving else None,
                )
            )
            stack.append(len(nodes) - 1)
    for index, node in enumerate(nodes):
        node.head = index if node.joint is not None or node.parent < 0 else nodes[node.parent].head
        node.world = (
            node.to_parent if node.parent < 0 else nodes[node.parent].world @ node.to_parent
        )
    return nodes


def _head_transform(nodes: list[_Node], index: int) -> np.ndarray:
    """(4, 4) pose of link `index` in the moving body it is fixed to."""
    return _inverse(nodes[nodes[index].head].world) @ nodes[index].world


def _lumped_inertia(nodes: list[_Node], head: int) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass [kg], centre of mass (3,), inertia (3, 3) about it) of a moving body and the links
    fixed to it, in the moving body's frame."""
    parts = []
    for index, node in enumerate(nodes):
        inertial = node.link.inertial
        if node.head != head or inertial is None or not inertial.mass:
            continue
        to_head = _head_transform(nodes, index)
        origin = np.array(inertial.origin if inertial.origin is not None else np.eye(4), float)
        frame = to_head @ origin
        inertia = np.array(inertial.inertia if inertial.inertia is not None else np.zeros((3, 3)))
        parts.append(
            (float(inertial.mass), frame[:3, 3], frame[:3, :3] @ inertia @ frame[:3, :3].T)
        )
    mass = sum(m for m, _, _ in parts)
    if mass <= 0.0:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    com = sum(m * c for m, c, _ in parts) / mass
    total = np.zeros((3, 3))
    for m, c, inertia in parts:
        d = c - com
        total += inertia + m * ((d @ d) * np.eye(3) - np.outer(d, d))
    return mass, com, total


# --- collision geometry -----------------------------------------------------------------------


def _collision_geoms(path: Path, nodes: list[_Node], index: int) -> list[_Geom]:
    """The primitive geoms of a link (in its own frame), meshes replaced by boxes or capsules."""
    node = nodes[index]
    link = node.link
    geoms: list[_Geom] = []
    for number, collision in enumerate(link.collisions):
        origin = np.array(collision.origin if collision.origin is not None else np.eye(4), float)
        name = f"{link.name}_collision_{number}"
        pos, quat = _vec(origin[:3, 3]), _quat(origin[:3, :3])
        geometry = collision.geometry
        if geometry.box is not None:
            size = tuple(float(s) / 2.0 for s in geometry.box.size)
            geoms.append(_Geom(name=name, type=_GEOM.mjGEOM_BOX, size=size, pos=pos, quat=quat))
        elif geometry.cylinder is not None:
            size = (float(geometry.cylinder.radius), float(geometry.cylinder.length) / 2.0)
            geoms.append(
                _Geom(name=name, type=_GEOM.mjGEOM_CYLINDER, size=size, pos=pos, quat=quat)
            )
        elif geometry.sphere is not None:
            size = (float(geometry.sphere.radius),)
            geoms.append(_Geom(name=name, type=_GEOM.mjGEOM_SPHERE, size=size, pos=pos, quat=quat))
        elif geometry.mesh is not None:
            box = _mesh_box(path, geometry.mesh, origin, name)
            geoms.extend([box] if box else _child_capsules(nodes, index, name))
    return geoms


def _mesh_box(path: Path, mesh: Any, origin: np.ndarray, name: str) -> _Geom | None:
    """The box of a mesh's bounds in the link frame, or None if the file cannot be found."""
    import trimesh

    filename = Path(yourdfpy.filename_handler_magic(mesh.filename, dir=str(path.parent)))
    if not filename.is_file():
        return None
    try:
        loaded = trimesh.load(str(filename), force="mesh")
    except (ValueError, OSError):
        return None
    if loaded.is_empty:
        return None
    scale = np.ones(3) if mesh.scale is None else np.broadcast_to(np.asarray(mesh.scale), 3)
    low, high = loaded.bounds * scale
    corners = _box_corners((high - low) / 2.0) + (high + low) / 2.0
    in_link = corners @ origin[:3, :3].T + origin[:3, 3]
    low, high = in_link.min(axis=0), in_link.max(axis=0)
    return _Geom(
        name=name,
        type=_GEOM.mjGEOM_BOX,
        size=_vec(np.maximum((high - low) / 2.0, MIN_CAPSULE_RADIUS)),
        pos=_vec((high + low) / 2.0),
        quat=(1.0, 0.0, 0.0, 0.0),
    )


def _child_capsules(nodes: list[_Node], index: int, name: str) -> list[_Geom]:
    """Capsules from the link origin to each child joint (a mesh that cannot be loaded)."""
    capsules = []
    for child in (n for n in nodes if n.parent == index):
        offset = child.to_parent[:3, 3]
        length = float(np.linalg.norm(offset))
        if length < 2 * MIN_CAPSULE_RADIUS:
            continue
        capsules.append(
            _Geom(
                name=f"{name}_{len(capsules)}",
                type=_GEOM.mjGEOM_CAPSULE,
                size=(max(MIN_CAPSULE_RADIUS, CAPSULE_RADIUS_RATIO * length), length / 2.0),
                pos=_vec(offset / 2.0),
                quat=_quat(_z_to(offset / length)),
            )
        )
    return capsules


# --- feet and legs ----------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class _Foot:
    """A foot: its moving body, the leaf link that named it, its chain and its sole."""

    head: int
    leaf: str
    joints: tuple[str, ...]
    lowest: float
    """[m] lowest z of the foot at q = 0 in the trunk frame."""


def _lowest_z(nodes: list[_Node], head: int) -> float:
    """Lowest z [m] of the geometry (else of the link origins) fixed to moving body `head`."""
    points = []
    for node in nodes:
        if node.head != head:
            continue
        points.append(node.world[:3, 3])
        for geom in node.geoms or []:
            points.extend(_geom_corners(geom) @ node.world[:3, :3].T + node.world[:3, 3])
    return float(min(p[2] for p in points))


def _chain(nodes: list[_Node], index: int) -> tuple[str, ...]:
    """Moving joints from the trunk down to link `index`, trunk first."""
    joints = []
    while index > 0:
        if nodes[index].joint is not None:
            joints.append(nodes[index].joint.name)
        index = nodes[index].parent
    return tuple(reversed(joints))


def _find_feet(
    path: Path, nodes: list[_Node], overrides: dict[str, Any], where: Path | None
) -> dict[str, _Foot]:
    """The left and right foot: named in the overrides, else the lowest leaves at q = 0."""
    by_name = {node.link.name: i for i, node in enumerate(nodes)}
    hint = where.name if where else f"{path.name}.yaml"
    named = overrides.get("soles")
    if "legs" in overrides and not named:
        named = {}
        for side in SIDES:
            joints = [str(j) for j in overrides["legs"][side]]
            last = [
                i for i, n in enumerate(nodes) if n.joint is not None and n.joint.name == joints[-1]
            ]
            if not last:
                raise RobotError(f"{where}: legs.{side} names no joint {joints[-1]!r}")
            named[side] = nodes[last[0]].link.name
    if named:
        feet = {}
        for side in SIDES:
            link = str(named[side])
            if link not in by_name:
                raise RobotError(f"{where}: soles.{side} names no link {link!r}")
            index = by_name[link]
            head = nodes[index].head
            feet[side] = _Foot(
                head=head, leaf=link, joints=_chain(nodes, index), lowest=_lowest_z(nodes, head)
            )
    else:
        leaves = [i for i in range(len(nodes)) if not any(n.parent == i for n in nodes)]
        lowest = {i: _lowest_z(nodes, nodes[i].head) for i in leaves}
        ground = min(lowest.values())
        candidates: dict[int, int] = {}
        for i in sorted(leaves, key=lambda i: (lowest[i], nodes[i].link.name)):
            if lowest[i] <= ground + GROUND_TOLERANCE and len(_chain(nodes, i)) >= MIN_LEG_JOINTS:
                candidates.setdefault(nodes[i].head, i)
        if len(candidates) != 2:
            found = ", ".join(repr(nodes[i].link.name) for i in candidates.values()) or "none"
            raise RobotError(
                f"{path}: no two legs: {len(candidates)} leaf link(s) touch the ground at q = 0 "
                f"at the end of >= {MIN_LEG_JOINTS} joints from the trunk ({found}); name the "
                f"feet in {hint} (soles: {{left: LINK, right: LINK}})"
            )
        found_feet = [
            _Foot(head=h, leaf=nodes[i].link.name, joints=_chain(nodes, i), lowest=lowest[i])
            for h, i in candidates.items()
        ]
        found_feet.sort(key=lambda f: -nodes[f.head].world[1, 3])
        feet = dict(zip(SIDES, found_feet, strict=True))
        if nodes[feet["left"].head].world[1, 3] <= nodes[feet["right"].head].world[1, 3]:
            raise RobotError(f"{path}: no two legs: both feet lie at the same y at q = 0")
    for side, foot in feet.items():
        if len(foot.joints) < MIN_LEG_JOINTS:
            raise RobotError(
                f"{path}: the {side} leg to {foot.leaf!r} has {len(foot.joints)} joints "
                f"{list(foot.joints)}; a leg needs at least {MIN_LEG_JOINTS}"
            )
    shared = sorted(set(feet["left"].joints) & set(feet["right"].joints))
    if shared:
        raise RobotError(
            f"{path}: the legs share the joints {shared}; the legs must branch at the trunk "
            f"(name the link below them as trunk in {hint})"
        )
    return feet


def _sole(
    nodes: list[_Node], foot: _Foot, leg_length: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[_Geom] | None]:
    """(rotation (3, 3), centre (3,), half extents (3,)) of the sole box in the foot body frame,
    and the geoms that replace the foot's (None to keep them: they are all boxes)."""
    head = nodes[foot.head]
    members = [i for i, n in enumerate(nodes) if n.head == foot.head]
    in_head = [(i, _head_transform(nodes, i)) for i in members]
    geoms = [(g, t) for i, t in in_head for g in (nodes[i].geoms or [])]
    boxes = [(g, t) for g, t in geoms if g.type == _GEOM.mjGEOM_BOX]
    if boxes:
        largest, transform = max(boxes, key=lambda b: np.prod(b[0].size))
        box_rotation = np.empty(9)
        mujoco.mju_quat2Mat(box_rotation, np.array(largest.quat))
        frame = transform[:3, :3] @ box_rotation.reshape(3, 3)
    else:
        frame = head.world[:3, :3].T  # world-aligned at q = 0
    # Snap the frame's axes: z the one closest to up at q = 0, x the one closest to forward.
    world = head.world[:3, :3] @ frame
    z_axis = int(np.argmax(np.abs(world[2])))
    rest = [a for a in range(3) if a != z_axis]
    x_axis = rest[int(np.argmax(np.abs(world[0, rest])))]
    x = frame[:, x_axis] * np.sign(world[0, x_axis])
    z = frame[:, z_axis] * np.sign(world[2, z_axis])
    rotation = np.column_stack([x, np.cross(z, x), z])
    points = [(_geom_corners(g) @ t[:3, :3].T + t[:3, 3]) for g, t in geoms]
    if points:
        local = np.vstack(points) @ rotation
        low, high = local.min(axis=0), local.max(axis=0)
        centre, half = rotation @ ((low + high) / 2.0), (high - low) / 2.0
    else:
        length, width, height = (leg_length * r for r in FALLBACK_FOOT)
        half = np.array([length, width, height]) / 2.0
        centre = rotation @ np.array([0.0, 0.0, -half[2]])
    replacement = None
    if not geoms or len(boxes) != len(geoms):
        replacement = [
            _Geom(
                name=f"{head.link.name}_sole",
                type=_GEOM.mjGEOM_BOX,
                size=_vec(half),
                pos=_vec(centre),
                quat=_quat(rotation),
            )
        ]
    return rotation, centre, half, replacement


# --- joints -----------------------------------------------------------------------------------


def _joint(
    node: _Node, overrides: dict[str, Any], where: Path | None, default_effort: float
) -> _Joint:
    joint = node.joint
    limit = joint.limit
    effort = float(limit.effort) if limit is not None and limit.effort else default_effort
    velocity = float(limit.velocity) if limit is not None and limit.velocity else DEFAULT_VELOCITY
    limited = (
        joint.type != "continuous"
        and limit is not None
        and limit.lower is not None
        and limit.upper is not None
        and float(limit.lower) < float(limit.upper)
    )
    dynamics = joint.dynamics
    urdf_damping = float(dynamics.damping or 0.0) if dynamics is not None else 0.0
    friction = float(dynamics.friction or 0.0) if dynamics is not None else 0.0
    axis = np.array(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), float)
    mimic = joint.mimic
    return _Joint(
        name=joint.name,
        slide=joint.type == "prismatic",
        axis=_vec(axis / np.linalg.norm(axis)),
        range=(float(limit.lower), float(limit.upper)) if limited else None,
        effort=effort,
        velocity=velocity,
        damping=_per_joint(
            overrides.get("damping"),
            joint.name,
            max(urdf_damping, effort / velocity),
            where,
            "damping",
        ),
        frictionloss=friction,
        armature=_per_joint(
            overrides.get("armature"),
            joint.name,
            ARMATURE_PER_TORQUE * effort,
            where,
            "armature",
        ),
        kp=_per_joint(
            overrides.get("kp"), joint.name, effort / SERVO_SATURATION_ERROR, where, "kp"
        ),
        mimic=(
            None
            if mimic is None
            else (mimic.joint, float(mimic.multiplier or 1.0), float(mimic.offset or 0.0))
        ),
    )


def _seed(nodes: list[_Node], joints: tuple[str, ...], ranges: dict[str, Any]) -> dict[str, float]:
    """A bent-knee first IK seed: hip pitch -a, knee 2a, ankle pitch -a about +y at q = 0.

    The knee bends forward (the foot goes back) unless its limits allow only the other way.
    Raises RobotError when a leg has fewer than three pitch joints.
    """
    by_joint = {n.joint.name: n for n in nodes if n.joint is not None}
    pitch = []
    for name in joints:
        node = by_joint[name]
        axis = node.world[:3, :3] @ np.array(
            node.joint.axis if node.joint.axis is not None else (1, 0, 0), float
        )
        if abs(axis[1]) / np.linalg.norm(axis) > PITCH_AXIS_ALIGNMENT:
            pitch.append((name, float(np.sign(axis[1]))))
    if len(pitch) < 3:
        raise RobotError(
            f"the leg {list(joints)} has {len(pitch)} pitch joints; qwalk needs a hip pitch, a "
            "knee and an ankle pitch (axes along y at q = 0)"
        )
    (hip, s_hip), (ankle, s_ankle) = pitch[0], pitch[-1]
    knee, s_knee = pitch[len(pitch) // 2]
    bend = SEED_KNEE_BEND
    knee_range = ranges.get(knee)
    if knee_range is not None and not knee_range[0] <= bend / s_knee <= knee_range[1]:
        bend = -bend
    seed = {name: 0.0 for name in joints}
    seed[hip], seed[knee], seed[ankle] = -bend / 2 / s_hip, bend / s_knee, -bend / 2 / s_ankle
    for name, value in seed.items():
        if ranges.get(name) is not None:
            lo, hi = ranges[name]
            seed[name] = float(np.clip(value, lo, hi))
    return seed


# --- the import -------------------------------------------------------------------------------


def load_urdf_robot(path: str | Path) -> Robot:
    """Import the robot of a URDF file (see the module docstring for what is done).

    Args:
        path: The ``.urdf`` file; an override YAML beside it (:func:`override_path`) is read.

    Raises:
        RobotError: with one line naming what is missing: the file, a floating root, two legs,
            a tree (a parallel loop), masses; or a bad override YAML.
    """
    from qwalk.robots import derive as reach

    path = Path(path).expanduser()
    if not path.is_file():
        raise RobotError(f"{path}: no such URDF file")
    overrides, where = _read_overrides(path)
    urdf = _parse(path)
    root, skip = _tree_root(path, urdf)
    trunk = str(overrides.get("trunk", root))
    nodes = _body_tree(path, urdf, trunk, skip)

    heads = sorted({node.head for node in nodes})
    inertias = {head: _lumped_inertia(nodes, head) for head in heads}
    massless = [nodes[h].link.name for h in heads if inertias[h][0] < MIN_MASS]
    if massless:
        raise RobotError(
            f"{path}: zero masses: links {massless} have no mass (give each, or a link fixed to "
            "it, an <inertial> with a mass > 0)"
        )
    total_mass = sum(m for m, _, _ in inertias.values())
    for index in range(len(nodes)):
        nodes[index].geoms = _collision_geoms(path, nodes, index)

    feet = _find_feet(path, nodes, overrides, where)
    leaders = {n.joint.name: n.joint.mimic.joint for n in nodes if n.joint and n.joint.mimic}
    for side, foot in feet.items():
        mimics = [name for name in foot.joints if name in leaders]
        if mimics:
            raise RobotError(
                f"{path}: parallel loop: the {side} leg joint {mimics[0]!r} mimics "
                f"{leaders[mimics[0]]!r} (a closed-chain leg); qwalk walks non-parallel robots only"
            )

    # Soles: a box per foot, the sole site at the centre of its bottom face.
    ground = min(foot.lowest for foot in feet.values())
    hip_z = min(nodes[_first_moving(nodes, foot)].world[2, 3] for foot in feet.values())
    leg_length = max(hip_z - ground, 1e-3)
    sites, foot_sizes = [], []
    for side, foot in feet.items():
        rotation, centre, half, replacement = _sole(nodes, foot, leg_length)
        if replacement is not None:
            for index, node in enumerate(nodes):
                if node.head == foot.head:
                    node.geoms = replacement if index == foot.head else []
        bottom = centre - rotation[:, 2] * half[2]
        sites.append(
            SiteSpec(
                name=SOLE_SITES[side],
                body=nodes[foot.head].link.name,
                pos=_vec(bottom),
                quat=_quat(rotation),
            )
        )
        foot_sizes.append((2 * half[0], 2 * half[1]))
    sites.append(_imu_site(path, nodes, overrides, where))

    default_effort = DEFAULT_EFFORT_PER_WEIGHT * total_mass * 9.81
    joints = {n.joint.name: _joint(n, overrides, where, default_effort) for n in nodes if n.joint}
    bodies = []
    for index, node in enumerate(nodes):
        mass, com, inertia = inertias.get(index, (0.0, np.zeros(3), np.zeros((3, 3))))
        pos = node.to_parent[:3, 3].copy()
        if index == 0:
            pos[2] -= ground  # the lowest point on z = 0
        bodies.append(
            _Body(
                name=node.link.name,
                parent=node.parent,
                pos=_vec(pos),
                quat=_quat(node.to_parent[:3, :3]),
                joint=joints.get(node.joint.name) if node.joint is not None else None,
                mass=mass,
                ipos=_vec(com),
                fullinertia=(
                    inertia[0, 0],
                    inertia[1, 1],
                    inertia[2, 2],
                    inertia[0, 1],
                    inertia[0, 2],
                    inertia[1, 2],
                ),
                geoms=tuple(node.geoms or ()),
            )
        )
    description = _Description(name=urdf.robot.name or path.stem, bodies=tuple(bodies))

    ranges = {name: joint.range for name, joint in joints.items()}
    leg_joints = {side: feet[side].joints for side in SIDES}
    try:
        ik_seed = {
            k: v for side in SIDES for k, v in _seed(nodes, leg_joints[side], ranges).items()
        }
    except RobotError as error:
        raise RobotError(f"{path}: {error}") from None
    in_legs = {j for side in SIDES for j in leg_joints[side]}
    actuated = [name for name, joint in joints.items() if joint.mimic is None]
    arm_pose = {}
    for name in actuated:
        if name in in_legs:
            continue
        lo, hi = ranges[name] or (-math.inf, math.inf)
        arm_pose[name] = float(np.clip(0.0, lo, hi))
    for name, angle in dict(overrides.get("arm_pose") or {}).items():
        if name not in arm_pose:
            raise RobotError(
                f"{where}: arm_pose names {name!r}, which is not an actuated non-leg joint "
                f"(those are: {', '.join(arm_pose) or 'none'})"
            )
        arm_pose[name] = float(angle)

    top = (
        max(
            float((_geom_corners(g) @ n.world[:3, :3].T + n.world[:3, 3])[:, 2].max())
            for n in nodes
            for g in (n.geoms or [])
        )
        if any(n.geoms for n in nodes)
        else float(max(n.world[2, 3] for n in nodes))
    )
    length = float(np.mean([s[0] for s in foot_sizes]))
    width = float(np.mean([s[1] for s in foot_sizes]))
    robot = Robot(
        name=str(overrides.get("name", description.name)),
        team=str(overrides.get("team", "unknown")),
        height=float(overrides.get("height", top - ground)),
        licence=str(overrides.get("licence", "see the URDF")),
        source=str(overrides.get("source", f"URDF {path.name}, imported by qwalk.robots.urdf")),
        model_path=path.resolve(),
        leg_joints=leg_joints,
        sole_sites=dict(SOLE_SITES),
        imu_site=IMU_SITE,
        trunk_body=trunk,
        pressure_sensors={
            side: tuple(f"{_SIDE_PREFIX[side]}_pressure_{c}" for c in PRESSURE_CORNERS)
            for side in SIDES
        },
        foot_size=(length, width),
        standing_trunk_height=-ground,
        arm_pose=arm_pose,
        ik_seed=ik_seed,
        default_params=WalkParams(),
        search_space={},
        model_source=ModelSource(
            path=path.resolve(), builder=partial(_build_spec, description), add_sites=tuple(sites)
        ),
    )
    robot = finalize_robot(robot)

    # Stance, defaults and search ranges from the kinematics; the overrides have the last word.
    params, seed, standing = reach.derive_default_params(robot)
    try:
        params = params.replace(**dict(overrides.get("default_params") or {}))
    except ParameterError as error:
        raise RobotError(f"{where}: default_params: {error}") from None
    robot = replace(robot, default_params=params, ik_seed=seed, standing_trunk_height=standing)
    own = reach.derive_search_space(robot)
    for name, pair in dict(overrides.get("search_space") or {}).items():
        try:
            lo, hi = (float(v) for v in pair)
        except (TypeError, ValueError):
            raise RobotError(f"{where}: search_space.{name} must be [lo, hi]") from None
        own[str(name)] = (lo, hi)
    missing = [k for k in ROBOT_SEARCH_KEYS if k not in own]
    if missing:
        raise RobotError(f"{path}: no search range for {missing}")
    return replace(robot, search_space=merge_search_space(own, where or path))


def _first_moving(nodes: list[_Node], foot: _Foot) -> int:
    """Index of the link moved by the first joint of a foot's chain (the hip)."""
    first = foot.joints[0]
    return next(i for i, n in enumerate(nodes) if n.joint is not None and n.joint.name == first)


def _imu_site(
    path: Path, nodes: list[_Node], overrides: dict[str, Any], where: Path | None
) -> SiteSpec:
    """The IMU site: on the override's link, a link named *imu* fixed to the trunk, or the trunk."""
    fixed_to_trunk = [i for i, n in enumerate(nodes) if n.head == 0]
    if "imu" in overrides:
        named = [i for i, n in enumerate(nodes) if n.link.name == str(overrides["imu"])]
        if not named:
            raise RobotError(f"{where}: imu names no link {overrides['imu']!r}")
        index = named[0]
    else:
        imu = [i for i in fixed_to_trunk if "imu" in nodes[i].link.name.lower()]
        index = imu[0] if imu else 0
    head = nodes[index].head
    pose = _head_transform(nodes, index)
    return SiteSpec(
        name=IMU_SITE, body=nodes[head].link.name, pos=_vec(pose[:3, 3]), quat=_quat(pose[:3, :3])
    )
