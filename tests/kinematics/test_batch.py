"""`LegIK.solve_batch` (`qwalk.kinematics.batch`) on real robots: its numpy kinematics against
MuJoCo's, and its solutions against the sequential Newton solve of the same targets, tick by
tick."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from _robots import ROBOTS
from qwalk.errors import ParameterError
from qwalk.gait import WalkEngine
from qwalk.kinematics import BatchIKResult, IKResult, LegIK
from qwalk.kinematics.chain import chain_forward, chain_jacobian, rotation_vectors
from qwalk.robots import Robot, load_robot

CONTROL_DT = 0.008  # [s] one control tick at 125 Hz
WALK_COMMAND = (0.2, 0.05, 0.3)  # (vx [m/s], vy [m/s], wz [rad/s])
TURN_COMMAND = (0.0, 0.0, 0.5)
WALK_TICKS = 500
FK_TOL = 1e-12  # [m], [unitless] and [m/rad]: round-off only
AGREEMENT_TOL = 2e-3
"""[rad] Batch against sequential joint angles at the default tolerances. Both stop anywhere
within 1e-4 m of the target, which leaves up to 1.1e-3 rad between the sequential solution and
the fully converged one (measured on Wolfgang), so neither can be held closer than about twice
that to the other."""
TIGHT = {"position_tolerance": 1e-9, "rotation_tolerance": 1e-8, "iterations": 50}
TIGHT_AGREEMENT_TOL = 1e-6  # [rad] the same, both solved to convergence
LIMIT_SLACK = 1e-9  # [rad]
NAO_HIP_YAW_PITCH = (0, 6)
"""Indices of LHipYawPitch and RHipYawPitch in the NAO's leg order."""


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request: pytest.FixtureRequest) -> Robot:
    return load_robot(request.param)


@pytest.fixture(scope="module")
def nao() -> Robot:
    return load_robot("nao")


def _walk_targets(robot: Robot, command: tuple[float, float, float]) -> tuple[np.ndarray, ...]:
    """(T, 4, 4) left and right sole targets of `WALK_TICKS` ticks of the walk engine."""
    engine = WalkEngine(robot.default_params)
    poses = [
        engine.update(CONTROL_DT, command, stop=False).trunk_to_soles() for _ in range(WALK_TICKS)
    ]
    return np.array([left for left, _ in poses]), np.array([right for _, right in poses])


def _sequential(ik: LegIK, left: np.ndarray, right: np.ndarray) -> list[IKResult]:
    ik.reset()
    return [ik.solve(a, b) for a, b in zip(left, right, strict=True)]


def _random_angles(ik: LegIK, ticks: int, spread: float) -> np.ndarray:
    seed = ik.legs.seed[ik.legs.qpos_adr]
    return seed + np.random.default_rng(2).uniform(-spread, spread, (ticks, seed.size))


def _mujoco_soles(ik: LegIK, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(T, 4, 4) sole poses by `mj_kinematics` of the fixed-base model (world = trunk frame)."""
    data = mujoco.MjData(ik.model)
    poses = np.zeros((len(q), 2, 4, 4))
    for tick, angles in enumerate(q):
        data.qpos[ik.legs.qpos_adr] = angles
        mujoco.mj_kinematics(ik.model, data)
        for leg, site in enumerate(ik.legs.site_ids):
            poses[tick, leg, :3, :3] = data.site_xmat[site].reshape(3, 3)
            poses[tick, leg, :3, 3] = data.site_xpos[site]
            poses[tick, leg, 3, 3] = 1.0
    return poses[:, 0], poses[:, 1]


def _errors(ik: LegIK, q: np.ndarray, targets: tuple[np.ndarray, ...]) -> np.ndarray:
    """(2, T) largest sole position [m] and rotation [rad] errors by MuJoCo's kinematics."""
    position = np.zeros((2, len(q)))
    rotation = np.zeros((2, len(q)))
    for leg, (pose, target) in enumerate(zip(_mujoco_soles(ik, q), targets, strict=True)):
        position[leg] = np.linalg.norm(target[:, :3, 3] - pose[:, :3, 3], axis=-1)
        relative = np.swapaxes(pose[:, :3, :3], 1, 2) @ target[:, :3, :3]
        skew = relative - np.swapaxes(relative, 1, 2)
        sine = 0.5 * np.linalg.norm(skew[:, [2, 0, 1], [1, 2, 0]], axis=-1)
        rotation[leg] = np.arctan2(sine, 0.5 * (np.trace(relative, axis1=1, axis2=2) - 1.0))
    return np.stack((position.max(axis=0), rotation.max(axis=0)))


@pytest.mark.parametrize("name", ["wolfgang", "nao"])
def test_batched_kinematics_equal_mujoco(name: str) -> None:
    ik = LegIK(load_robot(name), method="newton")
    q = _random_angles(ik, 40, 1.0)
    for batched, reference in zip(ik.sole_poses_batch(q), _mujoco_soles(ik, q), strict=True):
        np.testing.assert_allclose(batched, reference, rtol=0.0, atol=FK_TOL)
    # The Jacobian the batch steps with equals MuJoCo's site Jacobian (`sole_jacobian`).
    batch = ik._batch
    jacobian = chain_jacobian(batch.chain, chain_forward(batch.chain, batch.chain_angles(q)))
    size = batch.chain.size
    for tick in range(len(q)):
        chain = np.zeros((12, 2 * size))
        chain[:6, :size], chain[6:, size:] = jacobian[:, :, 0, tick], jacobian[:, :, 1, tick]
        np.testing.assert_allclose(
            chain[:, batch.leg_from_chain], ik.sole_jacobian(q[tick]), rtol=0.0, atol=FK_TOL
        )


def test_agrees_with_the_sequential_newton_solve(robot: Robot) -> None:
    targets = _walk_targets(robot, WALK_COMMAND)
    ik = LegIK(robot, method="newton")
    sequential = _sequential(LegIK(robot, method="newton"), *targets)
    result = ik.solve_batch(*targets)
    assert isinstance(result, BatchIKResult)
    assert result.q.shape == (WALK_TICKS, len(sequential[0].q))
    np.testing.assert_allclose(result.q, [r.q for r in sequential], rtol=0.0, atol=AGREEMENT_TOL)
    assert result.position_error.max() <= ik.position_tolerance
    assert result.rotation_error.max() <= ik.rotation_tolerance
    # The reported errors are those of MuJoCo's kinematics of the returned angles.
    errors = _errors(ik, result.q, targets)
    np.testing.assert_allclose(errors[0], result.position_error, rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(errors[1], result.rotation_error, rtol=0.0, atol=1e-9)
    # Only the keyframes start cold; almost every other tick converges in a step or two.
    assert np.mean(result.iterations <= 2) > 0.8


def test_solved_to_convergence_it_is_the_sequential_solution(robot: Robot) -> None:
    """With tolerances at round-off both paths reach the same point: the same objective."""
    left, right = (target[::5] for target in _walk_targets(robot, WALK_COMMAND))
    sequential = _sequential(LegIK(robot, method="newton", **TIGHT), left, right)
    result = LegIK(robot, method="newton", **TIGHT).solve_batch(left, right)
    np.testing.assert_allclose(
        result.q, [r.q for r in sequential], rtol=0.0, atol=TIGHT_AGREEMENT_TOL
    )


def test_nao_coupled_joints_agree_with_the_sequential_solve(nao: Robot) -> None:
    """Turning in place leaves a residual (one hip yaw-pitch motor); the batch leaves the same."""
    targets = _walk_targets(nao, TURN_COMMAND)
    sequential = _sequential(LegIK(nao, method="newton"), *targets)
    result = LegIK(nao, method="newton").solve_batch(*targets)
    left, right = NAO_HIP_YAW_PITCH
    np.testing.assert_allclose(result.q[:, left], result.q[:, right], rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(result.q, [r.q for r in sequential], rtol=0.0, atol=AGREEMENT_TOL)
    sequential_errors = np.array([(r.position_error, r.rotation_error) for r in sequential]).T
    np.testing.assert_allclose(
        [result.position_error, result.rotation_error], sequential_errors, rtol=0.0, atol=1e-4
    )


def test_unreachable_ticks_report_their_error(robot: Robot) -> None:
    ik = LegIK(robot, method="newton")
    stance = ik.sole_poses_batch(ik.legs.seed[ik.legs.qpos_adr][None])
    left, right = (np.repeat(pose, 20, axis=0) for pose in stance)
    unreachable = [3, 8]  # an interpolated tick and a keyframe
    left[unreachable, 2, 3] -= 1.0  # [m] the sole 1 m further below the trunk
    result = ik.solve_batch(left, right)
    assert np.isfinite(result.q).all()
    assert (result.position_error[unreachable] > 0.5).all()
    assert (result.iterations[unreachable] == ik.iterations).all()
    reachable = np.setdiff1d(np.arange(20), unreachable)
    assert result.position_error[reachable].max() <= ik.position_tolerance
    lower, upper = ik.legs.q_min[ik.legs.qpos_adr], ik.legs.q_max[ik.legs.qpos_adr]
    assert (result.q >= lower - LIMIT_SLACK).all() and (result.q <= upper + LIMIT_SLACK).all()
    errors = _errors(ik, result.q, (left, right))
    np.testing.assert_allclose(errors[0], result.position_error, rtol=0.0, atol=1e-12)


def test_leaves_the_sequential_warm_start_alone(robot: Robot) -> None:
    left, right = _walk_targets(robot, WALK_COMMAND)
    ik, untouched = LegIK(robot, method="newton"), LegIK(robot, method="newton")
    for solver in (ik, untouched):
        solver.solve(left[10], right[10])
    first = ik.solve_batch(left, right)
    second = ik.solve_batch(left, right)
    for a, b in zip(
        (first.q, first.position_error, first.iterations),
        (second.q, second.position_error, second.iterations),
        strict=True,
    ):
        np.testing.assert_array_equal(a, b)  # deterministic
    np.testing.assert_array_equal(
        ik.solve(left[11], right[11]).q, untouched.solve(left[11], right[11]).q
    )


def test_short_batches_and_single_ticks(robot: Robot) -> None:
    left, right = _walk_targets(robot, WALK_COMMAND)
    ik = LegIK(robot, method="newton")
    for ticks in (1, 2, 9):
        result = ik.solve_batch(left[:ticks], right[:ticks])
        assert result.q.shape[0] == ticks
        assert result.position_error.max() <= ik.position_tolerance
    tick = ik.solve_batch(left[:3], right[:3]).tick(2)
    assert isinstance(tick, IKResult)
    assert tick.position_error <= ik.position_tolerance


def test_rejects_malformed_targets(robot: Robot) -> None:
    ik = LegIK(robot, method="newton")
    eye = np.eye(4)
    for left, right in ((eye, eye), (eye[None], np.stack((eye, eye))), (eye[:0], eye[:0])):
        with pytest.raises(ParameterError, match=r"solve_batch needs two \(T, 4, 4\)"):
            ik.solve_batch(left, right)


def test_rotation_vectors_equal_mujoco_also_near_pi() -> None:
    rng = np.random.default_rng(4)
    axes = rng.normal(size=(200, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.concatenate((rng.uniform(0.0, np.pi, 100), np.pi - np.geomspace(1e-9, 0.1, 100)))
    quats = np.concatenate((np.cos(angles / 2)[:, None], np.sin(angles / 2)[:, None] * axes), 1)
    rotations, expected = np.zeros((200, 3, 3)), np.zeros((200, 3))
    for rotation, vector, quat in zip(rotations, expected, quats, strict=True):
        mujoco.mju_quat2Mat(rotation.reshape(9), quat)
        mujoco.mju_mat2Quat(quat, rotation.ravel())
        mujoco.mju_quat2Vel(vector, quat, 1.0)
    vectors = rotation_vectors(np.moveaxis(rotations, 0, -1))
    np.testing.assert_allclose(vectors.T, expected, rtol=0.0, atol=1e-12)
