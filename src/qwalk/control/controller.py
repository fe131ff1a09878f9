"""`WalkController`: the quintic walk as a policy, observation in, joint position targets out."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np

from qwalk.control.config import StabilizerConfig
from qwalk.control.stabilizer import Stabilizer
from qwalk.errors import ParameterError
from qwalk.gait import WalkEngine, WalkOutput
from qwalk.gait.output import trunk_to_soles
from qwalk.kinematics import IKMethod, IKResult, LegIK

if TYPE_CHECKING:
    from collections.abc import Mapping

    from qwalk.gait import WalkParams
    from qwalk.robots import Robot

__all__ = ["WalkController"]

DEFAULT_CONTROL_DT = 0.008
"""Control period [s]: 125 Hz, the rate of the Bit-Bots walk and of ``QuinticWalk-v0``."""
_US_PER_S = 1e6


class WalkController:
    """Walk engine plus leg IK, mapping a ``QuinticWalk-v0`` observation to an action.

    One tick (:meth:`act`) takes the command ``(vx [m/s], vy [m/s], wz [rad/s])`` from
    ``observation["command"]``, advances the :class:`~qwalk.gait.engine.WalkEngine` by
    ``control_dt``,
    solves the :class:`~qwalk.kinematics.ik.LegIK` for the sole poses in the trunk frame
    (``WalkOutput.trunk_to_soles()``) and returns one position target per actuator, in
    ``robot.actuator_joints`` order: the IK solution for the leg joints, ``robot.arm_pose`` for the
    others. Without a stabilizer the walk is open loop: only the command is read from the
    observation. With ``stabilizer`` (a :class:`~qwalk.control.StabilizerConfig`), a
    :class:`~qwalk.control.Stabilizer` corrects the engine's trunk pose from the IMU and
    drives
    phase reset, phase rest and the stability stop between the engine and the IK, and sends the
    sagittal leg targets ahead by the servos' lag (its feed-forward) after it.

    Example::

        env = QuinticWalkEnv(robot)
        controller = WalkController(robot, robot.default_params, control_dt=env.dt)
        obs, _ = env.reset(options={"command": (0.15, 0.0, 0.0)})
        for _ in range(1250):
            obs, *_ = env.step(controller.act(obs))

    Args:
        robot: The robot; its ``actuator_joints``, ``leg_joints`` and ``arm_pose`` define the
            action layout.
        params: The walk parameters; ``None`` takes ``robot.default_params``.
        control_dt: Period of :meth:`act` [s]; use the env's ``dt``.
        ik_method: The :class:`~qwalk.kinematics.ik.LegIK` solver: ``"newton"`` (the default: damped
            least squares on MuJoCo's site Jacobians, about 5x cheaper than a QP, so that the
            controller costs less than the physics) or ``"mink"`` (a QP per iteration, the general
            path with limits as constraints; both agree on reachable targets).
        stabilizer: The closed-loop stabilization (fused-angle PID, phase reset and rest,
            stability stop); ``None`` (the default, as in the paper's optimization) walks open
            loop.

    Attributes:
        stop: While true, the engine finishes its step and stands (the engine's ``stop`` flag).
            A zero command without ``stop`` steps in place.
        last_output: The engine's :class:`~qwalk.gait.engine.WalkOutput` of the last tick (or None),
            before the stabilizer's correction.
        stabilizer: The :class:`~qwalk.control.Stabilizer`, or None.
        last_ik: The :class:`~qwalk.kinematics.ik.IKResult` of the last tick (or None).
        engine_us: Wall time of the engine (and the stabilizer) in the last tick [µs] (the
            mean per tick of the last :meth:`plan`).
        ik_us: Wall time of the IK in the last tick [µs] (likewise).
    """

    def __init__(
        self,
        robot: Robot,
        params: WalkParams | None = None,
        *,
        control_dt: float = DEFAULT_CONTROL_DT,
        ik_method: IKMethod = "newton",
        stabilizer: StabilizerConfig | None = None,
    ) -> None:
        if control_dt <= 0:
            raise ParameterError(f"control_dt must be positive, got {control_dt}")
        self.robot = robot
        self.control_dt = control_dt
        reach = 0.0 if stabilizer is None else stabilizer.footstep.clearance_reach
        self.engine = WalkEngine(
            robot.default_params if params is None else params, foot_reach=reach
        )
        self.ik = LegIK(robot, method=ik_method)
        self.stabilizer = (
            None if stabilizer is None else Stabilizer(stabilizer, robot, kinematics=self.ik)
        )
        self._last_action: np.ndarray | None = None
        actuators = robot.actuator_joints
        legs = robot.leg_joints["left"] + robot.leg_joints["right"]
        self._leg_index = np.array([actuators.index(name) for name in legs])
        self._hold = np.zeros(len(actuators))
        for name, angle in robot.arm_pose.items():
            self._hold[actuators.index(name)] = angle
        self.stop = False
        self.last_output: WalkOutput | None = None
        self.last_ik: IKResult | None = None
        self.engine_us = 0.0
        self.ik_us = 0.0

    @property
    def params(self) -> WalkParams:
        """The engine's walk parameters (settable; they take effect at the next half step)."""
        return self.engine.params

    @params.setter
    def params(self, params: WalkParams) -> None:
        self.engine.params = params

    def reset(self) -> None:
        """Back to a standing start: engine idle, IK seeded with bent knees, ``stop`` cleared."""
        self.engine.reset()
        self.ik.reset()
        if self.stabilizer is not None:
            self.stabilizer.reset()
        self._last_action = None
        self.stop = False
        self.last_output = None
        self.last_ik = None

    def plan(self, n: int, command: tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray]:
        """``n`` open-loop ticks at one command at once (the optimizer's trials).

        The same targets as ``n`` calls of :meth:`act`, within the IK tolerance: the engine
        advances tick by tick but evaluates its splines in bulk, and the IK solves all ticks in
        one batch (:meth:`~qwalk.kinematics.ik.LegIK.solve_batch`).

        Returns:
            (n, nu) joint position targets [rad] and (n,) the IK's largest sole position error
            per tick [m].

        Raises:
            ParameterError: the controller has a stabilizer (it must see every tick's
                observation) or ``n < 1``.
        """
        if self.stabilizer is not None:
            raise ParameterError("plan is open loop; a stabilized controller must act per tick")
        if n < 1:
            raise ParameterError(f"plan needs at least one tick, got {n}")
        start = time.perf_counter()
        walk = self.engine.plan(self.control_dt, n, command, stop=self.stop)
        trunk_to_left_soles, trunk_to_right_soles = walk.trunk_to_soles()
        engine_done = time.perf_counter()
        result = self.ik.solve_batch(trunk_to_left_soles, trunk_to_right_soles)
        ik_done = time.perf_counter()
        self.engine_us = (engine_done - start) * _US_PER_S / n
        self.ik_us = (ik_done - engine_done) * _US_PER_S / n
        self.last_output = self.engine.output
        self.last_ik = result.tick(n - 1)
        actions = np.tile(self._hold, (n, 1))
        actions[:, self._leg_index] = result.q
        return actions, result.position_error

    def act(self, observation: Mapping[str, np.ndarray]) -> np.ndarray:
        """One control tick: (nu,) joint position targets [rad] for ``observation["command"]``."""
        command = observation["command"]
        vx, vy, wz = (
            command.tolist() if isinstance(command, np.ndarray) else (float(c) for c in command)
        )
        start = time.perf_counter()
        cmd = (vx, vy, wz)
        stabilizer = self.stabilizer
        if stabilizer is not None:
            # Footstep adaptation: the engine reads the command at half-step boundaries only
            # (a change in mid-swing the stabilizer passes on itself, by a replan).
            cmd = stabilizer.adapt_command(cmd, self.engine.params)
        output = self.engine.update(self.control_dt, cmd, stop=self.stop)
        if stabilizer is None:
            trunk_to_left_sole, trunk_to_right_sole = output.trunk_to_soles()
        else:
            support_to_trunk = stabilizer.update(
                self.engine, output, observation, self.control_dt, self._last_action
            )
            trunk_to_left_sole, trunk_to_right_sole = trunk_to_soles(
                support_to_trunk, stabilizer.flying_target(output), output.left_support
            )
        engine_done = time.perf_counter()
        result = self.ik.solve(trunk_to_left_sole, trunk_to_right_sole)
        ik_done = time.perf_counter()
        self.engine_us = (engine_done - start) * _US_PER_S
        self.ik_us = (ik_done - engine_done) * _US_PER_S
        self.last_output, self.last_ik = output, result
        action = self._hold.copy()
        action[self._leg_index] = result.q
        if self.stabilizer is not None:
            action = self.stabilizer.feed_forward(action, self.control_dt)
            self._last_action = action.copy()
        return action
