"""What both imports (URDF and MJCF) derive the same way from a robot's legs and feet.

- :func:`bent_knee_seed`: the first IK seed, hip pitch -a, knee 2a, ankle pitch -a about +y;
  it refuses a leg of fewer than :data:`FULL_LEG_JOINTS` joints, naming the one it lacks;
- :func:`sole_rotation` and :func:`sole_box`: the sole frame of a foot (its axes snapped to the
  world's: z the one closest to up, x the one closest to forward) and the box, in that frame,
  around the foot's collision geometry, whose bottom centre is the sole site.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from qwalk.errors import RobotError

__all__ = [
    "FULL_LEG_JOINTS",
    "MIN_LEG_JOINTS",
    "PITCH_AXIS_ALIGNMENT",
    "SEED_KNEE_BEND",
    "bent_knee_seed",
    "sole_box",
    "sole_rotation",
]

MIN_LEG_JOINTS = 5
"""Moving joints a chain from the trunk to a foot needs to be detected as a leg (a leg of five
is found, then refused by name: :data:`FULL_LEG_JOINTS`)."""
FULL_LEG_JOINTS = 6
"""Joints a leg needs to walk: the IK places the sole in position and orientation (six
constraints). A five-joint leg (the Unitree H1 has no ankle roll) is refused: under qwalk's IK,
which weighs all six alike, the H1 fell within 1.8 s at 0, 0.1 and 0.2 m/s."""
_AXIS_KINDS = ("roll", "pitch", "yaw")
LEG_ROLES = ("hip yaw", "hip roll", "hip pitch", "knee", "ankle pitch", "ankle roll")
"""The joints of a full leg, hip to ankle; the name of the one a short leg lacks is one of these."""
PITCH_AXIS_ALIGNMENT = 0.7
"""|axis . y| above which a leg joint in the detection pose counts as a pitch joint."""
SEED_KNEE_BEND = 0.8
"""[rad] Knee bend of the first IK seed (hip and ankle pitch take half of it each)."""


def bent_knee_seed(
    axes: Sequence[tuple[str, np.ndarray]], ranges: Mapping[str, tuple[float, float] | None]
) -> dict[str, float]:
    """A bent-knee first IK seed of one leg: hip pitch -a, knee 2a, ankle pitch -a about +y.

    Args:
        axes: (joint name, world axis) of the leg's joints, hip to ankle, in the detection pose.
        ranges: joint name -> (lo, hi) [rad] (None or missing: unlimited).

    The knee bends forward (the foot goes back) unless its limits allow only the other way.
    Raises RobotError when a leg has fewer than three pitch joints or fewer than
    :data:`FULL_LEG_JOINTS` joints.
    """
    pitch = [
        (name, float(np.sign(axis[1])))
        for name, axis in axes
        if abs(axis[1]) / np.linalg.norm(axis) > PITCH_AXIS_ALIGNMENT
    ]
    joints = [name for name, _ in axes]
    if len(pitch) < 3:
        raise RobotError(
            f"the leg {joints} has {len(pitch)} pitch joints; qwalk needs a hip pitch, a "
            "knee and an ankle pitch (axes along y)"
        )
    if len(joints) < FULL_LEG_JOINTS:
        raise RobotError(
            f"the leg {joints} has {len(joints)} joints and no {_missing_role(axes)}; qwalk "
            f"needs {FULL_LEG_JOINTS} to place the sole in position and orientation "
            f"({', '.join(LEG_ROLES)})"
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


def _missing_role(axes: Sequence[tuple[str, np.ndarray]]) -> str:
    """The first of :data:`LEG_ROLES` that no joint of a leg with three pitch joints fills: each
    joint is a yaw, roll or pitch joint by the largest component of its world axis, a roll joint
    above the knee (the middle pitch joint) the hip roll, below it the ankle roll."""
    kinds = [_AXIS_KINDS[int(np.argmax(np.abs(axis)))] for _, axis in axes]
    pitches = [i for i, kind in enumerate(kinds) if kind == "pitch"]
    knee = pitches[len(pitches) // 2]
    found = {"hip pitch", "knee", "ankle pitch"}
    found |= {"hip yaw" for kind in kinds if kind == "yaw"}
    found |= {"hip roll" if i < knee else "ankle roll" for i, k in enumerate(kinds) if k == "roll"}
    return next(role for role in LEG_ROLES if role not in found)


def sole_rotation(frame: np.ndarray, body_to_world: np.ndarray) -> np.ndarray:
    """(3, 3) rotation of the sole in the foot body: the axes of ``frame`` (a rotation in the
    body) snapped so that z is the one closest to world up and x the one closest to forward,
    with the foot body turned by ``body_to_world`` (3, 3)."""
    world = body_to_world @ frame
    z_axis = int(np.argmax(np.abs(world[2])))
    rest = [a for a in range(3) if a != z_axis]
    x_axis = rest[int(np.argmax(np.abs(world[0, rest])))]
    x = frame[:, x_axis] * np.sign(world[0, x_axis])
    z = frame[:, z_axis] * np.sign(world[2, z_axis])
    return np.column_stack([x, np.cross(z, x), z])


def sole_box(points: np.ndarray, rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(centre (3,), half extents (3,)) in the body frame of the box, turned by ``rotation``,
    around ``points`` (n, 3) given in the body frame."""
    local = points @ rotation
    low, high = local.min(axis=0), local.max(axis=0)
    return rotation @ ((low + high) / 2.0), (high - low) / 2.0
