"""What both imports (URDF and MJCF) derive the same way from a robot's legs and feet.

- :func:`bent_knee_seed`: the first IK seed, hip pitch -a, knee 2a, ankle pitch -a about +y;
- :func:`sole_rotation` and :func:`sole_box`: the sole frame of a foot (its axes snapped to the
  world's: z the one closest to up, x the one closest to forward) and the box, in that frame,
  around the foot's collision geometry, whose bottom centre is the sole site.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from qwalk.errors import RobotError

__all__ = [
    "MIN_LEG_JOINTS",
    "PITCH_AXIS_ALIGNMENT",
    "SEED_KNEE_BEND",
    "bent_knee_seed",
    "sole_box",
    "sole_rotation",
]

MIN_LEG_JOINTS = 5
"""Moving joints a leg needs between the trunk and its foot."""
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
    Raises RobotError when a leg has fewer than three pitch joints.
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
