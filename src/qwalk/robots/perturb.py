"""Perturbed models: a robot as the real one may differ from its model (issue 14).

:class:`ModelPerturbation` is a robot's set of ranges (a ``perturbation`` entry of ``robot.yaml``;
these defaults where it is absent); :meth:`ModelPerturbation.sample` draws one
:class:`Perturbation` from a seed, and :meth:`Perturbation.apply` builds its MuJoCo model from the
robot's own build steps, so that everything downstream (servo envelope, plausibility figures,
delay history) follows. What each setting changes in the compiled model:

==========================  =====================================  =================================
setting                     drawn                                  compiled model
==========================  =====================================  =================================
``mass_scale``              one factor per body                    ``body_mass``, ``body_inertia``
``trunk_com_offset`` [m]    one per axis                           trunk ``body_ipos``
``payload_share`` [-]       one, times the robot's mass            trunk mass, centre and inertia
``friction`` [-]            one                                    the floor's sliding friction
``stall_torque_scale``      one per servo (joint)                  ``actuator_forcerange``,
                                                                   ``dof_damping`` (τs/ω0),
                                                                   ``actuator_gainprm[0]``
``no_load_speed_scale``     one per servo (joint)                  ``dof_damping``,
                                                                   ``actuator_user[0]``
``kp_scale``                one per actuator                       ``actuator_gainprm[0]``,
                                                                   ``actuator_biasprm[1]``
``latency_ticks``           one whole number                       ``actuator_delay``
``joint_offset`` [rad]      one per actuator                       ``actuator_biasprm[0]``
``backlash`` [rad]          one per leg joint (off by default)     a passive hinge ``<joint>_play``
``imu_*``                   per axis                               nothing: the closed loop's
                                                                   observation (:class:`ImuError`)
==========================  =====================================  =================================

Servo figures go through :func:`~qwalk.robots.servos.apply_servos` with a servo type per joint,
so that a weaker servo's force range, back-EMF damping and rated speed agree as in the build. A
servo's position gain is PWM per radian times its stall torque at full PWM, so a stall torque
scale scales the gain too (a low battery or a hot winding makes the servo softer, not just
weaker; with the gain kept, 25 % less back-EMF damping let the joints overshoot their rated
speed on every model of the held-out set). A
robot without a servo model keeps its actuators' figures. A joint offset is the servo's zero off
by δ: it holds ``q_target + δ``, which for a position actuator is the bias ``kp δ`` (the force
range still clips the whole force). The payload sits at the trunk's centre of mass (after its
offset) as a point mass (a heavier battery), which adds no inertia about that centre. Every
sample of one set keeps the same control history length (that of ``latency_ticks``'s upper end)
and the same joints, so that their models have one size and ``mujoco.rollout`` can step them
together.

Backlash is a free play in series with each leg servo: MuJoCo has no deadband, but a body may
carry several joints, so a passive hinge on the servo joint's body, about the same axis, free
within ±play/2 and stopped by its limit, lets the link turn that far with the servo still. It
adds a degree of freedom per leg joint (names, not indices, find the others), its limit
constraints and a small armature (:data:`PLAY_ARMATURE`). On Wolfgang walking at 0.2 m/s the 12
hinges cost 64 % more physics per step with 1° of play (29 -> 47 µs) and 20 % with 0.2°, so the
default range is off; ``backlash: [0.0, 0.01745]`` in ``robot.yaml`` gives issue 14's 0-1°.
Within one set either every model has the play joints or none does.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any, Protocol

import mujoco
import numpy as np

from qwalk.errors import RobotError
from qwalk.robots.build import compile_spec
from qwalk.robots.sensors import add_plausibility_sensors
from qwalk.robots.servos import CONTROL_PERIOD, ServoModel, ServoSpec, apply_servos
from qwalk.terrain import GRASS, Terrain, add_to_spec

__all__ = ["ImuError", "ModelPerturbation", "Perturbation", "parse_perturbation"]

Range = tuple[float, float]
"""(lower, upper) of a uniform draw; lower == upper fixes the value."""
PLAY_ARMATURE = 1e-4
"""Armature of a backlash hinge [kg m²]: about the servo's axis on the servo's body, it has the
same Jacobian column as the servo joint, so the mass matrix is regular only through the
armatures (without one, Wolfgang with a 1° play fell at once and stepped 4.6 times slower);
1e-4 is 0.4 % of Wolfgang's leg servo armature (0.025), a light output stage."""


class Robot(Protocol):
    """What a perturbation reads of a robot (a :class:`~qwalk.robots.robot.Robot`)."""

    name: str
    trunk_body: str
    sole_sites: dict[str, str]
    leg_joints: dict[str, tuple[str, ...]]

    @property
    def servos(self) -> ServoModel | None: ...

    @property
    def control_delay(self) -> int: ...

    def make_spec(self) -> mujoco.MjSpec: ...


@dataclass(frozen=True, kw_only=True)
class ModelPerturbation:
    """The ranges a perturbed model is drawn from (uniformly); the defaults are issue 14's.

    Attributes:
        mass_scale: Factor on each body's mass and inertia [-] (±15 %).
        trunk_com_offset: Offset of the trunk's centre of mass, per axis [m] (±1 cm).
        payload_share: Extra point mass at the trunk's centre of mass, as a share of the robot's
            mass [-] (0-5 %: up to 0.3 kg on the 6.1 kg Wolfgang, a bigger battery).
        friction: Sliding friction of the floor [-] (0.35-0.8; the grass has 0.5).
        stall_torque_scale: Factor on each servo's stall torque [-] (-25 %...0: worn gears, a
            low battery).
        no_load_speed_scale: Factor on each servo's no-load speed [-] (-20 %...0).
        kp_scale: Factor on each position servo's gain [-] (±30 %).
        latency_ticks: Control delay added to the robot's own [8 ms ticks] (0-2, whole numbers).
        joint_offset: Zero error of each servo [rad] (±1°).
        backlash: Total free play of each leg servo [rad] (off: its cost is in the module
            docstring; issue 14 asks for 0-1°).
        imu_tilt_bias: Mounting error of the IMU about its x and y axes [rad] (±1°).
        imu_gyro_bias: Gyro bias per axis [rad/s] (±0.02).
        imu_gyro_noise: Gyro white noise, standard deviation per tick [rad/s] (0.01).
        imu_acc_bias: Accelerometer bias per axis [m/s²] (±0.1).
        imu_acc_noise: Accelerometer white noise, standard deviation per tick [m/s²] (0.05).
    """

    mass_scale: Range = (0.85, 1.15)
    trunk_com_offset: Range = (-0.01, 0.01)
    payload_share: Range = (0.0, 0.05)
    friction: Range = (0.35, 0.8)
    stall_torque_scale: Range = (0.75, 1.0)
    no_load_speed_scale: Range = (0.8, 1.0)
    kp_scale: Range = (0.7, 1.3)
    latency_ticks: Range = (0.0, 2.0)
    joint_offset: Range = (-math.radians(1.0), math.radians(1.0))
    backlash: Range = (0.0, 0.0)
    imu_tilt_bias: Range = (-math.radians(1.0), math.radians(1.0))
    imu_gyro_bias: Range = (-0.02, 0.02)
    imu_gyro_noise: float = 0.01
    imu_acc_bias: Range = (-0.1, 0.1)
    imu_acc_noise: float = 0.05

    def __post_init__(self) -> None:
        for item in fields(self):
            value = getattr(self, item.name)
            if isinstance(value, tuple):
                _check_range(item.name, value)
            elif not value >= 0.0:
                raise RobotError(f"perturbation {item.name} must be >= 0, got {value}")
        for name in ("mass_scale", "stall_torque_scale", "no_load_speed_scale", "kp_scale"):
            if getattr(self, name)[0] <= 0.0:
                raise RobotError(f"perturbation {name} must stay > 0, got {getattr(self, name)}")
        for name in ("payload_share", "friction", "backlash"):
            if getattr(self, name)[0] < 0.0:
                raise RobotError(f"perturbation {name} must be >= 0, got {getattr(self, name)}")
        lo, hi = self.latency_ticks
        if lo < 0.0 or lo != int(lo) or hi != int(hi):
            raise RobotError(
                f"perturbation latency_ticks must be whole numbers >= 0, got {self.latency_ticks}"
            )

    def sample(self, robot: Robot, seed: int | tuple[int, ...]) -> Perturbation:
        """One perturbed robot, drawn from ``seed`` (the same seed: the same draw).

        Draws go in a fixed order over the model's bodies and actuators, so a seed names one
        model of one robot; ``(S, i)`` is the i-th model of a set drawn with seed S.
        """
        rng = np.random.default_rng(seed)
        names = _Names.of(robot)

        def per_name(names: list[str], bounds: Range) -> dict[str, float]:
            return {
                name: float(v)
                for name, v in zip(names, rng.uniform(*bounds, len(names)), strict=True)
            }

        latency_lo, latency_hi = self.latency_ticks
        return Perturbation(
            seed=seed if isinstance(seed, int) else tuple(seed),
            mass_scale=per_name(names.bodies, self.mass_scale),
            trunk_com_offset=_triple(rng.uniform(*self.trunk_com_offset, 3)),
            payload_share=float(rng.uniform(*self.payload_share)),
            friction=float(rng.uniform(*self.friction)),
            stall_torque_scale=per_name(names.servo_joints, self.stall_torque_scale),
            no_load_speed_scale=per_name(names.servo_joints, self.no_load_speed_scale),
            kp_scale=per_name(names.actuated, self.kp_scale),
            latency_ticks=int(rng.integers(int(latency_lo), int(latency_hi) + 1)),
            max_latency_ticks=int(latency_hi),
            joint_offset=per_name(names.actuated, self.joint_offset),
            backlash=per_name(names.legs, self.backlash) if self.backlash[1] > 0.0 else {},
            imu=ImuError(
                tilt_bias=(*rng.uniform(*self.imu_tilt_bias, 2),),  # type: ignore[arg-type]
                gyro_bias=_triple(rng.uniform(*self.imu_gyro_bias, 3)),
                gyro_noise=self.imu_gyro_noise,
                acc_bias=_triple(rng.uniform(*self.imu_acc_bias, 3)),
                acc_noise=self.imu_acc_noise,
            ),
        )

    def edges(self, robot: Robot) -> list[tuple[str, Perturbation]]:
        """One perturbed robot per end of each range that the open loop feels, every other
        setting nominal: (label, perturbation), e.g. ("friction 0.35", ...).

        A per-body or per-joint setting takes its end on every body or joint at once; the
        trunk's centre of mass moves along x, then along y; an end that is the nominal value
        (no payload, full servo torque, no latency) is left out, and so are the IMU errors,
        which only a closed loop senses. The perturbations are not drawn: their ``seed`` is
        ``()``.
        """
        names = _Names.of(robot)
        per_name = {
            "mass_scale": names.bodies,
            "stall_torque_scale": names.servo_joints,
            "no_load_speed_scale": names.servo_joints,
            "kp_scale": names.actuated,
            "joint_offset": names.actuated,
            "backlash": names.legs,
        }
        nominal = Perturbation(seed=(), max_latency_ticks=int(self.latency_ticks[1]))
        edges = []
        for setting, neutral in _OPEN_LOOP_NEUTRAL.items():
            for end in sorted(set(getattr(self, setting)) - {neutral}):
                for label, value in _edge_values(setting, end, per_name.get(setting)):
                    edges.append((label, replace(nominal, **{setting: value})))
        return edges


_OPEN_LOOP_NEUTRAL: dict[str, float] = {
    "mass_scale": 1.0,
    "trunk_com_offset": 0.0,
    "payload_share": 0.0,
    "friction": GRASS.friction[0],
    "stall_torque_scale": 1.0,
    "no_load_speed_scale": 1.0,
    "kp_scale": 1.0,
    "latency_ticks": 0.0,
    "joint_offset": 0.0,
    "backlash": 0.0,
}
"""The settings of :meth:`ModelPerturbation.edges` (all but the IMU's) and their nominal values:
an end equal to it changes nothing."""


def _edge_values(setting: str, end: float, names: list[str] | None) -> list[tuple[str, Any]]:
    """(label, value of ``setting``) of the perturbed robots at one ``end`` of its range."""
    if setting == "trunk_com_offset":
        return [
            (f"{setting} x {end:+g}", (end, 0.0, 0.0)),
            (f"{setting} y {end:+g}", (0.0, end, 0.0)),
        ]
    if names is not None:
        return [(f"{setting} {end:g}", dict.fromkeys(names, end))]
    return [(f"{setting} {end:g}", int(end) if setting == "latency_ticks" else end)]


@dataclass(frozen=True)
class _Names:
    """What a perturbation draws per name, in the order :meth:`ModelPerturbation.sample` draws."""

    bodies: list[str]
    actuated: list[str]
    servo_joints: list[str]
    legs: list[str]

    @classmethod
    def of(cls, robot: Robot) -> _Names:
        spec = robot.make_spec()
        servos = robot.servos
        return cls(
            bodies=[body.name for body in spec.bodies[1:]],
            actuated=[actuator.target for actuator in spec.actuators],
            servo_joints=list(servos.joints) if servos else [],
            legs=[joint for side in ("left", "right") for joint in robot.leg_joints[side]],
        )


def _check_range(name: str, bounds: Range) -> None:
    if len(bounds) != 2 or not all(math.isfinite(v) for v in bounds):
        raise RobotError(f"perturbation {name} must be [lower, upper], got {list(bounds)}")
    if bounds[0] > bounds[1]:
        raise RobotError(f"perturbation {name}: lower {bounds[0]:g} is above upper {bounds[1]:g}")


def _triple(values: np.ndarray) -> tuple[float, float, float]:
    return (float(values[0]), float(values[1]), float(values[2]))


def parse_perturbation(value: Any, where: str) -> ModelPerturbation:
    """The :class:`ModelPerturbation` of a ``robot.yaml`` ``perturbation`` entry: any of its
    settings, ranges as ``[lower, upper]`` (the others keep their defaults).

    Raises:
        RobotError: one line naming the setting (unknown, not numbers, lower above upper).
    """
    if not isinstance(value, Mapping):
        raise RobotError(f"{where}: perturbation must be a mapping of settings")
    known = {item.name: item for item in fields(ModelPerturbation)}
    unknown = sorted(set(map(str, value)) - set(known))
    if unknown:
        raise RobotError(
            f"{where}: perturbation has unknown settings {unknown} (settings: {', '.join(known)})"
        )
    settings: dict[str, Any] = {}
    for name, entry in value.items():
        is_range = isinstance(getattr(ModelPerturbation(), name), tuple)
        try:
            settings[name] = (
                tuple(float(v) for v in entry) if is_range else float(entry)  # type: ignore[union-attr]
            )
        except (TypeError, ValueError):
            shape = "[lower, upper]" if is_range else "a number"
            raise RobotError(
                f"{where}: perturbation {name} must be {shape}, got {entry!r}"
            ) from None
    try:
        return ModelPerturbation(**settings)
    except RobotError as error:
        raise RobotError(f"{where}: {error}") from None


@dataclass(frozen=True, kw_only=True)
class ImuError:
    """The IMU of one perturbed robot: a fixed mounting tilt and biases, and white noise.

    Only a closed loop reads the IMU; the open-loop protocol (the optimizer's) is blind to it.

    Attributes:
        tilt_bias: Rotation of the sensed orientation about the IMU's x and y axes [rad].
        gyro_bias: [rad/s] per axis, IMU frame.
        gyro_noise: Standard deviation per tick [rad/s].
        acc_bias: [m/s²] per axis, IMU frame.
        acc_noise: Standard deviation per tick [m/s²].
    """

    tilt_bias: tuple[float, float] = (0.0, 0.0)
    gyro_bias: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gyro_noise: float = 0.0
    acc_bias: tuple[float, float, float] = (0.0, 0.0, 0.0)
    acc_noise: float = 0.0

    def corrupt(
        self, observation: Mapping[str, np.ndarray], rng: np.random.Generator
    ) -> dict[str, np.ndarray]:
        """``observation`` as this IMU senses it: ``imu_quat`` turned by the tilt (IMU frame),
        ``gyro`` and ``accelerometer`` with their bias and a fresh draw of noise."""
        tilt = np.array([1.0, 0.0, 0.0, 0.0])
        mujoco.mju_quatIntegrate(tilt, np.array([*self.tilt_bias, 0.0]), 1.0)  # rotation vector
        quat = np.empty(4)
        mujoco.mju_mulQuat(quat, np.asarray(observation["imu_quat"], dtype=float), tilt)
        gyro = observation["gyro"] + np.array(self.gyro_bias) + rng.normal(0, self.gyro_noise, 3)
        acc = observation["accelerometer"] + np.array(self.acc_bias)
        return {
            **observation,
            "imu_quat": quat,
            "gyro": gyro,
            "accelerometer": acc + rng.normal(0.0, self.acc_noise, 3),
        }


@dataclass(frozen=True, kw_only=True)
class Perturbation:
    """One perturbed robot: the concrete values drawn by :meth:`ModelPerturbation.sample`.

    Attributes (as in :class:`ModelPerturbation`, per name where drawn per body or joint):
        seed: The seed it was drawn from.
        max_latency_ticks: The upper end of the set's latency range (sizes the control history).
        imu: The IMU errors, for a closed loop.
    """

    seed: int | tuple[int, ...]
    mass_scale: dict[str, float] = field(default_factory=dict)
    trunk_com_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    payload_share: float = 0.0
    friction: float = GRASS.friction[0]
    stall_torque_scale: dict[str, float] = field(default_factory=dict)
    no_load_speed_scale: dict[str, float] = field(default_factory=dict)
    kp_scale: dict[str, float] = field(default_factory=dict)
    latency_ticks: int = 0
    max_latency_ticks: int = 0
    joint_offset: dict[str, float] = field(default_factory=dict)
    backlash: dict[str, float] = field(default_factory=dict)
    imu: ImuError = field(default_factory=ImuError)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    def apply(self, robot: Robot, terrain: Terrain = GRASS) -> mujoco.MjModel:
        """The perturbed robot on ``terrain`` with this draw's floor friction, compiled (the
        steps of :meth:`Robot.make_model` with the changes of the module docstring)."""
        spec = robot.make_spec()
        self.apply_to_spec(spec, robot)
        add_to_spec(spec, replace(terrain, friction=(self.friction, *terrain.friction[1:])))
        add_plausibility_sensors(spec, robot.sole_sites, robot.leg_joints)
        self._size_histories(spec, robot.control_delay)
        return compile_spec(spec, robot.name)

    def apply_to_spec(self, spec: mujoco.MjSpec, robot: Robot) -> None:
        """Everything but the floor, in place on ``spec`` (a :meth:`Robot.make_spec`)."""
        self._inertias(spec, robot.trunk_body)
        self._add_play(spec)
        if robot.servos is not None:
            apply_servos(spec, self._servos(robot.servos))
        for actuator in spec.actuators:
            # A servo's gain is PWM per radian times the motor's stall torque at full PWM, so
            # a weaker motor (low battery, hot winding) is softer by the same factor.
            kp = actuator.gainprm[0] * self.kp_scale.get(actuator.target, 1.0)
            kp *= self.stall_torque_scale.get(actuator.target, 1.0)
            bias = list(actuator.biasprm)
            if actuator.biastype == mujoco.mjtBias.mjBIAS_AFFINE and bias[1] != 0.0:
                bias[1] = -kp
                bias[0] += kp * self.joint_offset.get(actuator.target, 0.0)
            gain = list(actuator.gainprm)
            gain[0] = kp
            actuator.gainprm, actuator.biasprm = gain, bias
            actuator.delay = (robot.control_delay + self.latency_ticks) * CONTROL_PERIOD

    def _add_play(self, spec: mujoco.MjSpec) -> None:
        """A passive hinge ``<joint>_play`` in series with each joint of :attr:`backlash`."""
        # The spec keeps angles in the MJCF's unit (degrees unless compiler angle="radian").
        scale = math.degrees(1.0) if spec.compiler.degree else 1.0
        for name, play in self.backlash.items():
            joint = spec.joint(name)
            joint.parent.add_joint(
                name=f"{name}_play",
                type=mujoco.mjtJoint.mjJNT_HINGE,
                pos=list(joint.pos),
                axis=list(joint.axis),
                range=[-play / 2 * scale, play / 2 * scale],
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                armature=PLAY_ARMATURE,
            )

    def _size_histories(self, spec: mujoco.MjSpec, own_ticks: int) -> None:
        """One history length for the whole set (module docstring), once the terrain has set the
        timestep."""
        longest = (own_ticks + self.max_latency_ticks) * CONTROL_PERIOD
        if longest > 0.0:
            for actuator in spec.actuators:
                actuator.nsample = math.ceil(longest / spec.option.timestep - 1e-9) + 1

    def _inertias(self, spec: mujoco.MjSpec, trunk: str) -> None:
        """Every body's inertial made explicit from the compiled model, then scaled; the trunk's
        centre moved and the payload added."""
        model = spec.compile()
        payload = self.payload_share * float(model.body_subtreemass[0])
        spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
        for index, body in enumerate(spec.bodies[1:], start=1):
            scale = self.mass_scale.get(body.name, 1.0)
            mass = float(model.body_mass[index]) * scale
            ipos = model.body_ipos[index].copy()
            iquat = model.body_iquat[index].copy()
            inertia = model.body_inertia[index] * scale
            if body.name == trunk:
                ipos += np.array(self.trunk_com_offset)
                # A point mass at the centre adds no inertia about it (module docstring).
                mass += payload
            body.explicitinertial = True
            body.fullinertia = [math.nan] * 6  # unset: the principal inertia below holds it
            body.mass, body.ipos, body.iquat, body.inertia = mass, ipos, iquat, inertia

    def _servos(self, servos: ServoModel) -> ServoModel:
        """The robot's servo model with a type of its own per joint, scaled by this draw."""
        types, joints = {}, {}
        for joint, kind in servos.joints.items():
            figures = servos.types[kind]
            name = f"{kind}@{joint}"
            types[name] = ServoSpec(
                name=name,
                stall_torque=figures.stall_torque * self.stall_torque_scale.get(joint, 1.0),
                no_load_speed=figures.no_load_speed * self.no_load_speed_scale.get(joint, 1.0),
                voltage=figures.voltage,
                source=figures.source,
            )
            joints[joint] = name
        return replace(servos, types=types, joints=joints)
