"""The sequential solvers' shared state: the sole targets and the sole pose errors of `LegIK`.

Both sequential solvers (mink and Newton) step the same `mujoco.MjData` (the one of mink's
`Configuration`); `SoleErrors` reads its sole sites against the targets of the current solve.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from qwalk.geometry import Frame

__all__ = ["SoleErrors", "jacobian_rows", "rotation_vector", "site_jacobians"]


class SoleErrors:
    """Sole targets and the (12,) pose error of both soles at the current joint angles.

    Args:
        data: the fixed-base model's data, whose forward kinematics the solvers keep current.
        site_ids: the left and the right sole site.
    """

    def __init__(self, data: mujoco.MjData, site_ids: tuple[int, ...]) -> None:
        # A preallocated buffer, and views into MjData (whose arrays never move); the rotations
        # flat, as their nine floats are read in one `tolist`.
        self._error = np.zeros(12)
        self._values: list[float] | None = None
        self._sites = tuple((data.site_xpos[site], data.site_xmat[site]) for site in site_ids)
        identity = np.eye(4)[:3].tolist()
        self._targets = (identity, identity)

    @property
    def error(self) -> np.ndarray:
        """(12,) per sole (left, right) the position error [m] then the rotation error [rad],
        trunk frame, as `squared_errors` last computed them (a buffer the solvers step with;
        written on demand, since the last computation of a solve needs no step)."""
        if self._values is not None:
            self._error[:] = self._values
            self._values = None
        return self._error

    def set_targets(
        self, trunk_to_left_sole: np.ndarray | Frame, trunk_to_right_sole: np.ndarray | Frame
    ) -> None:
        """Copy the target poses of the left and the right sole (trunk frame): (4, 4) arrays, or
        `~qwalk.geometry.Frame` s (the closed loop's, already floats)."""
        self._targets = (_rows(trunk_to_left_sole), _rows(trunk_to_right_sole))

    @property
    def target_pos(self) -> np.ndarray:
        """(2, 3) target position [m] of the left and the right sole, trunk frame (a copy)."""
        return np.array([[row[3] for row in target] for target in self._targets])

    @property
    def target_rot(self) -> np.ndarray:
        """(2, 3, 3) target rotation of each sole, trunk frame (a copy)."""
        return np.array([[row[:3] for row in target] for target in self._targets])

    def squared_errors(self) -> tuple[float, float]:
        """Set `error`; return the largest squared position [m²] and rotation [rad²] error.

        The error of each sole is (target position - position, rotation vector of
        target · current⁻¹), both in the trunk frame. It needs the forward kinematics of the
        current joint angles in the data (mink's `Configuration.update` or `mj_kinematics`).

        Scalar Python arithmetic: on 3-vectors it is several times cheaper than a MuJoCo or numpy
        call per operation, and it repeats MuJoCo's operations (`mju_mulMatMatT`,
        `rotation_vector`, `mju_dot`) in their order, so the numbers are the same to the bit.
        """
        values: list[float] = []
        position2: list[float] = []
        rotation2: list[float] = []
        for (site_pos, site_rot), target in zip(self._sites, self._targets, strict=True):
            (t00, t01, t02, tx), (t10, t11, t12, ty), (t20, t21, t22, tz) = target
            px, py, pz = site_pos.tolist()
            s00, s01, s02, s10, s11, s12, s20, s21, s22 = site_rot.tolist()
            ex, ey, ez = tx - px, ty - py, tz - pz
            # target · siteᵀ, each entry a row-by-row dot product.
            rx, ry, rz = rotation_vector(
                t00 * s00 + t01 * s01 + t02 * s02,
                t00 * s10 + t01 * s11 + t02 * s12,
                t00 * s20 + t01 * s21 + t02 * s22,
                t10 * s00 + t11 * s01 + t12 * s02,
                t10 * s10 + t11 * s11 + t12 * s12,
                t10 * s20 + t11 * s21 + t12 * s22,
                t20 * s00 + t21 * s01 + t22 * s02,
                t20 * s10 + t21 * s11 + t22 * s12,
                t20 * s20 + t21 * s21 + t22 * s22,
            )
            values += (ex, ey, ez, rx, ry, rz)
            position2.append(ex * ex + ey * ey + ez * ez)
            rotation2.append(rx * rx + ry * ry + rz * rz)
        self._values = values
        return max(position2), max(rotation2)


def _rows(pose: np.ndarray | Frame) -> Frame | list[list[float]]:
    """The top three rows of a (4, 4) pose as floats (a `Frame` is already that)."""
    return pose[:3].tolist() if isinstance(pose, np.ndarray) else pose


def rotation_vector(
    m0: float,
    m1: float,
    m2: float,
    m3: float,
    m4: float,
    m5: float,
    m6: float,
    m7: float,
    m8: float,
) -> tuple[float, float, float]:
    """Rotation vector [rad] of the nine entries of a rotation matrix (row-major): MuJoCo's
    ``mju_mat2Quat`` then ``mju_quat2Vel(·, dt=1)``, in the same floating-point operations
    (Shepperd's quaternion from the largest of its components, normalised by the inverse of
    ``√((w² + x²) + (y² + z²))``; the angle ``2·atan2(|v|, w)`` wrapped to (−π, π] along the
    unit axis), so that the result equals MuJoCo's to the bit (tests/kinematics check it)."""
    if m0 + m4 + m8 > 0.0:
        w = 0.5 * math.sqrt(1.0 + m0 + m4 + m8)
        x, y, z = 0.25 * (m7 - m5) / w, 0.25 * (m2 - m6) / w, 0.25 * (m3 - m1) / w
    elif m0 > m4 and m0 > m8:
        x = 0.5 * math.sqrt(1.0 + m0 - m4 - m8)
        w, y, z = 0.25 * (m7 - m5) / x, 0.25 * (m1 + m3) / x, 0.25 * (m2 + m6) / x
    elif m4 > m8:
        y = 0.5 * math.sqrt(1.0 - m0 + m4 - m8)
        w, x, z = 0.25 * (m2 - m6) / y, 0.25 * (m1 + m3) / y, 0.25 * (m5 + m7) / y
    else:
        z = 0.5 * math.sqrt(1.0 - m0 - m4 + m8)
        w, x, y = 0.25 * (m3 - m1) / z, 0.25 * (m2 + m6) / z, 0.25 * (m5 + m7) / z
    norm = math.sqrt((w * w + x * x) + (y * y + z * z))
    if norm < mujoco.mjMINVAL:
        w, x, y, z = 1.0, 0.0, 0.0, 0.0  # MuJoCo's fallback: the identity
    elif abs(norm - 1.0) > mujoco.mjMINVAL:
        inverse = 1.0 / norm
        w, x, y, z = w * inverse, x * inverse, y * inverse, z * inverse
    sin_half = math.sqrt(x * x + y * y + z * z)
    angle = 2.0 * math.atan2(sin_half, w)
    if angle > math.pi:
        angle -= 2.0 * math.pi
    if sin_half < mujoco.mjMINVAL:
        return angle, 0.0, 0.0  # no axis: MuJoCo's fallback x
    if abs(sin_half - 1.0) > mujoco.mjMINVAL:
        inverse = 1.0 / sin_half
        x, y, z = x * inverse, y * inverse, z * inverse
    return x * angle, y * angle, z * angle


def jacobian_rows(
    site_ids: tuple[int, ...], out: np.ndarray
) -> tuple[tuple[int, np.ndarray, np.ndarray], ...]:
    """Per site, its id and the views of `out` (6·n, nv) its linear and angular Jacobian go to."""
    return tuple(
        (site, out[6 * i : 6 * i + 3], out[6 * i + 3 : 6 * i + 6])
        for i, site in enumerate(site_ids)
    )


def site_jacobians(
    model: mujoco.MjModel, data: mujoco.MjData, site_ids: tuple[int, ...], out: np.ndarray
) -> None:
    """Write the world-aligned Jacobians [linear; angular] of the sites into `out` (6·n, nv).

    Needs `mj_kinematics` of the current joint angles; it runs `mj_comPos` itself.
    """
    mujoco.mj_comPos(model, data)
    for site, linear, angular in jacobian_rows(site_ids, out):
        mujoco.mj_jacSite(model, data, linear, angular, site)
