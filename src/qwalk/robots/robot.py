"""The ``Robot`` type: a MuJoCo model plus what the walk needs to know about it.

A robot is a folder with a ``robot.yaml`` (metadata: legs, sites, stance, parameters) and an MJCF
file, or a reference to an MJCF file shipped by another Python package. The built-in robots live in
``models/<name>/`` (in the source checkout, and as ``qwalk/models`` in the installed wheel); the
loaders are :mod:`qwalk.robots.registry` (``robot.yaml``) and :mod:`qwalk.robots.urdf`. Both end
with :func:`finalize_robot`, and every search space is made by :func:`merge_search_space`.

The spec is built by the generic steps of :mod:`qwalk.robots.build`, driven by ``robot.yaml``
only, so that no robot is a special case.

Example::

    robot = load_robot("wolfgang")
    model = robot.make_model()          # robot on the grass, 2 ms step
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import mujoco

from qwalk.errors import RobotError
from qwalk.gait import WalkParams
from qwalk.geometry import SIDES
from qwalk.robots.build import (
    ModelSource,
    SensorLayout,
    build_spec,
    compile_spec,
)
from qwalk.robots.perturb import ModelPerturbation
from qwalk.robots.sensors import add_plausibility_sensors
from qwalk.robots.servos import ServoModel
from qwalk.terrain import GRASS, Terrain, add_to_spec

__all__ = [
    "COMMON_SEARCH_SPACE",
    "ROBOT_SEARCH_KEYS",
    "Robot",
    "finalize_robot",
    "merge_search_space",
]

COMMON_SEARCH_SPACE: dict[str, tuple[float, float]] = {
    "freq": (1.0, 3.0),
    "double_support_ratio": (0.0, 0.5),
    "trunk_pitch": (-0.5, 0.5),
    "trunk_pitch_p_coef_forward": (-2.0, 2.0),
    "trunk_pitch_p_coef_turn": (-0.5, 0.5),
    "trunk_phase": (-0.5, 0.5),
    "trunk_swing": (0.0, 1.0),
}
"""Search ranges that every robot shares (the "PPS search" column of the reference, §3.1).

They are clipped to :meth:`WalkParams.bounds` when a robot is loaded
(``trunk_pitch_p_coef_forward`` becomes the parameter's bound if that is narrower than ±2)."""

ROBOT_SEARCH_KEYS: tuple[str, ...] = (
    "trunk_height",
    "foot_distance",
    "foot_rise",
    "trunk_x_offset",
    "trunk_y_offset",
    "trunk_z_movement",
)
"""The robot-specific search ranges that every ``robot.yaml`` gives (13 optimized in all)."""


@dataclass(frozen=True, kw_only=True)
class Robot:
    """A humanoid model and what the walk needs to know about it.

    Attributes:
        name: Robot name (the folder name for a built-in robot).
        team: Team or maker of the robot.
        height: Height of the robot [m].
        licence: Licence of the model or of the figures it is built from.
        source: Where the model comes from.
        model_path: The MJCF file.
        leg_joints: "left" / "right" -> joint names, hip to ankle.
        sole_sites: "left" / "right" -> site at the centre of the sole (x forward, z up).
        imu_site: Site of the IMU (``imu_quat``, ``imu_gyro``, ``imu_acc`` sensors).
        trunk_body: The free-floating root body.
        pressure_sensors: "left" / "right" -> the four touch sensors of that foot, in the order of
            :data:`~qwalk.robots.build.PRESSURE_CORNERS`.
        foot_size: (length, width) [m] of the sole.
        standing_trunk_height: [m] height of the trunk origin above the sole plane in the standing
            pose (``ik_seed`` + ``arm_pose``), by forward kinematics.
        arm_pose: Every actuated non-leg joint -> held angle [rad].
        ik_seed: Bent-knee leg pose -> angle [rad], the IK seed and the standing pose.
        default_params: Walk parameters that make this robot walk.
        search_space: Parameter name -> (lo, hi) for the optimizer (13 parameters).
        actuator_joints: Joint name per actuator, in actuator order.
        rated_speeds: Actuated joint -> its servo's no-load speed at the supply voltage [rad/s]
            (``actuator_user[0]`` of the model; joints without a rated speed are left out).
        model_source: How the spec is built (file, stripped meshes, added sites, joint limits).
        stabilizer: This robot's stabilizer defaults (``stabilizer`` in ``robot.yaml``): a
            nested mapping of the ``StabilizerConfig`` YAML format over its defaults, read by
            ``qwalk.control.StabilizerConfig.for_robot`` (this layer lies below the control
            one). Not part of the model hash: a study of the open-loop walk does not depend on
            it.
        perturbation: The ranges of this robot's perturbed models (``perturbation`` in
            ``robot.yaml``; issue 14's defaults where absent).
    """

    name: str
    team: str
    height: float
    licence: str
    source: str
    model_path: Path
    leg_joints: dict[str, tuple[str, ...]]
    sole_sites: dict[str, str]
    imu_site: str
    trunk_body: str
    pressure_sensors: dict[str, tuple[str, ...]]
    foot_size: tuple[float, float]
    standing_trunk_height: float
    arm_pose: dict[str, float]
    ik_seed: dict[str, float]
    default_params: WalkParams
    search_space: dict[str, tuple[float, float]]
    actuator_joints: tuple[str, ...] = ()
    rated_speeds: dict[str, float] = field(default_factory=dict)
    model_source: ModelSource
    perturbation: ModelPerturbation = field(default_factory=ModelPerturbation)
    stabilizer: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if set(self.leg_joints) != set(SIDES) or set(self.sole_sites) != set(SIDES):
            raise RobotError(f"robot {self.name!r}: legs and sole_sites need keys {SIDES}")
        if self.height <= 0 or self.standing_trunk_height <= 0:
            raise RobotError(f"robot {self.name!r}: height and standing_trunk_height must be > 0")
        if len(self.foot_size) != 2 or min(self.foot_size) <= 0:
            raise RobotError(f"robot {self.name!r}: foot_size must be (length, width) > 0")

    @property
    def servos(self) -> ServoModel | None:
        """The servo model (``servos`` of ``robot.yaml`` or the URDF limits), if any."""
        return self.model_source.servos

    @property
    def control_delay(self) -> int:
        """Control delay [ticks of 8 ms]: each servo acts on the target sent that many ticks ago."""
        return self.model_source.control_delay

    def make_spec(self) -> mujoco.MjSpec:
        """A fresh spec of the robot alone (no floor), with its sites, limits and sensors."""
        return build_spec(self.model_source, self._sensor_layout())

    def make_model(self, terrain: Terrain = GRASS) -> mujoco.MjModel:
        """The robot on ``terrain`` (the grass by default), compiled; timestep of the terrain."""
        spec = self.make_spec()
        add_to_spec(spec, terrain)
        add_plausibility_sensors(spec, self.sole_sites, self.leg_joints)
        return compile_spec(spec, self.name)

    def _sensor_layout(self) -> SensorLayout:
        return SensorLayout(
            sole_sites=self.sole_sites,
            imu_site=self.imu_site,
            trunk_body=self.trunk_body,
            foot_size=self.foot_size,
        )


def merge_search_space(
    own: Mapping[str, tuple[float, float]], where: Path
) -> dict[str, tuple[float, float]]:
    """:data:`COMMON_SEARCH_SPACE` updated with a robot's ranges, each clipped to its bounds.

    Raises:
        RobotError: an unknown parameter name or a range outside the parameter's bounds (the
            message starts with ``where``).
    """
    meta_path = where
    bounds = WalkParams.bounds()
    unknown = sorted(set(own) - set(bounds))
    if unknown:
        raise RobotError(
            f"{meta_path}: search_space names unknown parameters {unknown} "
            f"(parameters: {', '.join(sorted(bounds))})"
        )
    space = {}
    for name, (lo, hi) in {**COMMON_SEARCH_SPACE, **own}.items():
        bound_lo, bound_hi = bounds[name]
        clipped = (max(lo, bound_lo), min(hi, bound_hi))
        if not clipped[0] < clipped[1]:
            raise RobotError(
                f"{meta_path}: search range {name} [{lo}, {hi}] lies outside the parameter's "
                f"bounds [{bound_lo}, {bound_hi}]"
            )
        space[name] = clipped
    return space


def finalize_robot(robot: Robot) -> Robot:
    """Compile `robot`, check its names against the model, fill in ``actuator_joints`` and
    ``rated_speeds``.

    The last step of every loader (``robot.yaml`` in :mod:`qwalk.robots.registry`, URDF in
    :mod:`qwalk.robots.urdf`).

    Raises:
        RobotError: MuJoCo cannot compile the model, or names of the metadata are missing.
    """
    model = compile_spec(robot.make_spec(), robot.name)
    _validate(robot, model)
    actuator_joints = tuple(model.joint(model.actuator_trnid[i, 0]).name for i in range(model.nu))
    rated = model.actuator_user[:, 0] if model.nuser_actuator else [0.0] * model.nu
    rated_speeds = {j: float(w) for j, w in zip(actuator_joints, rated, strict=True) if w > 0.0}
    return replace(robot, actuator_joints=actuator_joints, rated_speeds=rated_speeds)


def _names(model: mujoco.MjModel, obj: mujoco.mjtObj, count: int) -> list[str]:
    return [mujoco.mj_id2name(model, obj, i) or "" for i in range(count)]


def _validate(robot: Robot, model: mujoco.MjModel) -> None:
    """Raise a RobotError naming every joint/site/body of the metadata that the model lacks."""
    joints = _names(model, mujoco.mjtObj.mjOBJ_JOINT, model.njnt)
    sites = _names(model, mujoco.mjtObj.mjOBJ_SITE, model.nsite)
    bodies = _names(model, mujoco.mjtObj.mjOBJ_BODY, model.nbody)
    leg_joints = [j for side in SIDES for j in robot.leg_joints[side]]
    problems = []
    for kind, wanted, existing in (
        ("joints", leg_joints + list(robot.arm_pose) + list(robot.ik_seed), joints),
        ("sites", [*robot.sole_sites.values(), robot.imu_site], sites),
        ("bodies", [robot.trunk_body], bodies),
    ):
        missing = [name for name in dict.fromkeys(wanted) if name not in existing]
        if missing:
            shown = ", ".join(name for name in existing if name) or "none"
            problems.append(f"missing {kind} {missing} (the model has: {shown})")
    if problems:
        raise RobotError(f"robot {robot.name!r} ({robot.model_path}): " + "; ".join(problems))
    not_joint = [
        model.actuator(i).name
        for i in range(model.nu)
        if model.actuator_trntype[i] != mujoco.mjtTrn.mjTRN_JOINT
    ]
    if not_joint:
        raise RobotError(f"robot {robot.name!r}: actuators not driving a joint: {not_joint}")
    actuated = [model.joint(model.actuator_trnid[i, 0]).name for i in range(model.nu)]
    not_held = [j for j in actuated if j not in leg_joints and j not in robot.arm_pose]
    if not_held:
        raise RobotError(
            f"robot {robot.name!r}: arm_pose must give an angle for every actuated non-leg joint; "
            f"missing {not_held}"
        )
    unactuated = [j for j in leg_joints if j not in actuated]
    if unactuated:
        raise RobotError(f"robot {robot.name!r}: leg joints without an actuator: {unactuated}")
    not_leg = [j for j in robot.ik_seed if j not in leg_joints]
    if not_leg:
        raise RobotError(
            f"robot {robot.name!r}: ik_seed names joints that are not leg joints: {not_leg}"
        )
