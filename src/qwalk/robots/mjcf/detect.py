"""The trunk, legs, feet, soles and IMU of an MJCF model, found in its standing pose.

The standing pose is the keyframe ``stand`` or ``home`` if the model has one, else ``qpos0``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import RobotError
from qwalk.geometry import SIDES, quat_from_matrix
from qwalk.robots.build import SiteSpec, colliding
from qwalk.robots.stance import MIN_LEG_JOINTS, bent_knee_seed, sole_box, sole_rotation
from qwalk.robots.urdf.legs import GROUND_TOLERANCE, SOLE_SITES

__all__ = [
    "COLLISION_GROUP",
    "SOLE_SITE_TILT",
    "SOLE_SITE_TOLERANCE",
    "STAND_KEYS",
    "Foot",
    "enable_collisions",
    "find_feet",
    "find_trunk",
    "imu_site",
    "leg_seed",
    "sole_sites",
    "stand_qpos",
    "unique_name",
]

STAND_KEYS = ("stand", "home")
"""Names of the keyframe that holds the standing pose (the first one the model has)."""
COLLISION_GROUP = 3
"""Geom group of the collision geoms in a model whose geoms collide only through contact pairs
(the MuJoCo Menagerie's convention, e.g. Apptronik Apollo)."""
SOLE_SITE_TOLERANCE = 0.002
"""[m] How far the model's own sole site may lie off the sole plane (and outside its outline)."""
SOLE_SITE_TILT = np.radians(5.0)
"""[rad] How far the model's own sole site's z may tilt from up (x from forward) in the
standing pose."""
_HINGE_OR_SLIDE = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))


@dataclass(frozen=True, kw_only=True)
class Foot:
    """A foot: the body of its collision geoms and the leg joints above it, hip first."""

    body: int
    joints: tuple[str, ...]
    lowest: float
    """[m] world z of its lowest collision point in the standing pose."""
    hangs_from: tuple[str, ...] = ()
    """The joints above the leg that both legs share (a waist), held like the arms."""


def stand_qpos(model: mujoco.MjModel) -> np.ndarray:
    """The standing pose: the qpos of keyframe ``stand`` / ``home``, else ``qpos0``."""
    names = [model.key(i).name for i in range(model.nkey)]
    for key in STAND_KEYS:
        if key in names:
            return model.key_qpos[names.index(key)].copy()
    return model.qpos0.copy()


def enable_collisions(spec: mujoco.MjSpec) -> None:
    """Make the group-3 geoms collide when no geom does (a model that collides only through
    ``<contact><pair>`` of its scene file); and give every geom priority 0 so that the floor's
    contact settings hold (qwalk's terrain)."""
    if not any(colliding(g) for g in spec.geoms):
        for geom in spec.geoms:
            if geom.group == COLLISION_GROUP:
                geom.contype, geom.conaffinity = 1, 1
    for geom in spec.geoms:
        geom.priority = 0


def find_trunk(path: Path, model: mujoco.MjModel, named: str | None) -> int:
    """The trunk body: ``named``, else the body with the free joint, else the heaviest child of
    the world."""
    if named is not None:
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, named)
        if body < 0:
            raise RobotError(f"{path}: trunk names no body {named!r}")
        return body
    free = [
        int(model.jnt_bodyid[j])
        for j in range(model.njnt)
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE
    ]
    if len(free) > 1:
        raise RobotError(f"{path}: {len(free)} free joints; name the trunk body (trunk:)")
    if free:
        return free[0]
    roots = [b for b in range(1, model.nbody) if model.body_parentid[b] == 0]
    if not roots:
        raise RobotError(f"{path}: no body below the world body; qwalk needs a robot")
    return max(roots, key=lambda b: model.body_subtreemass[b])


def _chain(model: mujoco.MjModel, body: int, trunk: int) -> tuple[str, ...] | None:
    """The hinge and slide joints from below ``trunk`` down to ``body``, trunk first (None if
    ``body`` is not below the trunk)."""
    joints: list[str] = []
    while body != trunk:
        if body == 0:
            return None
        first = model.body_jntadr[body]
        for j in reversed(range(first, first + model.body_jntnum[body])):
            if int(model.jnt_type[j]) in _HINGE_OR_SLIDE:
                joints.append(model.joint(j).name)
        body = int(model.body_parentid[body])
    return tuple(reversed(joints))


def _geom_points(model: mujoco.MjModel, data: mujoco.MjData, geom: int) -> np.ndarray:
    """(8, 3) world corners of the bounding box of ``geom``."""
    centre, half = model.geom_aabb[geom, :3], model.geom_aabb[geom, 3:]
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    local = centre + signs * half
    return local @ data.geom_xmat[geom].reshape(3, 3).T + data.geom_xpos[geom]


def collision_geoms(model: mujoco.MjModel, body: int) -> list[int]:
    """The colliding geoms of ``body``."""
    first = model.body_geomadr[body]
    return [
        g
        for g in range(first, first + model.body_geomnum[body])
        if model.geom_contype[g] or model.geom_conaffinity[g]
    ]


def _lowest(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> float | None:
    geoms = collision_geoms(model, body)
    if not geoms:
        return None
    return float(min(_geom_points(model, data, g)[:, 2].min() for g in geoms))


def find_feet(
    path: Path, model: mujoco.MjModel, data: mujoco.MjData, trunk: int, hint: str
) -> dict[str, Foot]:
    """The two bodies lowest in the standing pose (within GROUND_TOLERANCE) at the end of at
    least MIN_LEG_JOINTS joints from the trunk; the one at +y of the trunk is the left foot."""
    lowest = {b: _lowest(model, data, b) for b in range(1, model.nbody)}
    below = {b: z for b, z in lowest.items() if z is not None and _chain(model, b, trunk)}
    if not below:
        raise RobotError(f"{path}: no colliding geoms below the trunk body")
    ground = min(below.values())
    feet, short = [], []
    for body, z in sorted(below.items(), key=lambda item: item[1]):
        joints = _chain(model, body, trunk) or ()
        if z > ground + GROUND_TOLERANCE:
            continue
        if len(joints) < MIN_LEG_JOINTS:
            short.append(f"{model.body(body).name!r} ({len(joints)} joints)")
        elif all(foot.joints != joints for foot in feet):
            feet.append(Foot(body=body, joints=joints, lowest=z))
    if len(feet) != 2:
        found = ", ".join(repr(model.body(f.body).name) for f in feet) or "none"
        too_short = f"; legs of fewer joints: {', '.join(short)}" if short else ""
        raise RobotError(
            f"{path}: no two legs: {len(feet)} bodies touch the ground in the standing pose at "
            f"the end of >= {MIN_LEG_JOINTS} joints from the trunk ({found}){too_short}; "
            f"name the feet in {hint} (soles: {{left: BODY, right: BODY}})"
        )
    return _sided(path, model, data, trunk, feet)


def named_feet(
    path: Path, model: mujoco.MjModel, data: mujoco.MjData, trunk: int, named: dict[str, Any]
) -> dict[str, Foot]:
    """The feet of the bodies named per side (``soles:`` of the config)."""
    feet = {}
    for side in SIDES:
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, str(named[side]))
        joints = _chain(model, body, trunk) if body >= 0 else None
        if not joints:
            raise RobotError(f"{path}: soles.{side} names no body below the trunk: {named[side]!r}")
        lowest = _lowest(model, data, body)
        if lowest is None:
            raise RobotError(f"{path}: the {side} foot {named[side]!r} has no colliding geoms")
        feet[side] = Foot(body=body, joints=joints, lowest=lowest)
    return feet


def _sided(
    path: Path, model: mujoco.MjModel, data: mujoco.MjData, trunk: int, feet: list[Foot]
) -> dict[str, Foot]:
    trunk_rot = data.xmat[trunk].reshape(3, 3)
    y = [float((trunk_rot.T @ (data.xpos[f.body] - data.xpos[trunk]))[1]) for f in feet]
    if abs(y[0] - y[1]) < 1e-6:
        raise RobotError(f"{path}: no two legs: both feet lie at the same y")
    left, right = (feet[0], feet[1]) if y[0] > y[1] else (feet[1], feet[0])
    # In a tree the joints both chains hold are the path from the trunk to where they branch:
    # a waist between a free-floating torso and the hips (the Booster T1). The trunk stays the
    # free body, and the waist is held like the arms (`_arm_pose`, frozen in the IK's model).
    held = 0
    while held < min(len(left.joints), len(right.joints)) and (
        left.joints[held] == right.joints[held]
    ):
        held += 1
    return {side: _below(path, foot, held) for side, foot in (("left", left), ("right", right))}


def _below(path: Path, foot: Foot, held: int) -> Foot:
    """``foot`` with its first ``held`` joints (shared with the other leg) left out."""
    if not held:
        return foot
    joints = foot.joints[held:]
    if len(joints) < MIN_LEG_JOINTS:
        raise RobotError(
            f"{path}: below the joints both legs hang from {list(foot.joints[:held])}, a leg has "
            f"{len(joints)} joints {list(joints)}; a leg needs at least {MIN_LEG_JOINTS}"
        )
    return replace(foot, joints=joints, hangs_from=foot.joints[:held])


def sole_sites(
    model: mujoco.MjModel, data: mujoco.MjData, feet: dict[str, Foot]
) -> tuple[dict[str, str], list[SiteSpec], tuple[float, float]]:
    """The sole site of each foot, the sites to add for them, and the mean (length, width) [m]
    of the soles.

    A sole is the bottom of the box around the foot's collision geoms, in the frame of its
    largest box geom (else of the body) snapped to the world axes. The model's own sole site is
    kept (:func:`_own_sole`); else a new site goes at the bottom centre of that box.
    """
    names, sites, sizes = {}, [], []
    for side, foot in feet.items():
        body_rot = data.xmat[foot.body].reshape(3, 3)
        body_pos = data.xpos[foot.body]
        geoms = collision_geoms(model, foot.body)
        points = np.vstack([(_geom_points(model, data, g) - body_pos) @ body_rot for g in geoms])
        boxes = [g for g in geoms if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX]
        frame = np.eye(3)
        if boxes:
            largest = max(boxes, key=lambda g: float(np.prod(model.geom_size[g])))
            frame = body_rot.T @ data.geom_xmat[largest].reshape(3, 3)
        rotation = sole_rotation(frame, body_rot)
        centre, half = sole_box(points, rotation)
        bottom = centre - rotation[:, 2] * half[2]
        sizes.append((2.0 * half[0], 2.0 * half[1]))
        own = _own_sole(model, data, foot, rotation, bottom, half)
        if own is not None:
            names[side] = own
            continue
        names[side] = unique_name(model, mujoco.mjtObj.mjOBJ_SITE, SOLE_SITES[side])
        sites.append(
            SiteSpec(
                name=names[side],
                body=model.body(foot.body).name,
                pos=tuple(float(v) for v in bottom),
                quat=tuple(float(v) for v in quat_from_matrix(rotation)),
            )
        )
    length, width = (float(np.mean([size[i] for size in sizes])) for i in range(2))
    return names, sites, (length, width)


def _own_sole(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    foot: Foot,
    rotation: np.ndarray,
    bottom: np.ndarray,
    half: np.ndarray,
) -> str | None:
    """The foot body's own site whose name contains ``sole``, if it is a sole frame: on the
    sole plane and inside its outline (within SOLE_SITE_TOLERANCE) and z up, x forward (within
    SOLE_SITE_TILT) in the standing pose. The sole box is ``rotation`` (3, 3) in the body
    frame, its bottom centre ``bottom`` (3,) [m] and half extents ``half`` (3,) [m].

    The model's author placed it (the built-in robots: under the ankle, where the URDF's sole
    frame is, up to 13 mm from the box centre), so it wins over the box centre."""
    for site in range(model.nsite):
        if model.site_bodyid[site] != foot.body or "sole" not in model.site(site).name.lower():
            continue
        local = rotation.T @ (model.site_pos[site] - bottom)
        axes = data.site_xmat[site].reshape(3, 3)
        if (
            abs(local[2]) <= SOLE_SITE_TOLERANCE
            and np.all(np.abs(local[:2]) <= half[:2] + SOLE_SITE_TOLERANCE)
            and min(axes[2, 2], axes[0, 0]) >= np.cos(SOLE_SITE_TILT)
        ):
            return model.site(site).name
    return None


def imu_site(model: mujoco.MjModel, trunk: int, named: str | None) -> tuple[str, SiteSpec | None]:
    """The IMU site: ``named``; else a site of the trunk body whose name contains ``imu``; else a
    new site at the trunk origin (returned to be added)."""
    if named is not None:
        return named, None
    for s in range(model.nsite):
        if model.site_bodyid[s] == trunk and "imu" in model.site(s).name.lower():
            return model.site(s).name, None
    name = unique_name(model, mujoco.mjtObj.mjOBJ_SITE, "imu")
    return name, SiteSpec(name=name, body=model.body(trunk).name, pos=(0.0, 0.0, 0.0))


def unique_name(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> str:
    """``name``, or ``qwalk_<name>`` if the model has an object of that kind and name."""
    return name if mujoco.mj_name2id(model, kind, name) < 0 else f"qwalk_{name}"


def leg_seed(
    path: Path, model: mujoco.MjModel, data: mujoco.MjData, feet: dict[str, Foot]
) -> dict[str, float]:
    """The bent-knee IK seed of both legs (their axes in the standing pose), left first.

    Raises:
        RobotError: a leg without three pitch joints or of fewer than six joints
            (:func:`~qwalk.robots.stance.bent_knee_seed`), the message led by ``path``.
    """
    seed = {}
    for foot in feet.values():
        axes, ranges = [], {}
        for name in foot.joints:
            joint = model.joint(name).id
            axes.append((name, data.xaxis[joint].copy()))
            if model.jnt_limited[joint]:
                ranges[name] = (float(model.jnt_range[joint, 0]), float(model.jnt_range[joint, 1]))
        try:
            seed.update(bent_knee_seed(axes, ranges))
        except RobotError as error:
            raise RobotError(f"{path}: {error}") from None
    return seed
