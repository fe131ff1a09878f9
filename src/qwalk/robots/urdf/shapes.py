"""Primitive collision geoms of an imported URDF and the small conversions the import needs."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from qwalk.geometry import quat_from_matrix

__all__ = ["GEOM", "Geom", "box_corners", "geom_corners", "rotation_quat", "vec"]

GEOM = mujoco.mjtGeom
"""MuJoCo's geom types."""


@dataclass(frozen=True, kw_only=True)
class Geom:
    """A primitive collision geom in its body frame (MuJoCo sizes: half extents, radii)."""

    name: str
    type: int
    size: tuple[float, ...]
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]


def rotation_quat(rotation: np.ndarray) -> tuple[float, float, float, float]:
    """(w, x, y, z) of a (3, 3) rotation matrix, as a tuple of floats (for a spec field)."""
    return tuple(float(q) for q in quat_from_matrix(rotation))  # type: ignore[return-value]


def vec(v: np.ndarray) -> tuple[float, float, float]:
    """The first three entries of ``v`` as floats."""
    return (float(v[0]), float(v[1]), float(v[2]))


def box_corners(half: np.ndarray) -> np.ndarray:
    """(8, 3) corners of a box of half extents `half` about the origin."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return signs * half


def geom_corners(geom: Geom) -> np.ndarray:
    """(8, 3) corners of the geom's bounding box, in its body frame."""
    size = np.array(geom.size)
    if geom.type == GEOM.mjGEOM_BOX:
        half = size
    elif geom.type == GEOM.mjGEOM_CYLINDER:
        half = np.array([size[0], size[0], size[1]])
    elif geom.type == GEOM.mjGEOM_CAPSULE:
        half = np.array([size[0], size[0], size[1] + size[0]])
    else:
        half = np.full(3, size[0])
    rotation = np.empty(9)
    mujoco.mju_quat2Mat(rotation, np.array(geom.quat))
    return box_corners(half) @ rotation.reshape(3, 3).T + np.array(geom.pos)
