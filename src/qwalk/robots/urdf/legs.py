"""The legs of an imported URDF, found at q = 0, and the sites and seed that follow from them.

The feet are the leaf links lowest above the ground (within :data:`GROUND_TOLERANCE`), each at the
end of a chain of at least :data:`MIN_LEG_JOINTS` moving joints from the trunk; the one at +y is
the left leg. The sole site is put at the centre of the bottom face of the foot's box, x forward
and z up; the IMU site at the origin of a link fixed to the trunk whose name contains ``imu``, else
at the trunk origin.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import RobotError, RobotWarning
from qwalk.geometry import SIDES
from qwalk.robots.build import SiteSpec
from qwalk.robots.stance import (
    MIN_LEG_JOINTS,
    PITCH_AXIS_ALIGNMENT,
    SEED_KNEE_BEND,
    bent_knee_seed,
    sole_box,
    sole_rotation,
)
from qwalk.robots.urdf.shapes import GEOM, Geom, geom_corners, rotation_quat, vec
from qwalk.robots.urdf.tree import Node, head_transform

__all__ = [
    "FALLBACK_FOOT",
    "GROUND_TOLERANCE",
    "IMU_SITE",
    "MIN_LEG_JOINTS",
    "PITCH_AXIS_ALIGNMENT",
    "SEED_KNEE_BEND",
    "SOLE_SITES",
    "Foot",
    "check_serial_legs",
    "find_feet",
    "ground_height",
    "ik_seed",
    "imu_site",
    "sole_sites",
]

GROUND_TOLERANCE = 0.01
"""[m] A leaf link whose lowest point is this close to the robot's lowest point touches the
ground at q = 0."""
FALLBACK_FOOT = (0.35, 0.2, 0.04)
"""Length, width and height of the box sole of a foot without geometry, in leg lengths."""
MIN_SOLE_RATIO = 0.25
"""A sole shorter or narrower than this share of :data:`FALLBACK_FOOT`'s is widened to that
size about its centre: a foot whose only geometry is a stand-in (a capsule down to the sole
frame, for a missing mesh and a placeholder inertia) would stand on a point."""

SOLE_SITES = {"left": "l_sole", "right": "r_sole"}
"""Names of the sole sites the import adds."""
IMU_SITE = "imu"
"""Name of the IMU site the import adds."""


@dataclass(frozen=True, kw_only=True)
class Foot:
    """A foot: its moving body, the leaf link that named it, its chain and its sole."""

    head: int
    leaf: str
    joints: tuple[str, ...]
    lowest: float
    """[m] lowest z of the foot at q = 0 in the trunk frame."""


def lowest_z(nodes: list[Node], head: int) -> float:
    """Lowest z [m] of the geometry (else of the link origins) fixed to moving body `head`."""
    points = []
    for node in nodes:
        if node.head != head:
            continue
        points.append(node.world[:3, 3])
        for geom in node.geoms or []:
            points.extend(geom_corners(geom) @ node.world[:3, :3].T + node.world[:3, 3])
    return float(min(p[2] for p in points))


def chain(nodes: list[Node], index: int) -> tuple[str, ...]:
    """Moving joints from the trunk down to link `index`, trunk first."""
    joints = []
    while index > 0:
        if nodes[index].joint is not None:
            joints.append(nodes[index].joint.name)
        index = nodes[index].parent
    return tuple(reversed(joints))


def find_feet(
    path: Path, nodes: list[Node], overrides: dict[str, Any], where: Path | None
) -> dict[str, Foot]:
    """The left and right foot: named in the overrides, else the lowest leaves at q = 0.

    Raises:
        RobotError: no two feet found or named, or a leg of fewer than :data:`MIN_LEG_JOINTS`
            joints below the ones both legs share (a waist, held like the arms).
    """
    hint = where.name if where else f"{path.name}.yaml"
    named = _named_feet(nodes, overrides, where)
    feet = _below_shared(
        _feet_of(nodes, named, where) if named else _lowest_feet(path, nodes, hint)
    )
    for side, foot in feet.items():
        if len(foot.joints) < MIN_LEG_JOINTS:
            raise RobotError(
                f"{path}: the {side} leg to {foot.leaf!r} has {len(foot.joints)} joints "
                f"{list(foot.joints)}; a leg needs at least {MIN_LEG_JOINTS}"
            )
    return feet


def _below_shared(feet: dict[str, Foot]) -> dict[str, Foot]:
    """The feet with the joints both chains share left out: a waist between the trunk and the
    hips, which the loader holds like the arms (and the IK freezes at that angle). In a tree the
    shared joints are the common start of both chains."""
    left, right = feet["left"].joints, feet["right"].joints
    held = 0
    while held < min(len(left), len(right)) and left[held] == right[held]:
        held += 1
    return {side: replace(foot, joints=foot.joints[held:]) for side, foot in feet.items()}


def _named_feet(
    nodes: list[Node], overrides: dict[str, Any], where: Path | None
) -> dict[str, Any] | None:
    """The foot link per side that the overrides name (``soles``, or the last ``legs`` joint)."""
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
    return named


def _feet_of(nodes: list[Node], named: dict[str, Any], where: Path | None) -> dict[str, Foot]:
    """The feet of the links named per side."""
    by_name = {node.link.name: i for i, node in enumerate(nodes)}
    feet = {}
    for side in SIDES:
        link = str(named[side])
        if link not in by_name:
            raise RobotError(f"{where}: soles.{side} names no link {link!r}")
        index = by_name[link]
        head = nodes[index].head
        feet[side] = Foot(
            head=head, leaf=link, joints=chain(nodes, index), lowest=lowest_z(nodes, head)
        )
    return feet


def _lowest_feet(path: Path, nodes: list[Node], hint: str) -> dict[str, Foot]:
    """The two leaves lowest at q = 0 at the end of a leg, the one at +y on the left."""
    leaves = [i for i in range(len(nodes)) if not any(n.parent == i for n in nodes)]
    lowest = {i: lowest_z(nodes, nodes[i].head) for i in leaves}
    ground = min(lowest.values())
    candidates: dict[int, int] = {}
    short = []
    for i in sorted(leaves, key=lambda i: (lowest[i], nodes[i].link.name)):
        if lowest[i] > ground + GROUND_TOLERANCE:
            continue
        if len(chain(nodes, i)) >= MIN_LEG_JOINTS:
            candidates.setdefault(nodes[i].head, i)
        else:
            short.append(f"{nodes[i].link.name!r} ({len(chain(nodes, i))} joints)")
    if len(candidates) != 2:
        found = ", ".join(repr(nodes[i].link.name) for i in candidates.values()) or "none"
        too_short = f"; legs of fewer joints: {', '.join(short)}" if short else ""
        raise RobotError(
            f"{path}: no two legs: {len(candidates)} leaf link(s) touch the ground at q = 0 "
            f"at the end of >= {MIN_LEG_JOINTS} joints from the trunk ({found}){too_short}; "
            f"name the feet in {hint} (soles: {{left: LINK, right: LINK}})"
        )
    found_feet = [
        Foot(head=h, leaf=nodes[i].link.name, joints=chain(nodes, i), lowest=lowest[i])
        for h, i in candidates.items()
    ]
    found_feet.sort(key=lambda f: -nodes[f.head].world[1, 3])
    feet = dict(zip(SIDES, found_feet, strict=True))
    if nodes[feet["left"].head].world[1, 3] <= nodes[feet["right"].head].world[1, 3]:
        raise RobotError(f"{path}: no two legs: both feet lie at the same y at q = 0")
    return feet


def check_serial_legs(path: Path, nodes: list[Node], feet: dict[str, Foot]) -> None:
    """Raise a RobotError if a leg joint mimics another (a closed-chain, parallel leg)."""
    leaders = {n.joint.name: n.joint.mimic.joint for n in nodes if n.joint and n.joint.mimic}
    for side, foot in feet.items():
        mimics = [name for name in foot.joints if name in leaders]
        if mimics:
            raise RobotError(
                f"{path}: parallel loop: the {side} leg joint {mimics[0]!r} mimics "
                f"{leaders[mimics[0]]!r} (a closed-chain leg); qwalk walks non-parallel robots only"
            )


def ground_height(feet: dict[str, Foot]) -> float:
    """[m] z of the lowest point of the feet at q = 0, in the trunk frame."""
    return min(foot.lowest for foot in feet.values())


def sole_sites(
    path: Path, nodes: list[Node], feet: dict[str, Foot]
) -> tuple[list[SiteSpec], tuple[float, float]]:
    """The sole sites (a box per foot, the site at the centre of its bottom face) and the mean
    (length, width) [m] of the soles.

    A foot whose geoms are not all boxes gets one box sole instead of them (``nodes`` change);
    so does one whose sole would be smaller than :data:`MIN_SOLE_RATIO` of the fallback's, with
    a RobotWarning.
    """
    ground = ground_height(feet)
    hip_z = min(nodes[_first_moving(nodes, foot)].world[2, 3] for foot in feet.values())
    leg_length = max(hip_z - ground, 1e-3)
    sites, foot_sizes, widened = [], [], []
    for side, foot in feet.items():
        sole = _sole(nodes, foot, leg_length)
        rotation, centre, half = sole.rotation, sole.centre, sole.half
        if sole.spanned is not None:
            widened.append(f"{nodes[foot.head].link.name!r} {sole.spanned}")
        if sole.replacement is not None:
            for index, node in enumerate(nodes):
                if node.head == foot.head:
                    node.geoms = sole.replacement if index == foot.head else []
        bottom = centre - rotation[:, 2] * half[2]
        sites.append(
            SiteSpec(
                name=SOLE_SITES[side],
                body=nodes[foot.head].link.name,
                pos=vec(bottom),
                quat=rotation_quat(rotation),
            )
        )
        foot_sizes.append((2 * half[0], 2 * half[1]))
    if widened:
        fallback = _fallback_half(leg_length)
        warnings.warn(
            f"{path}: the collision geometry of the feet spans only {', '.join(widened)}; soles "
            f"of {2 * fallback[0]:.3f} x {2 * fallback[1]:.3f} m stand in (a box collision on "
            "each foot link gives the real ones)",
            RobotWarning,
            stacklevel=2,
        )
    length = float(np.mean([s[0] for s in foot_sizes]))
    width = float(np.mean([s[1] for s in foot_sizes]))
    return sites, (length, width)


def ik_seed(
    path: Path, nodes: list[Node], leg_joints: dict[str, tuple[str, ...]], ranges: dict[str, Any]
) -> dict[str, float]:
    """The bent-knee seed (:func:`_seed`) of both legs, left first."""
    try:
        return {k: v for side in SIDES for k, v in _seed(nodes, leg_joints[side], ranges).items()}
    except RobotError as error:
        raise RobotError(f"{path}: {error}") from None


def _first_moving(nodes: list[Node], foot: Foot) -> int:
    """Index of the link moved by the first joint of a foot's chain (the hip)."""
    first = foot.joints[0]
    return next(i for i, n in enumerate(nodes) if n.joint is not None and n.joint.name == first)


@dataclass(frozen=True, kw_only=True)
class _Sole:
    """A foot's sole box in the foot body frame: ``rotation`` (3, 3), ``centre`` (3,) and
    ``half`` extents (3,) [m]; the geoms that replace the foot's (None: keep them, all boxes);
    and what the foot's own geometry spanned when it was too small to stand on (else None)."""

    rotation: np.ndarray
    centre: np.ndarray
    half: np.ndarray
    replacement: list[Geom] | None
    spanned: str | None = None


def _fallback_half(leg_length: float) -> np.ndarray:
    """[m] (length, width) / 2 of the sole that stands in for a missing or tiny one."""
    return np.array(FALLBACK_FOOT[:2]) * leg_length / 2.0


def _sole(nodes: list[Node], foot: Foot, leg_length: float) -> _Sole:
    """The sole box of a foot: around its collision geoms, or of FALLBACK_FOOT size where it has
    none or they span less than :data:`MIN_SOLE_RATIO` of that in length or width (a point)."""
    head = nodes[foot.head]
    members = [i for i, n in enumerate(nodes) if n.head == foot.head]
    in_head = [(i, head_transform(nodes, i)) for i in members]
    geoms = [(g, t) for i, t in in_head for g in (nodes[i].geoms or [])]
    boxes = [(g, t) for g, t in geoms if g.type == GEOM.mjGEOM_BOX]
    if boxes:
        largest, transform = max(boxes, key=lambda b: np.prod(b[0].size))
        box_rotation = np.empty(9)
        mujoco.mju_quat2Mat(box_rotation, np.array(largest.quat))
        frame = transform[:3, :3] @ box_rotation.reshape(3, 3)
    else:
        frame = head.world[:3, :3].T  # world-aligned at q = 0
    rotation = sole_rotation(frame, head.world[:3, :3])
    points = [(geom_corners(g) @ t[:3, :3].T + t[:3, 3]) for g, t in geoms]
    if points:
        centre, half = sole_box(np.vstack(points), rotation)
    else:
        length, width, height = (leg_length * r for r in FALLBACK_FOOT)
        half = np.array([length, width, height]) / 2.0
        centre = rotation @ np.array([0.0, 0.0, -half[2]])
    fallback = _fallback_half(leg_length)
    if np.any(half[:2] < MIN_SOLE_RATIO * fallback):
        spanned = f"{2 * half[0]:.3f} x {2 * half[1]:.3f} m"
        half = np.concatenate([np.maximum(half[:2], fallback), half[2:]])
        return _Sole(
            rotation=rotation,
            centre=centre,
            half=half,
            replacement=[_sole_geom(head, centre, half, rotation)],
            spanned=spanned,
        )
    replacement = None
    if not geoms or len(boxes) != len(geoms):
        replacement = [_sole_geom(head, centre, half, rotation)]
    return _Sole(rotation=rotation, centre=centre, half=half, replacement=replacement)


def _sole_geom(head: Node, centre: np.ndarray, half: np.ndarray, rotation: np.ndarray) -> Geom:
    """The box sole that replaces a foot's geoms."""
    return Geom(
        name=f"{head.link.name}_sole",
        type=GEOM.mjGEOM_BOX,
        size=vec(half),
        pos=vec(centre),
        quat=rotation_quat(rotation),
    )


def imu_site(
    path: Path, nodes: list[Node], overrides: dict[str, Any], where: Path | None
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
    pose = head_transform(nodes, index)
    return SiteSpec(
        name=IMU_SITE,
        body=nodes[head].link.name,
        pos=vec(pose[:3, 3]),
        quat=rotation_quat(pose[:3, :3]),
    )


def _seed(nodes: list[Node], joints: tuple[str, ...], ranges: dict[str, Any]) -> dict[str, float]:
    """The :func:`~qwalk.robots.stance.bent_knee_seed` of a leg, its axes at q = 0."""
    by_joint = {n.joint.name: n for n in nodes if n.joint is not None}
    axes = []
    for name in joints:
        node = by_joint[name]
        axis = node.joint.axis if node.joint.axis is not None else (1, 0, 0)
        axes.append((name, node.world[:3, :3] @ np.array(axis, float)))
    return bent_knee_seed(axes, ranges)
