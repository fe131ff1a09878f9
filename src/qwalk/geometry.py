"""Frames and rotations shared by every layer, in numpy (no MuJoCo).

Conventions: quaternions are (w, x, y, z) as in MuJoCo, rotation matrices map body to world,
RPY angles compose as R = Rz(yaw)·Ry(pitch)·Rx(roll), transforms are (4, 4) homogeneous matrices
or, in the closed loop's per-tick code, a `Frame`: the top three rows of one, in Python floats.
"""

from __future__ import annotations

import math

import numpy as np

SIDES: tuple[str, str] = ("left", "right")
"""The two legs, in the order every per-leg table and joint vector uses."""

Row = tuple[float, float, float, float]
Frame = tuple[Row, Row, Row]
"""A rigid transform as the top three rows of its (4, 4) matrix, ``(R | p)``, in Python floats.

The closed loop's poses of one tick: on 3-vectors and 3 x 3 rotations scalar arithmetic is
several times cheaper than numpy's per-call overhead. Its results equal the (4, 4) products'
to round-off (numpy's matrix products may sum in another order).
"""


def clamp(value: float, lo: float, hi: float) -> float:
    """``max(lo, min(hi, value))`` (the same for NaN, which gives ``hi``), in comparisons: the
    closed loop clamps a few dozen floats per tick, where the builtins' calls are the cost."""
    value = value if value < hi else hi
    return value if value > lo else lo


def wrap_angle(angle: float | np.ndarray) -> float | np.ndarray:
    """``angle`` [rad] wrapped to [-π, π) (a float or an array, elementwise)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def to_heading(x: float, y: float, yaw: float) -> tuple[float, float]:
    """The world vector (x, y) in the heading frame of ``yaw`` [rad]: (forward, left)."""
    cos_yaw, sin_yaw = math.cos(yaw), math.sin(yaw)
    return cos_yaw * x + sin_yaw * y, -sin_yaw * x + cos_yaw * y


def pose_frame(x: float, y: float, z: float, roll: float, pitch: float, yaw: float) -> Frame:
    """The `Frame` of a position [m] and RPY angles [rad]."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (
        (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, x),
        (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, y),
        (-sp, cp * sr, cp * cr, z),
    )


def pose_matrix(x: float, y: float, z: float, roll: float, pitch: float, yaw: float) -> np.ndarray:
    """(4, 4) homogeneous transform of a position [m] and RPY angles [rad]."""
    return frame_matrix(pose_frame(x, y, z, roll, pitch, yaw))


def frame_matrix(frame: Frame) -> np.ndarray:
    """The (4, 4) homogeneous matrix of a `Frame`."""
    return np.array((*frame, (0.0, 0.0, 0.0, 1.0)))


def frame_inverse(frame: Frame) -> Frame:
    """The inverse of a rigid `Frame`: ``(Rᵀ | −Rᵀp)``."""
    (r00, r01, r02, x), (r10, r11, r12, y), (r20, r21, r22, z) = frame
    return (
        (r00, r10, r20, -(r00 * x + r10 * y + r20 * z)),
        (r01, r11, r21, -(r01 * x + r11 * y + r21 * z)),
        (r02, r12, r22, -(r02 * x + r12 * y + r22 * z)),
    )


def frame_product(a: Frame, b: Frame) -> Frame:
    """The `Frame` of the product ``a · b`` of two transforms."""
    (a00, a01, a02, ax), (a10, a11, a12, ay), (a20, a21, a22, az) = a
    (b00, b01, b02, bx), (b10, b11, b12, by), (b20, b21, b22, bz) = b
    return (
        (
            a00 * b00 + a01 * b10 + a02 * b20,
            a00 * b01 + a01 * b11 + a02 * b21,
            a00 * b02 + a01 * b12 + a02 * b22,
            a00 * bx + a01 * by + a02 * bz + ax,
        ),
        (
            a10 * b00 + a11 * b10 + a12 * b20,
            a10 * b01 + a11 * b11 + a12 * b21,
            a10 * b02 + a11 * b12 + a12 * b22,
            a10 * bx + a11 * by + a12 * bz + ay,
        ),
        (
            a20 * b00 + a21 * b10 + a22 * b20,
            a20 * b01 + a21 * b11 + a22 * b21,
            a20 * b02 + a21 * b12 + a22 * b22,
            a20 * bx + a21 * by + a22 * bz + az,
        ),
    )


def pose_matrices(xyzrpy: np.ndarray) -> np.ndarray:
    """(n, 4, 4) transforms of (n, 6) positions and RPY angles, as :func:`pose_matrix` per row."""
    x, y, z, roll, pitch, yaw = xyzrpy.T
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    out = np.zeros((len(xyzrpy), 4, 4))
    out[:, 0] = np.stack((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, x), axis=-1)
    out[:, 1] = np.stack((sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, y), axis=-1)
    out[:, 2] = np.stack((-sp, cp * sr, cp * cr, z), axis=-1)
    out[:, 3, 3] = 1.0
    return out


def inverse_transform(transform: np.ndarray) -> np.ndarray:
    """(4, 4) inverse of a rigid transform (rotation transposed, translation turned back)."""
    inverse = np.eye(4)
    inverse[:3, :3] = transform[:3, :3].T
    inverse[:3, 3] = -transform[:3, :3].T @ transform[:3, 3]
    return inverse


def rotation_z(yaw: float) -> np.ndarray:
    """(3, 3) rotation by ``yaw`` [rad] about z."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_z_to(direction: np.ndarray) -> np.ndarray:
    """(3, 3) rotation that turns +z onto the unit vector ``direction`` (Rodrigues)."""
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, direction)
    sin, cos = np.linalg.norm(axis), float(z @ direction)
    if sin < 1e-12:
        return np.eye(3) if cos > 0 else np.diag([1.0, -1.0, -1.0])
    axis /= sin
    angle = math.atan2(sin, cos)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def quat_from_matrix(r: np.ndarray) -> np.ndarray:
    """(4,) unit quaternion (w, x, y, z) of a (3, 3) rotation matrix (Shepperd's method)."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = r[:3, :3].tolist()
    quat = np.array(quat_of_rotation(r00, r01, r02, r10, r11, r12, r20, r21, r22))
    return quat / math.sqrt(quat.dot(quat))


def quat_of_rotation(
    r00: float,
    r01: float,
    r02: float,
    r10: float,
    r11: float,
    r12: float,
    r20: float,
    r21: float,
    r22: float,
) -> tuple[float, float, float, float]:
    """(w, x, y, z) of a rotation's nine entries (row-major) by Shepperd's method, of unit norm
    up to round-off (not normalised: its callers normalise)."""
    trace = r00 + r11 + r22
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        return 0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s
    if r00 > r11 and r00 > r22:
        s = 2.0 * math.sqrt(1.0 + r00 - r11 - r22)
        return (r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s
    if r11 > r22:
        s = 2.0 * math.sqrt(1.0 + r11 - r00 - r22)
        return (r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s
    s = 2.0 * math.sqrt(1.0 + r22 - r00 - r11)
    return (r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s


def matrix_from_quat(quat: np.ndarray) -> np.ndarray:
    """(3, 3) rotation matrix of a unit quaternion (w, x, y, z)."""
    return np.array(rotation_of_quat(*quat))


Rotation = tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]]
"""A (3, 3) rotation matrix as its rows, in Python floats (see `Frame`)."""


def rotation_of_quat(w: float, x: float, y: float, z: float) -> Rotation:
    """The rows of the rotation matrix of a unit quaternion (:func:`matrix_from_quat`)."""
    return (
        (1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
        (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
        (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)),
    )


def tilts(quats_wxyz: np.ndarray) -> np.ndarray:
    """(n,) larger of |roll| and |pitch| (ZYX Euler angles) of (n, 4) quaternions [rad]."""
    w, x, y, z = quats_wxyz.T
    roll = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    return np.maximum(np.abs(roll), np.abs(pitch))


def yaws(quats_wxyz: np.ndarray) -> np.ndarray:
    """(n,) heading [rad] of (n, 4) quaternions."""
    w, x, y, z = quats_wxyz.T
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
