"""Phase reset (the step ends early when the flying foot touches down) and phase rest (the step
waits for that contact), with the contact sources that detect it."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from qwalk.control.checks import check_flag, check_nested, check_number
from qwalk.control.states import FLYING_STATES
from qwalk.gait import WalkState
from qwalk.geometry import SIDES

if TYPE_CHECKING:
    from collections.abc import Mapping

    import mujoco

    from qwalk.gait import WalkEngine, WalkOutput
    from qwalk.robots import Robot

__all__ = ["ImuResetSource", "PhaseReset", "PhaseResetConfig", "ResetSource"]

LEGS_PER_FOOT = 4
"""Pressure cells per foot in ``observation["foot_pressure"]`` (left foot first)."""


@dataclass(frozen=True, kw_only=True)
class ResetSource:
    """One contact signal of the phase reset.

    Attributes:
        active: use this source.
        threshold: contact when the signal exceeds it (effort, pressure) or falls below it (IMU).
        min_phase: the reset may fire only after this fraction of the half step [0, 1].
    """

    active: bool = False
    threshold: float = 0.0
    min_phase: float = 0.5

    def __post_init__(self) -> None:
        check_flag(self, "active")
        check_number(self, "threshold", lo=0.0)
        check_number(self, "min_phase", lo=0.0, hi=1.0)


@dataclass(frozen=True, kw_only=True)
class ImuResetSource(ResetSource):
    """The IMU source: contact when ``|EMA(acc_y)| < threshold`` [m/s²] (the lateral
    acceleration of the trunk passes zero when the weight moves to the landing foot).

    Attributes:
        tau: time constant of the exponential moving average [s], ``α = 1 − exp(−dt/τ)``.
    """

    tau: float = 0.1

    def __post_init__(self) -> None:
        super().__post_init__()
        check_number(self, "tau", lo=1e-6)


@dataclass(frozen=True, kw_only=True)
class PhaseResetConfig:
    """Phase reset (early step end on contact) and phase rest (the step waits for contact).

    Phase rest is on automatically whenever a source is (see :attr:`phase_rest`).

    Attributes:
        pressure: sum of the flying foot's four pressure cells [N]. Default on, 10 N (a sixth of
            Wolfgang's weight; the lifted foot reads 0 N, a landing foot 40-70 N within one tick)
            after 60 % of the half step (the foot lifts off at about 27 %; at the end of the
            half step a foot on flat grass already reads over 40 N).
        effort: sum of |actuator force| of the flying leg's joints [N·m], computed from the last
            action and the observed joint positions and velocities. Default off at 30 N·m
            (reference sim): in MuJoCo the swing-leg effort (7-23 N·m) shows no clear landing.
        imu: filtered lateral acceleration [m/s²]. Default off, 1.4 m/s², τ 0.1 s, after 90 %
            (reference sim): with the pressure cells there is no need for it.
        max_rest: longest time a step may wait for contact under phase rest [s] (0: forever,
            as the reference). Default 0.05 s (6 ticks at 125 Hz): longer waits survived no
            larger pushes, and where the pressure cells miss a contact (MuJoCo's touch sensors
            only see contacts inside their corner sites, so on a height field most of the load
            goes unseen) each step would otherwise stand still for the whole wait.
    """

    pressure: ResetSource = field(
        default_factory=lambda: ResetSource(active=True, threshold=10.0, min_phase=0.6)
    )
    effort: ResetSource = field(
        default_factory=lambda: ResetSource(active=False, threshold=30.0, min_phase=0.6)
    )
    imu: ImuResetSource = field(
        default_factory=lambda: ImuResetSource(active=False, threshold=1.4, min_phase=0.9, tau=0.1)
    )
    max_rest: float = 0.05

    def __post_init__(self) -> None:
        check_nested(self, "pressure", ResetSource)
        check_nested(self, "effort", ResetSource)
        check_nested(self, "imu", ImuResetSource)
        check_number(self, "max_rest", lo=0.0)

    @property
    def phase_rest(self) -> bool:
        """Phase rest is on whenever any reset source is (reference ``setPhaseRest``)."""
        return self.pressure.active or self.effort.active or self.imu.active


class PhaseReset:
    """The stabilizer's phase reset and rest: call :meth:`update` once per tick.

    Args:
        config: the sources and the longest rest (:class:`PhaseResetConfig`).
        robot: the robot; its leg joints and actuator order are read once.
        model: the robot's MuJoCo model, whose actuator gains the effort source reads (only
            needed when that source is on).

    Attributes:
        resets: number of phase resets fired since :meth:`reset`.
    """

    def __init__(
        self, config: PhaseResetConfig, robot: Robot, model: mujoco.MjModel | None
    ) -> None:
        self.config = config
        self._phase_rest = config.phase_rest
        actuators = robot.actuator_joints
        self._leg_index = {
            side: np.array([actuators.index(name) for name in robot.leg_joints[side]])
            for side in SIDES
        }
        self._actuator_model: tuple[np.ndarray, ...] | None = None
        if config.effort.active:
            force_range = np.where(
                model.actuator_forcelimited[:, None].astype(bool),
                model.actuator_forcerange,
                np.array((-np.inf, np.inf)),
            )
            self._actuator_model = (
                model.actuator_gainprm[:, 0].copy(),
                model.actuator_biasprm[:, :3].copy(),
                force_range,
            )
        self.reset()

    def reset(self) -> None:
        """Back to the start: the IMU filter cleared, the counter zeroed."""
        self._acc_y_filtered: float | None = None
        self._last_phase: float | None = None
        self._rest_time = 0.0
        self.resets = 0

    def update(
        self,
        engine: WalkEngine,
        output: WalkOutput,
        observation: Mapping[str, np.ndarray],
        dt: float,
        action: np.ndarray | None,
    ) -> None:
        """Set the engine's phase rest, and end its step on contact or when the rest has timed
        out (:meth:`~qwalk.gait.engine.WalkEngine.end_step`, effective from the next update).

        Args:
            engine: the engine that produced ``output``.
            output: this tick's engine output.
            observation: the ``QuinticWalk-v0`` observation.
            dt: the control period [s].
            action: the joint targets sent on the previous tick (for the effort source).
        """
        engine.set_phase_rest(self._phase_rest)
        if self.config.imu.active:  # the filtered acceleration serves the IMU source only
            self._filter_imu(observation, dt)
        resting = (
            output.state is WalkState.WALKING
            and self._last_phase is not None
            and output.phase == self._last_phase
        )
        self._last_phase = output.phase
        self._rest_time = self._rest_time + dt if resting else 0.0
        if output.state not in FLYING_STATES or output.double_support:
            return
        max_rest = self.config.max_rest
        timed_out = resting and max_rest > 0.0 and self._rest_time >= max_rest
        if timed_out or self._contact(output, observation, action):
            engine.end_step()
            self.resets += 1
            self._rest_time = 0.0
            self._last_phase = None

    def _filter_imu(self, observation: Mapping[str, np.ndarray], dt: float) -> None:
        acc_y = float(observation["accelerometer"][1])
        if self._acc_y_filtered is None:
            self._acc_y_filtered = acc_y
            return
        alpha = 1.0 - math.exp(-dt / self.config.imu.tau)
        self._acc_y_filtered += alpha * (acc_y - self._acc_y_filtered)

    def _contact(
        self,
        output: WalkOutput,
        observation: Mapping[str, np.ndarray],
        action: np.ndarray | None,
    ) -> bool:
        """Whether an active source sees the flying foot on the ground past its min phase."""
        sources = self.config
        fraction = output.step_fraction
        flying = "right" if output.left_support else "left"
        pressure = sources.pressure
        if pressure.active and fraction > pressure.min_phase:
            start = LEGS_PER_FOOT if flying == "right" else 0
            # A Python sum of the four floats: numpy's sum of four adds them in the same order.
            cells = observation["foot_pressure"][start : start + LEGS_PER_FOOT]
            if sum(cells.tolist()) > pressure.threshold:
                return True
        effort = sources.effort
        if (
            effort.active
            and fraction > effort.min_phase
            and action is not None
            and self._leg_effort(flying, observation, action) > effort.threshold
        ):
            return True
        imu = sources.imu
        return (
            imu.active
            and fraction > imu.min_phase
            and self._acc_y_filtered is not None
            and abs(self._acc_y_filtered) < imu.threshold
        )

    def _leg_effort(
        self, side: str, observation: Mapping[str, np.ndarray], action: np.ndarray
    ) -> float:
        """Σ |actuator force| of the leg ``side`` [N·m]: MuJoCo's position servo
        ``gain·ctrl + b₀ + b₁·q + b₂·q̇``, clamped to the force range."""
        assert self._actuator_model is not None
        gain, bias, force_range = self._actuator_model
        index = self._leg_index[side]
        q = np.asarray(observation["joint_pos"])[index]
        qdot = np.asarray(observation["joint_vel"])[index]
        force = (
            gain[index] * np.asarray(action)[index]
            + bias[index, 0]
            + bias[index, 1] * q
            + bias[index, 2] * qdot
        )
        force = np.clip(force, force_range[index, 0], force_range[index, 1])
        return float(np.abs(force).sum())
