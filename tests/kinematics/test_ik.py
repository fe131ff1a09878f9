"""LegIK on the real robots, checked with forward kinematics of the full robot model.

The reference forward kinematics here is independent of `qwalk.kinematics`: it runs
`mj_kinematics` on the robot's full model (free-floating trunk, arms at `arm_pose`) and
expresses the sole sites in the trunk frame.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from _robots import ROBOTS
from qwalk.errors import ParameterError, RobotError
from qwalk.gait import WalkEngine
from qwalk.kinematics import IKResult, JointCoupling, LegIK
from qwalk.robots import Robot, load_robot

POSITION_TOL = 1e-3  # [m] the accuracy the walk needs
ROTATION_TOL = 1e-2  # [rad]
LIMIT_SLACK = 1e-9  # [rad] round-off allowed beyond a joint limit
CONTROL_DT = 0.008  # [s] one control tick at 125 Hz
METHODS = ("mink", "newton")


class FullModelFK:
    """Trunk-to-sole poses by forward kinematics of the robot's full model."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.model = robot.make_spec().compile()
        self.data = mujoco.MjData(self.model)
        for name, angle in robot.arm_pose.items():
            self.data.qpos[self.model.joint(name).qposadr[0]] = angle
        names = robot.leg_joints["left"] + robot.leg_joints["right"]
        self.qpos_adr = np.array([self.model.joint(name).qposadr[0] for name in names])
        self.lower = np.array([self.model.joint(name).range[0] for name in names])
        self.upper = np.array([self.model.joint(name).range[1] for name in names])
        self.seed = np.array([robot.ik_seed.get(name, 0.0) for name in names])
        self.trunk = self.model.body(robot.trunk_body).id
        self.sites = [self.model.site(robot.sole_sites[side]).id for side in ("left", "right")]

    def trunk_to_soles(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(4, 4) poses of the left and right sole in the trunk frame at leg angles `q`."""
        self.data.qpos[self.qpos_adr] = q
        mujoco.mj_kinematics(self.model, self.data)
        world_to_trunk = _pose(self.data.xpos[self.trunk], self.data.xmat[self.trunk])
        trunk_inv = np.linalg.inv(world_to_trunk)
        return tuple(
            trunk_inv @ _pose(self.data.site_xpos[site], self.data.site_xmat[site])
            for site in self.sites
        )

    def errors(self, q: np.ndarray, targets: tuple[np.ndarray, np.ndarray]) -> tuple[float, float]:
        """Largest position [m] and rotation [rad] error of the soles at `q` against targets."""
        poses = self.trunk_to_soles(q)
        position = max(
            np.linalg.norm(p[:3, 3] - t[:3, 3]) for p, t in zip(poses, targets, strict=True)
        )
        rotation = max(_angle(p[:3, :3].T @ t[:3, :3]) for p, t in zip(poses, targets, strict=True))
        return float(position), float(rotation)

    def within_limits(self, q: np.ndarray) -> bool:
        return bool(np.all(q >= self.lower - LIMIT_SLACK) and np.all(q <= self.upper + LIMIT_SLACK))


def _pose(pos: np.ndarray, xmat: np.ndarray) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = xmat.reshape(3, 3)
    pose[:3, 3] = pos
    return pose


def _angle(rotation: np.ndarray) -> float:
    """Rotation angle [rad] of a 3x3 rotation matrix, accurate near zero."""
    skew = rotation - rotation.T
    sin = 0.5 * math.sqrt(skew[2, 1] ** 2 + skew[0, 2] ** 2 + skew[1, 0] ** 2)
    return math.atan2(sin, 0.5 * (np.trace(rotation) - 1.0))


def _rotation_vector(rotation: np.ndarray) -> np.ndarray:
    quat, vel = np.empty(4), np.empty(3)
    mujoco.mju_mat2Quat(quat, rotation.ravel())
    mujoco.mju_quat2Vel(vel, quat, 1.0)
    return vel


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request: pytest.FixtureRequest) -> Robot:
    return load_robot(request.param)


@pytest.fixture(scope="module")
def fk(robot: Robot) -> FullModelFK:
    return FullModelFK(robot)


@pytest.fixture(params=METHODS)
def ik(request: pytest.FixtureRequest, robot: Robot) -> LegIK:
    return LegIK(robot, method=request.param)


def test_reaches_forward_kinematics_targets(ik: LegIK, fk: FullModelFK) -> None:
    rng = np.random.default_rng(3)
    for _ in range(10):
        q_true = np.clip(fk.seed + rng.uniform(-0.2, 0.2, fk.seed.size), fk.lower, fk.upper)
        targets = fk.trunk_to_soles(q_true)
        ik.reset()
        result = ik.solve(*targets)
        assert isinstance(result, IKResult)
        assert result.q.shape == q_true.shape
        assert result.position_error <= ik.position_tolerance
        assert result.rotation_error <= ik.rotation_tolerance
        position, rotation = fk.errors(result.q, targets)
        assert position <= POSITION_TOL
        assert rotation <= ROTATION_TOL
        # The reported errors are those of the full model: the fixed-base model is the same legs.
        assert position == pytest.approx(result.position_error, abs=1e-9)
        assert rotation == pytest.approx(result.rotation_error, abs=1e-9)
        # Near the bent-knee seed the solution is unique, so this also checks the joint order.
        np.testing.assert_allclose(result.q, q_true, atol=5e-3)
        assert fk.within_limits(result.q)


def _stepping_targets(fk: FullModelFK) -> list[tuple[np.ndarray, np.ndarray]]:
    """Two steps at 125 Hz from the seed stance: each foot in turn lifted 5 cm and moved 5 cm
    forward while the other slides back, and the trunk swinging 3 cm sideways over the support
    foot. Poses in the trunk frame."""
    stance = fk.trunk_to_soles(fk.seed)
    step_length, rise, swing = 0.05, 0.05, 0.03  # [m]
    half_step = 0.5  # [s]
    targets = []
    for t in np.arange(0.0, 4 * half_step, CONTROL_DT):
        k, s = divmod(t / half_step, 1.0)
        left_swings = int(k) % 2 == 0
        forward = step_length * (0.5 * (1.0 - math.cos(math.pi * s)) - 0.5)
        sway = swing * math.sin(math.pi * t / half_step)  # towards the left foot while it supports
        poses = []
        for side, pose in zip(("left", "right"), stance, strict=True):
            target = pose.copy()
            swinging = (side == "left") == left_swings
            target[0, 3] += forward if swinging else -forward
            target[2, 3] += rise * math.sin(math.pi * s) if swinging else 0.0
            target[1, 3] += sway if left_swings else -sway
            poses.append(target)
        targets.append(tuple(poses))
    return targets


def test_tracks_a_stepping_motion_with_warm_starts(ik: LegIK, fk: FullModelFK) -> None:
    ik.reset()
    for tick, targets in enumerate(_stepping_targets(fk)):
        result = ik.solve(*targets)
        position, rotation = fk.errors(result.q, targets)
        assert position <= POSITION_TOL, f"tick {tick}"
        assert rotation <= ROTATION_TOL, f"tick {tick}"
        if tick > 0:
            assert result.iterations <= 3, f"tick {tick}: {result.iterations} iterations"
        assert fk.within_limits(result.q)


def test_unreachable_target_reports_its_error(ik: LegIK, fk: FullModelFK) -> None:
    left, right = fk.trunk_to_soles(fk.seed)
    too_far = left.copy()
    too_far[2, 3] = -2.0  # [m] far below any leg's reach
    result = ik.solve(too_far, right)
    assert result.iterations == ik.iterations
    assert result.position_error > 1.0
    assert fk.errors(result.q, (too_far, right))[0] == pytest.approx(result.position_error)
    assert fk.within_limits(result.q)
    # After a reset the next reachable target is reached again.
    ik.reset()
    result = ik.solve(left, right)
    assert result.position_error <= ik.position_tolerance


def test_joint_limits_bound_the_solution(ik: LegIK, fk: FullModelFK) -> None:
    """A sole pulled up to the hip needs more knee bend than the limits allow."""
    left, right = fk.trunk_to_soles(fk.seed)
    raised = left.copy()
    raised[2, 3] *= 0.15
    ik.reset()
    result = ik.solve(raised, right)
    assert result.position_error > 0.01
    assert fk.within_limits(result.q)
    at_limit = np.minimum(result.q - fk.lower, fk.upper - result.q) < 1e-3
    assert at_limit[: len(fk.robot.leg_joints["left"])].any()


def test_reset_reseeds_with_the_bent_knee_seed(ik: LegIK, fk: FullModelFK) -> None:
    ik.solve(*fk.trunk_to_soles(np.clip(fk.seed + 0.2, fk.lower, fk.upper)))
    ik.reset()
    result = ik.solve(*fk.trunk_to_soles(fk.seed))
    assert result.iterations == 0
    np.testing.assert_allclose(result.q, fk.seed, atol=1e-12)


def test_mink_and_newton_agree(robot: Robot, fk: FullModelFK) -> None:
    tight = {"position_tolerance": 1e-9, "rotation_tolerance": 1e-8, "iterations": 50}
    solvers = [LegIK(robot, method=method, **tight) for method in METHODS]
    rng = np.random.default_rng(7)
    for _ in range(5):
        q_true = np.clip(fk.seed + rng.uniform(-0.2, 0.2, fk.seed.size), fk.lower, fk.upper)
        targets = fk.trunk_to_soles(q_true)
        mink_result, newton_result = (solver.solve(*targets) for solver in solvers)
        np.testing.assert_allclose(mink_result.q, newton_result.q, atol=1e-6)


def test_sole_jacobian_matches_finite_differences(robot: Robot, fk: FullModelFK) -> None:
    ik = LegIK(robot, method="newton")
    rng = np.random.default_rng(11)
    q = np.clip(fk.seed + rng.uniform(-0.2, 0.2, fk.seed.size), fk.lower, fk.upper)
    jacobian = ik.sole_jacobian(q)
    step = 1e-6  # [rad]
    numeric = np.zeros_like(jacobian)
    for j in range(q.size):
        dq = np.zeros_like(q)
        dq[j] = step
        plus, minus = fk.trunk_to_soles(q + dq), fk.trunk_to_soles(q - dq)
        for i in range(2):
            numeric[6 * i : 6 * i + 3, j] = (plus[i][:3, 3] - minus[i][:3, 3]) / (2 * step)
            numeric[6 * i + 3 : 6 * i + 6, j] = _rotation_vector(
                plus[i][:3, :3] @ minus[i][:3, :3].T
            ) / (2 * step)
    np.testing.assert_allclose(jacobian, numeric, atol=1e-7)


def test_rejects_an_unknown_method(robot: Robot) -> None:
    message = r"unknown IK method 'bfgs'; choose one of \['mink', 'newton'\]"
    with pytest.raises(ParameterError, match=message):
        LegIK(robot, method="bfgs")  # type: ignore[arg-type]


# --- Coupled joints: the NAO's one HipYawPitch motor (RHipYawPitch = LHipYawPitch) ---------------

NAO_HIP_YAW_PITCH = (0, 6)
"""Indices of LHipYawPitch and RHipYawPitch in the NAO's leg order."""
TURN_COMMAND = (0.0, 0.0, 0.5)
"""(vx [m/s], vy [m/s], wz [rad/s]): turning in place."""
TURN_ROTATION_LIMIT = 0.1
"""[rad] Largest sole rotation error the coupling leaves while turning (measured 0.077)."""
TURN_TILT_LIMIT = 0.005
"""[rad] ... of which the part that is not yaw (about the sole's normal)."""


@pytest.fixture(scope="module")
def nao() -> Robot:
    return load_robot("nao")


@pytest.fixture(scope="module")
def nao_fk(nao: Robot) -> FullModelFK:
    return FullModelFK(nao)


def _coupled_configuration(fk: FullModelFK, rng: np.random.Generator) -> np.ndarray:
    q = np.clip(fk.seed + rng.uniform(-0.2, 0.2, fk.seed.size), fk.lower, fk.upper)
    left, right = NAO_HIP_YAW_PITCH
    q[right] = q[left]
    return q


def test_nao_hip_yaw_pitch_is_one_variable(nao: Robot) -> None:
    assert LegIK(nao).couplings == (
        JointCoupling(
            dependent="RHipYawPitch",
            independent="LHipYawPitch",
            ratio=1.0,
            offset=0.0,
            equality="hip_yaw_pitch_coupling",
        ),
    )
    assert LegIK(load_robot("wolfgang")).couplings == ()


@pytest.mark.parametrize("method", METHODS)
def test_nao_reaches_targets_of_coupled_configurations(
    nao: Robot, nao_fk: FullModelFK, method: str
) -> None:
    ik = LegIK(nao, method=method)
    rng = np.random.default_rng(5)
    left, right = NAO_HIP_YAW_PITCH
    for _ in range(10):
        q_true = _coupled_configuration(nao_fk, rng)
        targets = nao_fk.trunk_to_soles(q_true)
        ik.reset()
        result = ik.solve(*targets)
        assert result.q[left] == pytest.approx(result.q[right], abs=1e-12)
        assert result.position_error <= ik.position_tolerance
        assert result.rotation_error <= ik.rotation_tolerance
        position, rotation = nao_fk.errors(result.q, targets)
        assert position <= POSITION_TOL
        assert rotation <= ROTATION_TOL
        assert position == pytest.approx(result.position_error, abs=1e-9)
        assert rotation == pytest.approx(result.rotation_error, abs=1e-9)
        np.testing.assert_allclose(result.q, q_true, atol=5e-3)
        assert nao_fk.within_limits(result.q)


def test_nao_mink_and_newton_agree(nao: Robot, nao_fk: FullModelFK) -> None:
    tight = {
        "position_tolerance": 1e-9,
        "rotation_tolerance": 1e-8,
        "step_tolerance": 1e-12,
        "iterations": 50,
    }
    solvers = [LegIK(nao, method=method, **tight) for method in METHODS]
    rng = np.random.default_rng(8)
    for _ in range(5):
        targets = nao_fk.trunk_to_soles(_coupled_configuration(nao_fk, rng))
        mink_result, newton_result = (solver.solve(*targets) for solver in solvers)
        np.testing.assert_allclose(mink_result.q, newton_result.q, atol=1e-6)


def _turning_targets(robot: Robot, seconds: float) -> list[tuple[np.ndarray, np.ndarray]]:
    engine = WalkEngine(robot.default_params)
    return [
        engine.update(CONTROL_DT, TURN_COMMAND, stop=False).trunk_to_soles()
        for _ in range(round(seconds / CONTROL_DT))
    ]


@pytest.mark.parametrize("method", METHODS)
def test_nao_tracks_a_turning_walk(nao: Robot, nao_fk: FullModelFK, method: str) -> None:
    """Turning in place needs the two hip yaw-pitch angles to differ; the one shared joint
    leaves a residual, which goes into the soles' yaw and is reported as it is."""
    ik = LegIK(nao, method=method)
    left, right = NAO_HIP_YAW_PITCH
    worst_position = worst_rotation = worst_tilt = 0.0
    for tick, targets in enumerate(_turning_targets(nao, 2.0)):
        result = ik.solve(*targets)
        assert result.q[left] == pytest.approx(result.q[right], abs=1e-12), f"tick {tick}"
        position, rotation = nao_fk.errors(result.q, targets)
        assert position == pytest.approx(result.position_error, abs=1e-9)
        assert rotation == pytest.approx(result.rotation_error, abs=1e-9)
        assert result.iterations <= 6, f"tick {tick}: {result.iterations} iterations"
        for pose, target in zip(nao_fk.trunk_to_soles(result.q), targets, strict=True):
            # The rotation error in the sole frame: z is the sole normal, x and y tilt it.
            tilt = (pose[:3, :3].T @ _rotation_vector(target[:3, :3] @ pose[:3, :3].T))[:2]
            worst_tilt = max(worst_tilt, float(np.linalg.norm(tilt)))
        worst_position, worst_rotation = (
            max(worst_position, position),
            max(worst_rotation, rotation),
        )
        assert nao_fk.within_limits(result.q)
    assert worst_position <= POSITION_TOL
    assert ROTATION_TOL < worst_rotation <= TURN_ROTATION_LIMIT  # a residual there is, and small
    assert worst_tilt <= TURN_TILT_LIMIT


@pytest.mark.parametrize("method", METHODS)
def test_nao_support_sole_takes_the_residual_last(
    nao: Robot, nao_fk: FullModelFK, method: str
) -> None:
    """The left sole yawed 0.1 rad out: unreachable with the right sole straight."""
    ik = LegIK(nao, method=method)
    left, right = nao_fk.trunk_to_soles(nao_fk.seed)
    yawed = left.copy()
    yaw = 0.1  # [rad]
    yawed[:3, :3] = (
        np.array(
            [[math.cos(yaw), -math.sin(yaw), 0.0], [math.sin(yaw), math.cos(yaw), 0.0], [0, 0, 1]]
        )
        @ left[:3, :3]
    )
    targets = (yawed, right)
    residuals = {}
    for support in (None, "left", "right"):
        ik.reset()
        result = ik.solve(*targets, support=support)
        poses = nao_fk.trunk_to_soles(result.q)
        residuals[support] = [
            _angle(pose[:3, :3].T @ target[:3, :3])
            for pose, target in zip(poses, targets, strict=True)
        ]
        assert result.position_error <= POSITION_TOL
        assert result.rotation_error == pytest.approx(max(residuals[support]), abs=1e-9)
    # Equal weights split the 0.1 rad; a support sole keeps ~1 % of it (weight 10, cost 100).
    assert residuals[None] == pytest.approx([0.05, 0.05], abs=0.005)
    assert residuals["left"][0] < 0.002 and residuals["left"][1] > 0.09
    assert residuals["right"][1] < 0.002 and residuals["right"][0] > 0.09


def test_rejects_an_unknown_support_sole(nao: Robot, nao_fk: FullModelFK) -> None:
    message = r"unknown support sole 'middle'; choose one of \['left', 'right'\]"
    with pytest.raises(ParameterError, match=message):
        LegIK(nao).solve(*nao_fk.trunk_to_soles(nao_fk.seed), support="middle")  # type: ignore[arg-type]


class _EditedRobot:
    """The attributes LegIK reads from a robot, with its spec edited by `edit`."""

    def __init__(self, robot: Robot, edit, ik_seed: dict[str, float] | None = None) -> None:  # type: ignore[no-untyped-def]
        self._robot, self._edit = robot, edit
        self.name, self.trunk_body = robot.name, robot.trunk_body
        self.sole_sites, self.leg_joints = robot.sole_sites, robot.leg_joints
        self.ik_seed = robot.ik_seed if ik_seed is None else ik_seed

    def make_spec(self) -> mujoco.MjSpec:
        spec = self._robot.make_spec()
        self._edit(spec.equalities[0])
        return spec


def test_rejects_a_nonlinear_joint_equality(nao: Robot) -> None:
    def quadratic(equality: mujoco.MjsEquality) -> None:
        equality.data[2] = 0.5

    message = (
        r"joint equality 'hip_yaw_pitch_coupling' of nao is not linear \(polycoef "
        r"\[0.0, 1.0, 0.5, 0.0, 0.0\]\); LegIK supports q1 = a0 \+ a1 q2 only"
    )
    with pytest.raises(RobotError, match=message):
        LegIK(_EditedRobot(nao, quadratic))  # type: ignore[arg-type]


def test_rejects_a_seed_that_breaks_a_coupling(nao: Robot) -> None:
    seed = {**nao.ik_seed, "LHipYawPitch": -0.1}
    message = r"ik_seed of nao breaks the joint equality 'hip_yaw_pitch_coupling'"
    with pytest.raises(RobotError, match=message):
        LegIK(_EditedRobot(nao, lambda equality: None, seed))  # type: ignore[arg-type]


def test_an_inactive_equality_is_not_a_coupling(nao: Robot) -> None:
    def deactivate(equality: mujoco.MjsEquality) -> None:
        equality.active = False

    assert LegIK(_EditedRobot(nao, deactivate)).couplings == ()  # type: ignore[arg-type]
