"""Fused angles (Allgeuer & Behnke): the body orientation as yaw, pitch, roll and hemisphere, in
which the stabilizer measures how the trunk tips."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from qwalk.errors import ParameterError
from qwalk.geometry import Frame, clamp, quat_of_rotation

__all__ = [
    "FusedAngles",
    "asin_clamped",
    "fused_from_frame",
    "fused_from_matrix",
    "fused_from_quat",
    "quat_from_fused",
]


class FusedAngles(NamedTuple):
    """Fused angles of a rotation (Allgeuer & Behnke, "Fused Angles: A Representation of Body
    Orientation for Balance", IROS 2015).

    Attributes:
        yaw: fused yaw ψ [rad] in (−π, π], the heading of the tilt-free part.
        pitch: fused pitch θ [rad] in [−π/2, π/2]; positive tips the body's z axis towards +x.
        roll: fused roll φ [rad] in [−π/2, π/2]; positive tips the body's z axis towards −y.
        hemi: +1 if the body's z axis points up (tilt ≤ π/2), else −1.
    """

    yaw: float
    pitch: float
    roll: float
    hemi: int


def asin_clamped(value: float) -> float:
    """``asin`` of ``value`` clamped to [−1, 1] (rounding may push a sine just past it) [rad]."""
    return math.asin(clamp(value, -1.0, 1.0))


def fused_from_quat(quat: np.ndarray | tuple[float, ...]) -> FusedAngles:
    """Fused angles of the unit quaternion ``quat = (w, x, y, z)`` (MuJoCo order, body to world).

    ``θ = asin(2(wy − xz))``, ``φ = asin(2(wx + yz))``, ``ψ = 2·atan2(z, w)`` wrapped to
    (−π, π], ``hemi = sign(w² + z² − ½)`` (the sign of the world-z component of the body z axis).
    """
    w, x, y, z = quat.tolist() if isinstance(quat, np.ndarray) else (float(c) for c in quat)
    return _fused(w, x, y, z)


def _fused(w: float, x: float, y: float, z: float) -> FusedAngles:
    """:func:`fused_from_quat` of the quaternion's four floats."""
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if norm == 0.0:
        raise ParameterError("fused angles of a zero quaternion")
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    yaw = math.remainder(2.0 * math.atan2(z, w), 2.0 * math.pi)
    hemi = 1 if w * w + z * z >= 0.5 else -1
    return FusedAngles(
        yaw, asin_clamped(2.0 * (w * y - x * z)), asin_clamped(2.0 * (w * x + y * z)), hemi
    )


def fused_from_matrix(rotation: np.ndarray) -> FusedAngles:
    """Fused angles of a (3, 3) rotation matrix (body to world): ``θ = asin(−R₂₀)``,
    ``φ = asin(R₂₁)``, yaw and hemisphere via the quaternion."""
    rows = np.asarray(rotation, dtype=float)[:3, :3].tolist()
    return _fused(*quat_of_rotation(*rows[0], *rows[1], *rows[2]))


def fused_from_frame(frame: Frame) -> FusedAngles:
    """:func:`fused_from_matrix` of the rotation of a `~qwalk.geometry.Frame`."""
    (r00, r01, r02, _), (r10, r11, r12, _), (r20, r21, r22, _) = frame
    return _fused(*quat_of_rotation(r00, r01, r02, r10, r11, r12, r20, r21, r22))


def quat_from_fused(angles: FusedAngles | tuple[float, float, float, int]) -> np.ndarray:
    """(4,) unit quaternion (w, x, y, z) of fused angles ``(yaw, pitch, roll, hemi)``.

    The rotation is the yaw ψ about world z after a tilt by α about the horizontal axis
    ``(cos γ, sin γ, 0)`` with ``sin α = √(sin²θ + sin²φ)`` (α > π/2 when ``hemi < 0``) and
    ``γ = atan2(sin θ, sin φ)``. Pitch and roll whose sines square to more than 1 are scaled down
    onto the boundary of the valid region.
    """
    yaw, pitch, roll, hemi = angles
    s_pitch, s_roll = math.sin(pitch), math.sin(roll)
    crit = s_pitch * s_pitch + s_roll * s_roll
    if crit > 1.0:
        scale = 1.0 / math.sqrt(crit)
        s_pitch, s_roll, crit = s_pitch * scale, s_roll * scale, 1.0
    alpha = math.asin(math.sqrt(crit))
    if hemi < 0:
        alpha = math.pi - alpha
    gamma = math.atan2(s_pitch, s_roll)
    ch, sh = math.cos(0.5 * alpha), math.sin(0.5 * alpha)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    cg, sg = math.cos(gamma), math.sin(gamma)
    # q_yaw ⊗ q_tilt with q_yaw = (cy, 0, 0, sy), q_tilt = (ch, cg·sh, sg·sh, 0).
    return np.array((cy * ch, sh * (cy * cg - sy * sg), sh * (cy * sg + sy * cg), sy * ch))
