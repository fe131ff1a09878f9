"""Fused angles: hand-computed values, round trips and their edge cases."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from qwalk.control import FusedAngles, fused_from_matrix, fused_from_quat, quat_from_fused
from qwalk.errors import ParameterError


def _quat(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    """(w, x, y, z) of a rotation by ``angle`` about the unit ``axis``."""
    s = math.sin(0.5 * angle)
    return np.array((math.cos(0.5 * angle), axis[0] * s, axis[1] * s, axis[2] * s))


def _mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Quaternion product a ⊗ b, (w, x, y, z)."""
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        (
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        )
    )


X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


@pytest.mark.parametrize(
    ("quat", "expected"),
    [
        ((1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1)),
        # A pure pitch / roll / yaw is its own fused angle.
        (_quat(Y, 0.3), (0.0, 0.3, 0.0, 1)),
        (_quat(X, -0.2), (0.0, 0.0, -0.2, 1)),
        (_quat(Z, 1.0), (1.0, 0.0, 0.0, 1)),
        # Yaw then pitch: Rz(0.5)·Ry(0.3) has fused yaw 0.5 and fused pitch 0.3.
        (_mul(_quat(Z, 0.5), _quat(Y, 0.3)), (0.5, 0.3, 0.0, 1)),
        # Ry(0.4)·Rx(0.3): fused pitch = asin(-R20) = 0.4, fused roll = asin(R21)
        # = asin(cos 0.4 · sin 0.3) = asin(0.92106 · 0.29552) = asin(0.27219) = 0.27567;
        # q = (c·c, c·s, s·c, -s·s) with halves 0.2, 0.15, so fused yaw = 2·atan2(z, w)
        # = -2·atan(tan 0.2 · tan 0.15) = -2·atan(0.20271 · 0.15114) = -0.06125 (not 0).
        (_mul(_quat(Y, 0.4), _quat(X, 0.3)), (-0.06125, 0.4, 0.27567, 1)),
        # Upside down (π about x): no tilt direction left, the lower hemisphere.
        (_quat(X, math.pi), (0.0, 0.0, 0.0, -1)),
        # Tilted by 2.0 rad about y: fused pitch asin(sin 2.0) = π - 2.0, lower hemisphere.
        (_quat(Y, 2.0), (0.0, math.pi - 2.0, 0.0, -1)),
    ],
)
def test_fused_angles_match_hand_computed_values(quat, expected) -> None:
    angles = fused_from_quat(quat)
    assert angles[:3] == pytest.approx(expected[:3], abs=1e-5)
    assert angles.hemi == expected[3]


def test_fused_angles_round_trip_and_agree_with_the_matrix() -> None:
    rng = np.random.default_rng(0)
    for quat in rng.normal(size=(50, 4)):
        quat /= np.linalg.norm(quat)
        angles = fused_from_quat(quat)
        back = quat_from_fused(angles)
        assert min(np.abs(back - quat).max(), np.abs(back + quat).max()) < 1e-9
        rotation = np.empty(9)
        mujoco.mju_quat2Mat(rotation, quat)
        assert fused_from_matrix(rotation.reshape(3, 3)) == pytest.approx(angles, abs=1e-9)


def test_fused_angles_of_a_zero_quaternion_is_an_error() -> None:
    with pytest.raises(ParameterError, match="zero quaternion"):
        fused_from_quat((0.0, 0.0, 0.0, 0.0))


def test_quat_from_fused_projects_impossible_tilts() -> None:
    quat = quat_from_fused(FusedAngles(0.0, 1.2, 1.2, 1))
    assert np.linalg.norm(quat) == pytest.approx(1.0)
    assert fused_from_quat(quat).pitch == pytest.approx(fused_from_quat(quat).roll)
