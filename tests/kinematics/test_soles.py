"""The sole errors' scalar arithmetic equals MuJoCo's functions to the bit."""

from __future__ import annotations

import mujoco
import numpy as np

from qwalk.kinematics.soles import SoleErrors, rotation_vector

SAMPLES = 4000
NEAR_IDENTITY = 1e-3
"""[rad] Scale of the small rotations the IK's warm start leaves (its usual case)."""
NOT_ORTHONORMAL = 1e-7
"""Noise that makes the quaternion's norm differ from 1, so that MuJoCo normalises it."""


def _rotations(rng: np.random.Generator, n: int, scale: float) -> np.ndarray:
    """(n, 3, 3) rotations about random axes by angles of about ``scale`` [rad]."""
    rotations = np.empty((n, 3, 3))
    quat = np.empty(4)
    for rotation, vector in zip(rotations, rng.normal(size=(n, 3)) * scale, strict=True):
        mujoco.mju_axisAngle2Quat(quat, vector / np.linalg.norm(vector), np.linalg.norm(vector))
        mujoco.mju_quat2Mat(rotation.ravel(), quat)
    return rotations


def _mujoco_rotation_vector(rotation: np.ndarray) -> np.ndarray:
    quat, vector = np.empty(4), np.empty(3)
    mujoco.mju_mat2Quat(quat, rotation.ravel())
    mujoco.mju_quat2Vel(vector, quat, 1.0)
    return vector


def test_rotation_vector_equals_mat2quat_then_quat2vel_to_the_bit() -> None:
    rng = np.random.default_rng(0)
    rotations = np.concatenate(
        (
            _rotations(rng, SAMPLES, 2.0),
            _rotations(rng, SAMPLES, NEAR_IDENTITY),
            _rotations(rng, SAMPLES, 2.0) + rng.normal(size=(SAMPLES, 3, 3)) * NOT_ORTHONORMAL,
            np.stack([np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1])]),
            np.diag([-1.0, -1, 1])[None],
        )
    )
    for rotation in rotations:
        expected = _mujoco_rotation_vector(rotation)
        assert rotation_vector(*rotation.ravel().tolist()) == tuple(expected.tolist())


def test_sole_errors_equal_mujocos_site_errors_to_the_bit() -> None:
    rng = np.random.default_rng(1)
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><freejoint/><geom size='0.1'/><site name='a'/></body>"
        "<body pos='0 1 0'><freejoint/><geom size='0.1'/><site name='b'/></body>"
        "</worldbody></mujoco>"
    )
    data = mujoco.MjData(model)
    errors = SoleErrors(data, (0, 1))
    for _ in range(200):
        data.qpos[:] = rng.normal(size=model.nq)  # unnormalised quaternions: MuJoCo normalises
        mujoco.mj_kinematics(model, data)
        targets = np.tile(np.eye(4), (2, 1, 1))
        targets[:, :3, :3] = _rotations(rng, 2, 1.0)
        targets[:, :3, 3] = rng.normal(size=(2, 3))
        errors.set_targets(*targets)
        position2, rotation2 = errors.squared_errors()
        expected = np.empty(12)
        for i in range(2):
            rotation = np.empty((3, 3))
            mujoco.mju_mulMatMatT(rotation, targets[i, :3, :3], data.site_xmat[i].reshape(3, 3))
            expected[6 * i : 6 * i + 3] = targets[i, :3, 3] - data.site_xpos[i]
            expected[6 * i + 3 : 6 * i + 6] = _mujoco_rotation_vector(rotation)
        np.testing.assert_array_equal(errors.error, expected)
        dot = [mujoco.mju_dot(expected[k : k + 3], expected[k : k + 3]) for k in (0, 6, 3, 9)]
        assert (position2, rotation2) == (max(dot[0], dot[1]), max(dot[2], dot[3]))
