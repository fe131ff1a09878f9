"""The servo model: a DC servo's torque-speed envelope and bus delay on MuJoCo position actuators.

A Dynamixel-class servo is a P position controller whose output is clipped to the stall torque,
driving a DC motor whose back-EMF brakes in proportion to its speed:

    τ = clip(kp (q_target − q), −τs, τs) − (τs / ω0) q̇        [N m]

so the available torque falls linearly from the stall torque ``τs`` at rest to zero at the no-load
speed ``ω0``, and brakes beyond it. In MuJoCo this is exactly a position actuator with
``forcerange ±τs`` plus the joint ``damping τs/ω0``: the force range clips only the actuator
force, and the damping is a passive force outside the clip, integrated implicitly (no new state,
no cost per step). MuJoCo's own ``dcmotor`` actuator was measured unfit: in its position mode the
controller output is a current command, so back-EMF does not cap the speed.

Both figures are quoted at a voltage; at the robot's supply voltage ``V`` the stall torque and the
no-load speed scale by ``V / voltage``, while ``τs/ω0 = K²/R`` does not depend on it. The build
step :func:`apply_servos` writes ``forcerange``, the joint damping and ``actuator_user[0]`` (the
no-load speed at the supply voltage, the rated speed plausibility figures read) for every joint
the model covers; ``robot.yaml`` (``servos``) or the URDF limits are the single source.

The optional control delay (:func:`apply_control_delay`) is MuJoCo's actuator ``delay``: each
servo acts on the target it was sent ``ticks`` control periods earlier.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import RobotError

__all__ = [
    "CONTROL_PERIOD",
    "SERVO_FIGURES",
    "ServoModel",
    "ServoSpec",
    "apply_control_delay",
    "apply_servos",
    "fill_control_history",
    "fit_delay_history",
    "parse_control_delay",
    "parse_servos",
]

CONTROL_PERIOD = 0.008
"""[s] The control period a ``control_delay`` is counted in (qwalk's 125 Hz tick)."""

SERVO_FIGURES = ("stall_torque", "no_load_speed", "voltage", "source")
"""The keys of one servo type in ``robot.yaml`` (``servos.types.<type>``), all required."""

_SERVOS_KEYS = ("supply_voltage", "types", "joints")


@dataclass(frozen=True, kw_only=True)
class ServoSpec:
    """One servo type: its datasheet figures at one voltage.

    Attributes:
        name: The type, e.g. ``"MX-106"``.
        stall_torque: τs [N m] at ``voltage``.
        no_load_speed: ω0 [rad/s] at ``voltage``.
        voltage: [V] at which the two figures hold.
        source: Where the figures come from.
    """

    name: str
    stall_torque: float
    no_load_speed: float
    voltage: float
    source: str

    def __post_init__(self) -> None:
        for key in ("stall_torque", "no_load_speed", "voltage"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value > 0.0):
                raise RobotError(f"servo type {self.name!r}: {key} must be > 0, got {value}")

    @property
    def damping(self) -> float:
        """The back-EMF damping τs/ω0 [N m s/rad], the same at every voltage."""
        return self.stall_torque / self.no_load_speed

    def torque_at(self, supply_voltage: float) -> float:
        """Stall torque [N m] at ``supply_voltage`` [V]."""
        return self.stall_torque * supply_voltage / self.voltage

    def speed_at(self, supply_voltage: float) -> float:
        """No-load speed [rad/s] at ``supply_voltage`` [V] (the rated speed)."""
        return self.no_load_speed * supply_voltage / self.voltage


@dataclass(frozen=True, kw_only=True)
class ServoModel:
    """The servos of a robot: the supply voltage, the types and which joint uses which.

    Attributes:
        robot: The robot's name, for messages.
        supply_voltage: [V] the robot's supply.
        types: Type name -> its figures.
        joints: Actuated joint -> the name of its type in ``types``.
    """

    robot: str
    supply_voltage: float
    types: Mapping[str, ServoSpec]
    joints: Mapping[str, str]

    def __post_init__(self) -> None:
        if not (math.isfinite(self.supply_voltage) and self.supply_voltage > 0.0):
            raise RobotError(
                f"robot {self.robot!r}: servos: supply_voltage must be > 0, "
                f"got {self.supply_voltage}"
            )
        for joint, kind in self.joints.items():
            if kind not in self.types:
                raise RobotError(
                    f"robot {self.robot!r}: servos: joint {joint!r} uses the unknown type "
                    f"{kind!r} (types: {', '.join(self.types)})"
                )
        for kind in self.types:
            if kind not in self.joints.values():
                raise RobotError(f"robot {self.robot!r}: servo type {kind!r} has no joints")

    def servo(self, joint: str) -> ServoSpec:
        """The servo type of ``joint``."""
        return self.types[self.joints[joint]]


def parse_servos(value: Any, robot: str) -> ServoModel:
    """The :class:`ServoModel` of a ``robot.yaml`` ``servos`` entry::

        servos:
          supply_voltage: 14.8                       # [V]
          types:                                     # figures at `voltage` [V]
            MX-106: {stall_torque: 10.0, no_load_speed: 5.76, voltage: 14.8, source: "..."}
          joints:                                    # type -> the joints it drives
            MX-106: [LHipYaw, LHipRoll]

    Raises:
        RobotError: one line naming the robot, the type or joint and the problem (a key or figure
            missing, a figure not a number or ≤ 0, a joint in two types, a type without joints).
    """
    where = f"robot {robot!r}: servos"
    entry = _mapping(value, where)
    missing = [key for key in _SERVOS_KEYS if key not in entry]
    unknown = sorted(set(entry) - set(_SERVOS_KEYS))
    if missing or unknown:
        raise RobotError(
            f"{where}: missing keys {missing}, unknown keys {unknown} "
            f"(keys: {', '.join(_SERVOS_KEYS)})"
        )
    types = {
        str(name): _servo_type(str(name), figures, robot)
        for name, figures in _mapping(entry["types"], f"{where}.types").items()
    }
    joints: dict[str, str] = {}
    for kind, names in _mapping(entry["joints"], f"{where}.joints").items():
        if not isinstance(names, list) or not names:
            raise RobotError(f"robot {robot!r}: servo type {kind!r} has no joints")
        for joint in map(str, names):
            if joint in joints:
                raise RobotError(
                    f"robot {robot!r}: servos: joint {joint!r} is in two types "
                    f"({joints[joint]!r} and {kind!r})"
                )
            joints[joint] = str(kind)
    return ServoModel(
        robot=robot,
        supply_voltage=_number(entry["supply_voltage"], f"{where}: supply_voltage"),
        types=types,
        joints=joints,
    )


def parse_control_delay(value: Any, robot: str) -> int:
    """The ``control_delay`` of ``robot.yaml``: a whole number of control periods ≥ 0."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise RobotError(
            f"robot {robot!r}: control_delay must be a whole number of {CONTROL_PERIOD * 1e3:g} "
            f"ms ticks >= 0, got {value!r}"
        )
    return value


def _mapping(value: Any, where: str) -> Mapping[Any, Any]:
    if not isinstance(value, Mapping):
        raise RobotError(f"{where} must be a mapping")
    return value


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise RobotError(f"{where} must be a number, got {value!r}")
    return float(value)


def _servo_type(name: str, figures: Any, robot: str) -> ServoSpec:
    where = f"robot {robot!r}: servo type {name!r}"
    figures = _mapping(figures, where)
    missing = [key for key in SERVO_FIGURES if key not in figures]
    unknown = sorted(set(figures) - set(SERVO_FIGURES))
    if missing or unknown:
        problems = [f"missing {missing}"] if missing else []
        problems += [f"unknown keys {unknown}"] if unknown else []
        raise RobotError(f"{where}: {'; '.join(problems)} (keys: {', '.join(SERVO_FIGURES)})")
    numbers = {key: _number(figures[key], f"{where}: {key}") for key in SERVO_FIGURES[:3]}
    try:
        return ServoSpec(name=name, source=str(figures["source"]), **numbers)
    except RobotError as error:
        raise RobotError(f"robot {robot!r}: {error}") from None


# --- build steps ------------------------------------------------------------------------------


def _joint_actuators(spec: mujoco.MjSpec) -> dict[str, mujoco.MjsActuator]:
    return {a.target: a for a in spec.actuators if a.trntype == mujoco.mjtTrn.mjTRN_JOINT}


def apply_servos(spec: mujoco.MjSpec, servos: ServoModel) -> None:
    """Give every joint of ``servos`` its servo (in place).

    The joint's position actuator gets ``forcerange ±τs`` at the supply voltage and
    ``actuator_user[0]`` = the no-load speed at the supply voltage [rad/s]; the joint gets
    ``damping τs/ω0``.

    Raises:
        RobotError: a joint of ``servos`` is not a joint driven by an actuator.
    """
    actuators = _joint_actuators(spec)
    spec.nuser_actuator = max(spec.nuser_actuator, 1)
    for joint_name, kind in servos.joints.items():
        actuator = actuators.get(joint_name)
        if actuator is None:
            raise RobotError(
                f"robot {servos.robot!r}: servo type {kind!r}: joint {joint_name!r} is not an "
                f"actuated joint (actuated: {', '.join(actuators) or 'none'})"
            )
        servo = servos.types[kind]
        torque = servo.torque_at(servos.supply_voltage)
        actuator.forcerange = [-torque, torque]
        actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        user = list(actuator.userdata) or [0.0]
        actuator.userdata = [servo.speed_at(servos.supply_voltage), *user[1:]]
        joint = spec.joint(joint_name)
        joint.damping = [servo.damping, *list(joint.damping)[1:]]


def apply_control_delay(spec: mujoco.MjSpec, ticks: int) -> None:
    """Delay every actuator's control by ``ticks`` control periods (in place; 0: no delay)."""
    if ticks <= 0:
        return
    for actuator in spec.actuators:
        actuator.delay = ticks * CONTROL_PERIOD
    fit_delay_history(spec)


def fit_delay_history(spec: mujoco.MjSpec) -> None:
    """Size each delayed actuator's control history to the spec's present timestep (in place).

    MuJoCo keeps one past control per physics step and silently shortens a delay longer than its
    history, so the history must hold ``delay / timestep`` samples; call this again once the
    terrain has set the timestep (``compile_spec`` does). A longer history is kept (perturbed
    models of one set share one length, :mod:`qwalk.robots.perturb`).
    """
    for actuator in spec.actuators:
        if actuator.delay > 0.0:
            needed = math.ceil(actuator.delay / spec.option.timestep - 1e-9) + 1
            actuator.nsample = max(actuator.nsample, needed)


def fill_control_history(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Fill the control history of every delayed actuator with its present ``data.ctrl``.

    After ``mj_resetData`` the history holds zeros: without this a delayed servo would chase
    target 0 for the first ``delay`` seconds.
    """
    for actuator in np.flatnonzero(model.actuator_delay > 0.0):
        samples = int(model.actuator_history[actuator, 0])
        values = np.full((samples, 1), data.ctrl[actuator])
        mujoco.mj_initCtrlHistory(model, data, int(actuator), None, values)
