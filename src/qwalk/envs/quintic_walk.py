"""``QuinticWalk-v0``: a humanoid on artificial grass, driven by joint position targets.

## Description

The robot (a :class:`qwalk.robots.robot.Robot`: Wolfgang-OP, OP3 or a user's own) stands on the
grass of :data:`qwalk.terrain.GRASS` (Coulomb friction 0.5, soft contact, 2 ms physics step)
and receives a velocity command ``(vx, vy, wz)``. Each step sends one position target per
actuator and advances the physics by ``n_substeps`` steps of ``model.opt.timestep``, so
``dt = n_substeps * 0.002 s = 0.008 s`` at the default ``control_hz=125``
(``n_substeps = round(1 / (control_hz * 0.002))``). The policy that walks is
:class:`qwalk.WalkController` (quintic-spline engine plus IK); a learnt policy can use the
same environment.

## Action Space

``Box(low, high, (nu,), float64)``: the position target of each actuator in actuator order
(``robot.actuator_joints``), bounded by the actuator control ranges. ``nu = 20`` for both
built-in robots (12 leg joints, 6 arm joints, 2 head joints).

| Num | Action                          | Min              | Max               | Type (Unit) |
|-----|---------------------------------|------------------|-------------------|-------------|
| i   | target of actuator i's joint    | ctrlrange[i, 0]  | ctrlrange[i, 1]   | angle (rad) |

## Observation Space

A ``Dict`` of ``float64`` arrays, read from the robot's sensors and joints:

| Key               | Shape | Content                                      | Type (Unit)       |
|-------------------|-------|----------------------------------------------|-------------------|
| ``imu_quat``      | (4,)  | IMU site orientation in the world (w,x,y,z)  | quaternion (-)    |
| ``gyro``          | (3,)  | angular velocity, IMU site frame             | (rad/s)           |
| ``accelerometer`` | (3,)  | specific force (gravity incl.), IMU frame    | (m/s²)            |
| ``joint_pos``     | (nu,) | actuated joint positions, actuator order     | angle (rad)       |
| ``joint_vel``     | (nu,) | actuated joint velocities, actuator order    | (rad/s)           |
| ``foot_pressure`` | (8,)  | touch: left lf, lb, rf, rb; right lf .. rb   | force (N)         |
| ``command``       | (3,)  | commanded (vx, vy, wz), trunk heading frame  | (m/s, m/s, rad/s) |

The touch sensors are the four corners of each foot (left-front, left-back, right-front,
right-back), like the Bit-Bots foot-pressure cells. The sensor values are those of the last
physics step (MuJoCo evaluates sensors before it integrates).

## Rewards

With ``v_xy`` the horizontal velocity of the trunk in its heading frame (the world frame
turned by the trunk's yaw) and ``wz`` its yaw rate in the world, the reward of a step is::

    reward = reward_tracking_lin_vel + reward_tracking_ang_vel + reward_alive
    reward_tracking_lin_vel = w_lin   * exp(-|v_cmd_xy - v_xy|² / sigma)
    reward_tracking_ang_vel = w_ang   * exp(-(wz_cmd - wz)² / sigma)
    reward_alive            = w_alive * (0 if the robot fell else 1)

the velocity-tracking kernels of MuJoCo Playground, with defaults ``w_lin = 1.0``,
``w_ang = 0.5``, ``w_alive = 0.1`` and ``sigma = 0.25`` [(m/s)², (rad/s)²]. Each term is
returned in ``info`` under its name.

## Starting State

The robot stands in its bent-knee pose: the leg joints are the IK solution of the standing
pose of the walk engine (trunk at ``trunk_height`` above the soles, pitched by ``trunk_pitch``,
feet ``foot_distance`` apart; from ``robot.default_params`` or ``options["params"]``), the
other joints hold ``robot.arm_pose``, the soles lie flat on the grass centred on the world
origin, heading along +x, at rest. Uniform noise of ``±reset_noise_scale`` [rad] (default
0.002) is added to the actuated joint positions, drawn from the seeded ``np_random``, so a
seed gives the same start. The servo targets start at the noise-free standing pose.

## Episode End

* Termination: the robot fell: ``|roll| > 45°`` or ``|pitch| > 45°`` of the trunk, or the
  trunk origin below half of ``robot.standing_trunk_height`` (the
  :class:`~qwalk.envs.falls.FallRule` of the protocol, with this reference height).
* Truncation: after ``max_episode_steps`` steps (1250 = 10 s at 125 Hz for
  ``QuinticWalk-v0``), by Gymnasium's ``TimeLimit``.

## Info

``base_pos`` (3,) trunk origin in the world [m]; ``base_rpy`` (3,) trunk roll, pitch, yaw
(ZYX Euler angles) [rad]; ``base_lin_vel`` (3,) trunk origin velocity in the world [m/s];
``fell`` (bool); ``sim_time`` [s]; after a step also ``reward_tracking_lin_vel``,
``reward_tracking_ang_vel`` and ``reward_alive``.

## Arguments

``gymnasium.make("QuinticWalk-v0", robot="wolfgang", ...)`` takes:

| Parameter                   | Type              | Default    | Description               |
|-----------------------------|-------------------|------------|---------------------------|
| ``robot``                   | str or Robot      | "wolfgang" | name, file path or Robot  |
| ``render_mode``             | None, "rgb_array" | None       | frames of ``camera``      |
| ``control_hz``              | float             | 125        | control rate [Hz]         |
| ``command``                 | 3 floats          | (0, 0, 0)  | initial (vx, vy, wz)      |
| ``tracking_lin_vel_weight`` | float             | 1.0        | ``w_lin``                 |
| ``tracking_ang_vel_weight`` | float             | 0.5        | ``w_ang``                 |
| ``alive_weight``            | float             | 0.1        | ``w_alive``               |
| ``tracking_sigma``          | float             | 0.25       | ``sigma`` [(m/s)²]        |
| ``reset_noise_scale``       | float             | 0.002      | joint noise at reset [rad]|
| ``width``, ``height``       | int               | 640, 480   | frame size [px]           |
| ``camera``                  | str               | "track"    | "track", "fixed", "side"  |
| ``model``                   | MjModel or None   | None       | the robot on other ground |

The cameras (:data:`CAMERAS`): ``track`` follows the trunk from the front right, ``side`` follows
it from its right-hand side at the start (the robot walks left to right), ``fixed`` stands still
and looks at the start area. The floor shows the lines of a RoboCup KidSize field
(:mod:`qwalk.field`), centre mark at the origin, so that the motion shows in the picture.

``model`` replaces ``robot.make_model()``: the robot's own spec with other terrain (a height
field, a raised patch), compiled; it must hold the robot's bodies, joints, sites and sensors.

``reset(seed=..., options={"command": (vx, vy, wz), "params": WalkParams})``: both keys are
optional; ``params`` sets the standing pose of this and later resets.
``set_command(vx, vy, wz)`` changes the command during an episode.

## Version History

* v0: first version; frames 640 x 480 (were 320 x 240), the field lines and ``camera`` added
  later (the physics unchanged).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from qwalk.envs import DEFAULT_CONTROL_HZ, FallRule
from qwalk.envs.cameras import CAMERAS, make_camera
from qwalk.envs.model_ids import ModelIds
from qwalk.errors import QwalkError, RobotError
from qwalk.gait import WalkParams
from qwalk.kinematics import LegIK, standing_leg_angles
from qwalk.robots import Robot, fill_control_history, load_robot

__all__ = ["CAMERAS", "QuinticWalkEnv"]

STANDING_IK_MAX_SOLVES = 10
"""Upper bound on IK solves that bring the standing pose from the bent-knee seed to tolerance."""
_RESET_OPTIONS = ("command", "params")
_RENDER_MODES = ["rgb_array"]


class QuinticWalkEnv(gym.Env):
    """A humanoid standing on HLVS-like artificial grass, commanded by joint position targets.

    The specification (spaces, rewards, starting state, episode end, info, arguments, version
    history) is the module docstring of :mod:`qwalk.envs.quintic_walk`.
    """

    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": _RENDER_MODES,
        "render_fps": DEFAULT_CONTROL_HZ,
    }

    def __init__(
        self,
        robot: str | Robot = "wolfgang",
        render_mode: str | None = None,
        control_hz: float = DEFAULT_CONTROL_HZ,
        command: tuple[float, float, float] = (0.0, 0.0, 0.0),
        *,
        tracking_lin_vel_weight: float = 1.0,
        tracking_ang_vel_weight: float = 0.5,
        alive_weight: float = 0.1,
        tracking_sigma: float = 0.25,
        reset_noise_scale: float = 0.002,
        width: int = 640,
        height: int = 480,
        camera: str = "track",
        model: mujoco.MjModel | None = None,
    ) -> None:
        _check_arguments(render_mode, tracking_sigma, reset_noise_scale, camera)
        self.robot = robot if isinstance(robot, Robot) else load_robot(robot)
        self.render_mode = render_mode
        self.model = self.robot.make_model() if model is None else model
        self.data = mujoco.MjData(self.model)
        self.n_substeps = _substeps(control_hz, self.model.opt.timestep)
        self.dt = self.n_substeps * self.model.opt.timestep
        """Duration of one step [s]."""
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.dt}
        self.tracking_lin_vel_weight = tracking_lin_vel_weight
        self.tracking_ang_vel_weight = tracking_ang_vel_weight
        self.alive_weight = alive_weight
        self.tracking_sigma = tracking_sigma
        self.reset_noise_scale = reset_noise_scale
        self.width, self.height = width, height
        self._command = np.zeros(3)
        self.set_command(*command)
        self._params = self.robot.default_params
        self._standing: dict[WalkParams, np.ndarray] = {}
        self._ik = LegIK(self.robot)
        self._ids = ModelIds.resolve(self.model, self.robot)
        self._falls = FallRule(reference_height=self.robot.standing_trunk_height)
        self._renderer: mujoco.Renderer | None = None
        self._camera = make_camera(camera, self._ids.trunk, self.robot.height)
        self.action_space = _action_space(self.model, self.robot)
        self.observation_space = _observation_space(self.model.nu)

    # ------------------------------------------------------------------ commands and state

    @property
    def command(self) -> tuple[float, float, float]:
        """The current command (vx [m/s], vy [m/s], wz [rad/s]), trunk heading frame."""
        vx, vy, wz = self._command
        return float(vx), float(vy), float(wz)

    def set_command(self, vx: float, vy: float, wz: float) -> None:
        """Set the velocity command (vx [m/s], vy [m/s], wz [rad/s]) in the trunk heading frame."""
        self._command[:] = (vx, vy, wz)

    @property
    def base_pos(self) -> np.ndarray:
        """(3,) position of the trunk origin in the world [m] (a copy)."""
        root = self._ids.root_qpos
        return self.data.qpos[root : root + 3].copy()

    @property
    def base_quat(self) -> np.ndarray:
        """(4,) orientation of the trunk in the world, (w, x, y, z) (a copy)."""
        root = self._ids.root_qpos
        return self.data.qpos[root + 3 : root + 7].copy()

    @property
    def base_rpy(self) -> np.ndarray:
        """(3,) roll, pitch, yaw of the trunk in the world, ZYX Euler angles [rad]."""
        return np.array(_rpy(*self._base_quat()))

    @property
    def base_lin_vel(self) -> np.ndarray:
        """(3,) velocity of the trunk origin in the world frame [m/s] (a copy)."""
        dof = self._ids.root_dof
        return self.data.qvel[dof : dof + 3].copy()

    @property
    def base_ang_vel(self) -> np.ndarray:
        """(3,) angular velocity of the trunk in the world frame [rad/s]."""
        trunk_to_world = np.empty(9)
        mujoco.mju_quat2Mat(trunk_to_world, self.base_quat)
        dof = self._ids.root_dof
        return trunk_to_world.reshape(3, 3) @ self.data.qvel[dof + 3 : dof + 6]

    def has_fallen(self) -> bool:
        """Whether the trunk tilts beyond the fall angle or sank below the fall height.

        The :class:`~qwalk.envs.falls.FallRule` with ``robot.standing_trunk_height`` as reference.
        """
        root = self._ids.root_qpos
        return self._falls.fallen_one(self._base_quat(), float(self.data.qpos[root + 2]))

    def _base_quat(self) -> tuple[float, float, float, float]:
        """The trunk orientation (w, x, y, z) as floats: the env's per-step figures are scalar
        Python arithmetic, several times cheaper than numpy on 3- and 4-vectors."""
        root = self._ids.root_qpos
        w, x, y, z = self.data.qpos[root + 3 : root + 7].tolist()
        return w, x, y, z

    def observation(self) -> dict[str, np.ndarray]:
        """The observation of the current state (new arrays; see the module docstring)."""
        sensordata, data, ids = self.data.sensordata, self.data, self._ids
        return {
            "imu_quat": sensordata[ids.quat].copy(),
            "gyro": sensordata[ids.gyro].copy(),
            "accelerometer": sensordata[ids.acc].copy(),
            "joint_pos": data.qpos[ids.joint_qpos],
            "joint_vel": data.qvel[ids.joint_dof],
            "foot_pressure": sensordata[ids.pressure],
            "command": self._command.copy(),
        }

    def _info(self) -> dict[str, Any]:
        quat = self._base_quat()
        base_pos = self.base_pos
        return {
            "base_pos": base_pos,
            "base_rpy": np.array(_rpy(*quat)),
            "base_lin_vel": self.base_lin_vel,
            "fell": self._falls.fallen_one(quat, float(base_pos[2])),
            "sim_time": float(self.data.time),
        }

    # ------------------------------------------------------------------ reset

    def standing_pose(self, params: WalkParams) -> np.ndarray:
        """(nu,) joint targets of the standing pose of ``params``, in actuator order [rad].

        The legs are the IK solution of the walk engine's idle pose (the soles in the trunk frame),
        the other joints hold ``robot.arm_pose``. Cached per parameter set.
        """
        if params not in self._standing:
            legs = standing_leg_angles(
                self._ik, params, control_dt=self.dt, max_solves=STANDING_IK_MAX_SOLVES
            )
            pose = np.zeros(self.model.nu)
            for index, angle in self._ids.arm_targets.items():
                pose[index] = angle
            pose[self._ids.leg_index] = legs
            self._standing[params] = pose
        return self._standing[params].copy()

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Stand the robot on the grass (see "Starting State"); returns (observation, info).

        Args:
            seed: Seed of ``np_random`` (the reset noise).
            options: ``{"command": (vx, vy, wz), "params": WalkParams}``, both optional.
        """
        super().reset(seed=seed)
        options = options or {}
        unknown = sorted(set(options) - set(_RESET_OPTIONS))
        if unknown:
            raise QwalkError(f"unknown reset options {unknown}; valid: {list(_RESET_OPTIONS)}")
        if "command" in options:
            self.set_command(*options["command"])
        if "params" in options:
            self._params = options["params"]
        pose = self.standing_pose(self._params)

        model, data, joints = self.model, self.data, self._ids.joint_qpos
        mujoco.mj_resetData(model, data)
        root = self._ids.root_qpos
        data.qpos[root : root + 7] = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
        data.qpos[joints] = pose
        mujoco.mj_kinematics(model, data)
        self._put_soles_on_floor()
        noise = self.np_random.uniform(-self.reset_noise_scale, self.reset_noise_scale, model.nu)
        data.qpos[joints] += noise
        data.ctrl[:] = pose
        fill_control_history(model, data)  # a delayed servo would chase the zeros of the reset
        mujoco.mj_forward(model, data)
        return self.observation(), self._info()

    def _put_soles_on_floor(self) -> None:
        """Move the free trunk so that the soles lie flat at z = 0 around the origin, facing +x.

        Uses the sole poses of the last ``mj_kinematics`` with the trunk at the world origin, where
        the world frame is the trunk frame: the new trunk pose is the inverse of the left sole's
        rotation, shifted so that the midpoint of the soles lands on the origin.
        """
        data, soles = self.data, self._ids.sole_sites
        sole_to_world = data.site_xmat[soles[0]].reshape(3, 3)
        middle = data.site_xpos[soles].mean(axis=0)
        rotation = sole_to_world.T
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, rotation.ravel())
        root = self._ids.root_qpos
        data.qpos[root : root + 3] = -rotation @ middle
        data.qpos[root + 3 : root + 7] = quat

    def place_base(self, *, height: float, pitch: float) -> None:
        """Put the trunk at (0, 0, ``height``) [m] pitched by ``pitch`` [rad], at rest; keep joints.

        Used to put the robot down after it stepped in the air (the reference's reset_position).
        """
        data, root = self.data, self._ids.root_qpos
        data.qpos[root : root + 3] = (0.0, 0.0, height)
        data.qpos[root + 3 : root + 7] = (math.cos(pitch / 2.0), 0.0, math.sin(pitch / 2.0), 0.0)
        data.qvel[:] = 0.0
        data.qacc_warmstart[:] = 0.0
        mujoco.mj_forward(self.model, data)

    # ------------------------------------------------------------------ step

    def step(
        self, action: np.ndarray
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """Hold ``action`` (nu,) [rad] as servo targets for ``dt`` and return the transition."""
        self.data.ctrl[:] = action
        mujoco.mj_step(self.model, self.data, nstep=self.n_substeps)
        info = self._info()
        terms = self._reward_terms(info)
        info.update(terms)
        reward = sum(terms.values())
        return self.observation(), reward, info["fell"], False, info

    def _reward_terms(self, info: dict[str, Any]) -> dict[str, float]:
        """The named reward terms of the state that ``info`` (of :meth:`_info`) describes (see
        "Rewards"); its heading and velocity are not computed twice."""
        yaw = float(info["base_rpy"][2])
        cos_yaw, sin_yaw = math.cos(yaw), math.sin(yaw)
        vx_world, vy_world, _ = info["base_lin_vel"].tolist()
        vx_cmd, vy_cmd, wz_cmd = self._command.tolist()
        lin_error = (vx_cmd - (cos_yaw * vx_world + sin_yaw * vy_world)) ** 2 + (
            vy_cmd - (-sin_yaw * vx_world + cos_yaw * vy_world)
        ) ** 2
        ang_error = (wz_cmd - self._yaw_rate()) ** 2
        return {
            "reward_tracking_lin_vel": self.tracking_lin_vel_weight
            * math.exp(-lin_error / self.tracking_sigma),
            "reward_tracking_ang_vel": self.tracking_ang_vel_weight
            * math.exp(-ang_error / self.tracking_sigma),
            "reward_alive": 0.0 if info["fell"] else self.alive_weight,
        }

    def _yaw_rate(self) -> float:
        """World z component of the trunk's angular velocity [rad/s]: the last row of the trunk
        rotation (as ``mju_quat2Mat`` forms it) times the body-frame rate of the free joint."""
        w, x, y, z = self._base_quat()
        dof = self._ids.root_dof
        wx, wy, wz = self.data.qvel[dof + 3 : dof + 6].tolist()
        return (
            2.0 * (x * z - w * y) * wx
            + 2.0 * (y * z + w * x) * wy
            + (w * w - x * x - y * y + z * z) * wz
        )

    # ------------------------------------------------------------------ rendering

    def render(self) -> np.ndarray | None:
        """(height, width, 3) uint8 frame of the env's camera (None: no render_mode)."""
        if self.render_mode is None:
            return None
        if self._renderer is None:
            # The offscreen buffer must hold the frame (MuJoCo's default is 640 x 480); a visual
            # setting, which the physics never reads.
            visual = self.model.vis.global_
            visual.offwidth = max(visual.offwidth, self.width)
            visual.offheight = max(visual.offheight, self.height)
            self._renderer = mujoco.Renderer(self.model, self.height, self.width)
        self._renderer.update_scene(self.data, camera=self._camera)
        return self._renderer.render()

    def close(self) -> None:
        """Free the renderer; calling it twice is harmless."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def _rpy(w: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """Roll, pitch, yaw (ZYX Euler angles) [rad] of the unit quaternion (w, x, y, z)."""
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def _check_arguments(
    render_mode: str | None, tracking_sigma: float, reset_noise_scale: float, camera: str
) -> None:
    """Raise a QwalkError naming the first constructor argument out of its range."""
    if render_mode is not None and render_mode not in _RENDER_MODES:
        raise QwalkError(f"render_mode must be None or one of {_RENDER_MODES}, got {render_mode!r}")
    if camera not in CAMERAS:
        raise QwalkError(f"camera must be one of {list(CAMERAS)}, got {camera!r}")
    if tracking_sigma <= 0:
        raise QwalkError(f"tracking_sigma must be positive, got {tracking_sigma}")
    if reset_noise_scale < 0:
        raise QwalkError(f"reset_noise_scale must be >= 0, got {reset_noise_scale}")


def _substeps(control_hz: float, timestep: float) -> int:
    """Physics steps of ``timestep`` [s] per control tick at ``control_hz`` [Hz] (at least 1)."""
    n_substeps = round(1.0 / (control_hz * timestep))
    if n_substeps < 1:
        raise QwalkError(
            f"control_hz must be at most {1.0 / timestep:g} Hz "
            f"(one physics step of {timestep} s), got {control_hz}"
        )
    return n_substeps


def _action_space(model: mujoco.MjModel, robot: Robot) -> spaces.Box:
    """The actuator control ranges as a Box; a RobotError if an actuator has none."""
    unbounded = [
        robot.actuator_joints[i] for i in range(model.nu) if not model.actuator_ctrllimited[i]
    ]
    if unbounded:
        raise RobotError(
            f"robot {robot.name!r}: the actuators of {unbounded} have no ctrlrange "
            "(the action space is bounded by the actuator control ranges)"
        )
    ctrlrange = model.actuator_ctrlrange
    return spaces.Box(low=ctrlrange[:, 0].copy(), high=ctrlrange[:, 1].copy(), dtype=np.float64)


def _observation_space(nu: int) -> spaces.Dict:
    """The observation space for ``nu`` actuators (see "Observation Space")."""
    return spaces.Dict(
        {
            "imu_quat": spaces.Box(-1.0, 1.0, (4,), np.float64),
            "gyro": spaces.Box(-np.inf, np.inf, (3,), np.float64),
            "accelerometer": spaces.Box(-np.inf, np.inf, (3,), np.float64),
            "joint_pos": spaces.Box(-np.inf, np.inf, (nu,), np.float64),
            "joint_vel": spaces.Box(-np.inf, np.inf, (nu,), np.float64),
            "foot_pressure": spaces.Box(0.0, np.inf, (8,), np.float64),
            "command": spaces.Box(-np.inf, np.inf, (3,), np.float64),
        }
    )
