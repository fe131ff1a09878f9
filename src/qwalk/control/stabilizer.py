"""Closed-loop stabilization of the walk: fused-angle PID, phase reset and rest, stability stop.

The open-loop engine (:mod:`qwalk.gait.engine`) knows nothing of the robot's state. The
:class:`Stabilizer` closes the loop once per control tick, between the engine and the IK (reference
§4, ``walk_stabilizer.cpp`` and ``walk_node.cpp`` of the Bit-Bots):

- **PID on fused angles.** Two PID controllers, pitch and roll, act on the error
  ``e = goal − measured`` between the fused angles (Allgeuer & Behnke) of the engine's trunk goal
  (``support_to_trunk``) and of the IMU. Mode ``"orientation"`` (the paper-era code) adds the
  outputs to the goal's fused pitch and roll; mode ``"translation"`` (the later reference) shifts
  the trunk in the support frame by ``(x, y) = (u_pitch, −u_roll)`` [m].
- **Phase reset.** The step ends early (:meth:`qwalk.gait.engine.WalkEngine.end_step`) when the
  flying foot makes ground contact past a minimum phase. Contact is read from the foot-pressure
  sum of the flying foot, the summed joint effort of the flying leg, or the filtered lateral IMU
  acceleration; each source has its own switch, threshold and minimum phase.
- **Phase rest.** On whenever a reset source is: a step then does not end by time but waits for
  contact (:meth:`qwalk.gait.engine.WalkEngine.set_phase_rest`), at most ``max_rest`` seconds.
- **Footstep adaptation.** The trunk's tip (fused-angle error and gyro rate) moves the next
  footstep like a capture point: :meth:`Stabilizer.adapt_command` adds a clipped offset to the
  command, which the engine reads at the next half-step boundary; when the offset changes in
  mid-swing, the step under way is replanned (:meth:`qwalk.gait.engine.WalkEngine.replan_step`);
  while the trunk tips, the flying foot is turned level (:meth:`Stabilizer.flying_target`) so
  that it lands flat (:class:`FootstepConfig`). The reference has no such part.
- **Servo feed-forward.** The sagittal leg joints' targets are sent ahead by the position
  servos' own lag (:class:`FeedForwardConfig`), so that a swing leg stepping out after a push
  reaches its footstep.
- **Velocity correction.** The velocity walked over the last whole step, from leg odometry
  (the measured joint angles and the IMU at each support change), is integrated against the
  command into a correction added to every command (:class:`VelocityConfig`), so that a gait's
  drift and speed scale are walked out; and a command that turns while it walks is sent to the
  feet as the one that walks the trunk at it (:func:`~qwalk.control.velocity.feet_command`).
  The reference has no such part.
- **Stability stop.** Too much roll, pitch or angular velocity requests a pause
  (:meth:`qwalk.gait.engine.WalkEngine.request_pause`): the walk stands in double support at the end
  of the step until ``pause_duration`` after the last request and then walks on. qwalk's PAUSED
  brings the pose to rest with both feet flat (the reference replays the start of the previous
  half step, see reference §1).

Differences from the reference, all deliberate:

- Translation mode moves the trunk by ``y = −u_roll`` (the reference: ``+u_roll``), so that
  positive gains act the same way on both axes: the trunk moves against the side the robot
  tips to (positive fused roll tips the robot to −y, positive fused pitch to +x). The
  reference's roll gains are 0, where the sign does not matter.
- The stability stop compares the pitch with the engine's current trunk goal pitch (the reference
  recomputes it from the step parameters: the same value up to the knot interpolation).
- Phase reset does not fire in START_MOVEMENT and STOP_MOVEMENT (both feet are on the ground
  there, so any contact signal fires at once).
- Phase rest ends after ``max_rest`` seconds even without contact, so that a foot that never
  finds the ground cannot freeze the walk (the reference waits forever).
- The hooks act on the next tick: the method sees the output of this tick's engine update.

The configuration is :class:`StabilizerConfig`; its defaults were tuned on Wolfgang in simulation
(``qwalk.evaluation.tune_pid`` and ``qwalk.evaluation.push_benchmark``); every default
states its reason.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from qwalk.control.config import StabilizerConfig
from qwalk.control.feedforward import FeedForward
from qwalk.control.footstep import FootstepAdaptation
from qwalk.control.fused import FusedAngles, fused_from_frame, fused_from_quat, quat_from_fused
from qwalk.control.phase_reset import PhaseReset
from qwalk.control.pid import PID
from qwalk.control.stability_stop import StabilityStop
from qwalk.control.states import HOLD_STATES
from qwalk.control.velocity import VelocityCorrection
from qwalk.errors import ParameterError
from qwalk.geometry import Frame, pose_frame, rotation_of_quat
from qwalk.kinematics import LegIK

if TYPE_CHECKING:
    from collections.abc import Mapping

    import numpy as np

    from qwalk.gait import WalkEngine, WalkOutput, WalkParams, WalkState
    from qwalk.robots import Robot

__all__ = ["Stabilizer"]

_RESUMING_FROM = (None, *HOLD_STATES)
"""Last states after which a walking state (re)starts the walk."""


class Stabilizer:
    """The closed loop between engine and IK: call :meth:`update` once per tick.

    It holds the two fused-angle PIDs and composes the parts, each with its section of the
    config: :attr:`phase_reset` (:class:`~qwalk.control.phase_reset.PhaseReset`),
    :attr:`stability_stop` (:class:`~qwalk.control.stability_stop.StabilityStop`),
    :attr:`footstep` (:class:`~qwalk.control.footstep.FootstepAdaptation`),
    :attr:`velocity` (:class:`~qwalk.control.velocity.VelocityCorrection`) and
    :attr:`feedforward` (:class:`~qwalk.control.feedforward.FeedForward`).

    Args:
        config: what to do (:class:`StabilizerConfig`).
        robot: the robot; its leg joints, actuator order and actuator gains (for the effort
            source) are read once.
        kinematics: the leg IK whose forward kinematics the velocity correction's odometry
            uses (the controller passes its own; None: one is made when the correction is on).

    Attributes:
        last_error: (pitch, roll) fused-angle error ``goal − measured`` of the last tick [rad].
        last_correction: (pitch, roll) PID outputs of the last tick [m or rad].
        step_offset: (x, y) footstep offset of the last tick [m], in the support frame
            (:class:`FootstepConfig`); :meth:`adapt_command` adds it to the next command.
        resets: number of phase resets fired since :meth:`reset`.
        replans: number of mid-step footstep replans since :meth:`reset`
            (:attr:`FootstepConfig.replan`).
        pauses: number of ticks since :meth:`reset` on which a pause was requested.
    """

    def __init__(
        self, config: StabilizerConfig, robot: Robot, kinematics: LegIK | None = None
    ) -> None:
        if not isinstance(config, StabilizerConfig):
            raise ParameterError(f"config must be a StabilizerConfig, got {type(config).__name__}")
        self.config = config
        self.robot = robot
        self.pitch_pid = PID(config.pid.pitch)
        self.roll_pid = PID(config.pid.roll)
        model = (
            robot.make_model()
            if config.phase_reset.effort.active or config.feedforward.active
            else None
        )
        self.phase_reset = PhaseReset(config.phase_reset, robot, model)
        self.stability_stop = StabilityStop(config.stability_stop)
        self.footstep = FootstepAdaptation(config.footstep)
        if config.velocity.active and kinematics is None:
            kinematics = LegIK(robot)
        self.velocity = VelocityCorrection(config.velocity, robot, kinematics)
        self.feedforward = FeedForward(config.feedforward, robot, model)
        self.reset()

    def reset(self) -> None:
        """Back to the start: PIDs and the IMU filter cleared, counters zeroed."""
        self.pitch_pid.reset()
        self.roll_pid.reset()
        self.phase_reset.reset()
        self.stability_stop.reset()
        self.footstep.reset()
        self.velocity.reset()
        self.feedforward.reset()
        self._last_state: WalkState | None = None
        self._last_time = 0.0
        self.last_error = (0.0, 0.0)
        self.last_correction = (0.0, 0.0)

    @property
    def step_offset(self) -> tuple[float, float]:
        """(x, y) footstep offset of the last tick [m] (settable)."""
        return self.footstep.step_offset

    @step_offset.setter
    def step_offset(self, offset: tuple[float, float]) -> None:
        self.footstep.step_offset = offset

    @property
    def resets(self) -> int:
        """Number of phase resets fired since :meth:`reset`."""
        return self.phase_reset.resets

    @property
    def replans(self) -> int:
        """Number of mid-step footstep replans since :meth:`reset`."""
        return self.footstep.replans

    @property
    def pauses(self) -> int:
        """Number of ticks since :meth:`reset` on which a pause was requested."""
        return self.stability_stop.pauses

    def update(
        self,
        engine: WalkEngine,
        output: WalkOutput,
        observation: Mapping[str, np.ndarray],
        dt: float,
        action: np.ndarray | None = None,
    ) -> Frame:
        """One tick: drive the engine hooks and return the corrected ``support_to_trunk``.

        Args:
            engine: the engine that produced ``output``; its phase rest is set, and it may get an
                :meth:`~qwalk.gait.engine.WalkEngine.end_step` or a
                :meth:`~qwalk.gait.engine.WalkEngine.request_pause` (effective from the next
                update).
            output: this tick's engine output.
            observation: the ``QuinticWalk-v0`` observation (``imu_quat``, ``gyro``,
                ``accelerometer``, ``joint_pos``, ``joint_vel``, ``foot_pressure``).
            dt: the control period [s].
            action: the joint targets sent on the previous tick (for the effort source).

        Returns:
            The pose of the trunk in the support-sole frame, corrected by the PID, as a
            `~qwalk.geometry.Frame` (the rows of its (4, 4) matrix in floats).
        """
        state = output.state
        if state not in HOLD_STATES and self._last_state in _RESUMING_FROM:
            # The walk starts (the reference resets the PID when a walk starts from standing)
            # or resumes after a pause.
            self.pitch_pid.reset()
            self.roll_pid.reset()
        if state != self._last_state or output.half_step_time < self._last_time:
            self.footstep.start_half_step()
        self._last_state = state
        self._last_time = output.half_step_time
        self.phase_reset.update(engine, output, observation, dt, action)
        self.velocity.update(output, observation, dt, engine.params)
        measured = fused_from_quat(observation["imu_quat"])
        self.stability_stop.update(engine, output, observation)
        support_to_trunk = pose_frame(*output.trunk_xyzrpy)
        goal = fused_from_frame(support_to_trunk)
        self.footstep.update(engine, output, goal, measured, observation, self.velocity.correct)
        if not self.config.pid.active or state in HOLD_STATES:
            self.last_error = self.last_correction = (0.0, 0.0)
            return support_to_trunk
        return self._correct(support_to_trunk, goal, measured, dt)

    def _correct(
        self, support_to_trunk: Frame, goal: FusedAngles, measured: FusedAngles, dt: float
    ) -> Frame:
        """``support_to_trunk`` corrected by the PIDs on the fused-angle error: shifted (mode
        ``"translation"``) or tilted (``"orientation"``)."""
        error_pitch = goal.pitch - measured.pitch
        error_roll = goal.roll - measured.roll
        u_pitch = self.pitch_pid.update(error_pitch, dt)
        u_roll = self.roll_pid.update(error_roll, dt)
        self.last_error = (error_pitch, error_roll)
        self.last_correction = (u_pitch, u_roll)
        (r00, r01, r02, x), (r10, r11, r12, y), row2 = support_to_trunk
        if self.config.pid.mode == "translation":
            return (r00, r01, r02, x + u_pitch), (r10, r11, r12, y - u_roll), row2
        target = FusedAngles(goal.yaw, goal.pitch + u_pitch, goal.roll + u_roll, goal.hemi)
        rows = rotation_of_quat(*quat_from_fused(target))
        return (*rows[0], x), (*rows[1], y), (*rows[2], row2[3])

    def adapt_command(
        self, cmd: tuple[float, float, float], params: WalkParams
    ) -> tuple[float, float, float]:
        """``cmd`` with the velocity correction and the footstep offset of the last
        :meth:`update` added (see :meth:`qwalk.control.velocity.VelocityCorrection.correct` and
        :meth:`qwalk.control.footstep.FootstepAdaptation.adapt_command`)."""
        return self.footstep.adapt_command(self.velocity.correct(cmd), params)

    def flying_target(self, output: WalkOutput) -> Frame:
        """The pose of the flying sole in the support frame (a `~qwalk.geometry.Frame`), its
        orientation turned back by the support foot's tip so that it lands level (see
        :class:`FootstepConfig`)."""
        return self.footstep.flying_target(output)

    def feed_forward(self, action: np.ndarray, dt: float) -> np.ndarray:
        """The joint targets ``action`` (actuator order) sent ahead by the servos' lag on the
        sagittal leg joints (:class:`FeedForwardConfig`); ``action`` itself when that is off
        or on the first tick."""
        return self.feedforward.lead(action, dt)
