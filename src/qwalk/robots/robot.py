"""Robots: a MuJoCo model plus what the walk needs to know about it, and the registry of built-ins.

A robot is a folder with a ``robot.yaml`` (metadata: legs, sites, stance, parameters) and an MJCF
file, or a reference to an MJCF file shipped by another Python package. The built-in robots live in
``models/<name>/`` (in the source checkout, and as ``qwalk/models`` in the installed wheel).

Every model goes through the same steps when its spec is made (:meth:`Robot.make_spec`), driven by
``robot.yaml`` only, so that no robot is a special case:

1. Load the MJCF with :class:`mujoco.MjSpec` (from a file of the folder or of a package).
2. ``model.strip_visual_meshes``: delete the visual-only mesh geoms (``contype = conaffinity = 0``)
   and the meshes no geom uses any more; the collision geoms left become the visible ones (group 1).
3. ``add_sites``: add the sites a model lacks (sole, IMU), each ``{body, pos, quat}``.
4. ``joint_limits``: set joint ranges ``[lo, hi]`` [rad] and clip the position servos' control
   ranges to them.
5. Give the trunk body a free joint if it has none.
6. Collision groups of ``docs/CONTRACTS.md``: the geoms of the foot bodies (those that carry the
   sole sites) get ``contype=1 conaffinity=1``, every other colliding geom ``contype=2
   conaffinity=0``; visual-only geoms stay out of collisions.
7. Sensors: whatever of ``imu_quat`` / ``imu_gyro`` / ``imu_acc`` (on the IMU site) and the four
   corner touch sensors per foot ``{l,r}_pressure_{lf,lb,rf,rb}`` is missing is added. A touch
   sensor sums the normal forces of the foot contacts inside a box site covering one quarter of the
   sole (from the sole site and ``foot_size``), 1 cm above and below the sole plane.

Example::

    robot = load_robot("wolfgang")
    model = robot.make_model()          # robot on the grass, 2 ms step
"""

from __future__ import annotations

import importlib
import importlib.resources
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import yaml

from qwalk.errors import RobotError
from qwalk.gait.params import WalkParams
from qwalk.terrain import GRASS, Terrain, add_to_spec

__all__ = [
    "COMMON_SEARCH_SPACE",
    "PRESSURE_CORNERS",
    "ROBOT_SEARCH_KEYS",
    "SIDES",
    "ModelSource",
    "Robot",
    "RobotError",
    "SiteSpec",
    "list_robots",
    "load_robot",
    "models_dir",
]

SIDES: tuple[str, str] = ("left", "right")
"""The two legs, in the order used everywhere (left first)."""

PRESSURE_CORNERS: tuple[str, ...] = ("lf", "lb", "rf", "rb")
"""Corners of a foot with a touch sensor: left-front, left-back, right-front, right-back."""

_SIDE_PREFIX = {"left": "l", "right": "r"}
_CORNER_SIGNS = {"lf": (1.0, 1.0), "lb": (-1.0, 1.0), "rf": (1.0, -1.0), "rb": (-1.0, -1.0)}

IMU_SENSORS: dict[str, mujoco.mjtSensor] = {
    "imu_quat": mujoco.mjtSensor.mjSENS_FRAMEQUAT,
    "imu_gyro": mujoco.mjtSensor.mjSENS_GYRO,
    "imu_acc": mujoco.mjtSensor.mjSENS_ACCELEROMETER,
}
"""Sensor name -> type of the IMU sensors on the IMU site."""

PRESSURE_SITE_MARGIN = 0.005
"""[m] The corner sites reach this far beyond the sole outline (contacts on the edge count)."""
PRESSURE_SITE_HALF_HEIGHT = 0.01
"""[m] Half height of the corner sites about the sole plane (a sunk foot's contacts count)."""

VISIBLE_GROUP = 1
"""Geom group of the collision geoms that remain once the visual meshes are stripped."""
SENSOR_SITE_GROUP = 4
"""Geom group of the added sites (hidden by default in the viewer)."""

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

_YAML_REQUIRED = (
    "name",
    "team",
    "height",
    "licence",
    "source",
    "model",
    "trunk_body",
    "legs",
    "sole_sites",
    "imu_site",
    "foot_size",
    "standing_trunk_height",
    "arm_pose",
    "ik_seed",
    "search_space",
)
_YAML_OPTIONAL = ("default_params", "add_sites", "joint_limits")
_MODEL_KEYS = ("file", "package", "path", "extra", "distribution", "strip_visual_meshes")


@dataclass(frozen=True, kw_only=True)
class SiteSpec:
    """A site that the model lacks and ``robot.yaml`` adds.

    Attributes:
        name: Site name.
        body: Name of the body it is attached to.
        pos: (x, y, z) [m] position in the body frame.
        quat: (w, x, y, z) orientation in the body frame.
    """

    name: str
    body: str
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if len(self.pos) != 3 or len(self.quat) != 4:
            raise RobotError(f"site {self.name!r}: pos needs 3 numbers and quat 4")


@dataclass(frozen=True, kw_only=True)
class ModelSource:
    """Where the MJCF of a robot comes from and what is changed in it before use.

    Attributes:
        path: The MJCF file, resolved (for an imported robot: the file it was imported from).
        builder: Makes the spec instead of reading ``path`` as MJCF (set by the URDF import,
            :mod:`qwalk.robots.urdf`); the generic steps run on its spec all the same.
        strip_visual_meshes: Delete the visual-only mesh geoms and the unused meshes.
        add_sites: Sites to add.
        joint_limits: Joint name -> (lo, hi) [rad] range to set.
    """

    path: Path
    builder: Callable[[], mujoco.MjSpec] | None = None
    strip_visual_meshes: bool = False
    add_sites: tuple[SiteSpec, ...] = ()
    joint_limits: dict[str, tuple[float, float]] = field(default_factory=dict)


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
            :data:`PRESSURE_CORNERS`.
        foot_size: (length, width) [m] of the sole.
        standing_trunk_height: [m] height of the trunk origin above the sole plane in the standing
            pose (``ik_seed`` + ``arm_pose``), by forward kinematics.
        arm_pose: Every actuated non-leg joint -> held angle [rad].
        ik_seed: Bent-knee leg pose -> angle [rad], the IK seed and the standing pose.
        default_params: Walk parameters that make this robot walk.
        search_space: Parameter name -> (lo, hi) for the optimizer (13 parameters).
        actuator_joints: Joint name per actuator, in actuator order.
        model_source: How the spec is built (file, stripped meshes, added sites, joint limits).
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
    model_source: ModelSource

    def __post_init__(self) -> None:
        if set(self.leg_joints) != set(SIDES) or set(self.sole_sites) != set(SIDES):
            raise RobotError(f"robot {self.name!r}: legs and sole_sites need keys {SIDES}")
        if self.height <= 0 or self.standing_trunk_height <= 0:
            raise RobotError(f"robot {self.name!r}: height and standing_trunk_height must be > 0")
        if len(self.foot_size) != 2 or min(self.foot_size) <= 0:
            raise RobotError(f"robot {self.name!r}: foot_size must be (length, width) > 0")

    def make_spec(self) -> mujoco.MjSpec:
        """A fresh spec of the robot alone (no floor), with its sites, limits and sensors."""
        return _build_spec(self.model_source, self._sensor_layout())

    def make_model(self, terrain: Terrain = GRASS) -> mujoco.MjModel:
        """The robot on ``terrain`` (the grass by default), compiled; timestep of the terrain."""
        spec = self.make_spec()
        add_to_spec(spec, terrain)
        return _compile(spec, self.name)

    def _sensor_layout(self) -> _SensorLayout:
        return _SensorLayout(
            sole_sites=self.sole_sites,
            imu_site=self.imu_site,
            trunk_body=self.trunk_body,
            foot_size=self.foot_size,
        )


@dataclass(frozen=True, kw_only=True)
class _SensorLayout:
    """What the generic build steps need to know of a robot."""

    sole_sites: Mapping[str, str]
    imu_site: str
    trunk_body: str
    foot_size: tuple[float, float]


# --- registry ---------------------------------------------------------------------------------


def models_dir() -> Path:
    """The folder of the built-in robots.

    ``qwalk/models`` inside an installed wheel, else ``models/`` of the source checkout (next to
    ``src/``, for an editable install).
    """
    installed = Path(str(importlib.resources.files("qwalk"))) / "models"
    if installed.is_dir():
        return installed
    return Path(__file__).resolve().parents[3] / "models"


def list_robots() -> list[str]:
    """Names of the built-in robots (folders of :func:`models_dir` with a ``robot.yaml``)."""
    root = models_dir()
    if not root.is_dir():
        return []
    return sorted(p.name for p in root.iterdir() if (p / "robot.yaml").is_file())


def load_robot(name_or_path: str | Path) -> Robot:
    """Load a built-in robot by name, or a robot of your own from a path.

    Args:
        name_or_path: A name of :func:`list_robots`; or the path of an MJCF (``.xml``) file with a
            ``robot.yaml`` beside it; or the path of a folder with a ``robot.yaml``; or the path
            of a URDF (``.urdf``) file, imported by :func:`qwalk.robots.urdf.load_urdf_robot` (legs,
            soles, ranges and defaults found automatically; an optional override YAML beside it).

    Raises:
        RobotError: Unknown name (the message lists the built-in robots), unsupported file, bad
            ``robot.yaml``, missing package of an optional model, or names of ``robot.yaml``
            (joints, sites, bodies) the model does not have.
    """
    text = str(name_or_path)
    available = list_robots()
    if text in available:
        folder = models_dir() / text
        return _load(folder / "robot.yaml", mjcf=None, builtin=True)
    path = Path(text).expanduser()
    if path.suffix.lower() == ".urdf":
        from qwalk.robots.urdf import load_urdf_robot  # imports this module: import on first use

        return load_urdf_robot(path)
    if path.is_dir() and (path / "robot.yaml").is_file():
        return _load(path / "robot.yaml", mjcf=None, builtin=False)
    if path.suffix.lower() == ".xml":
        if not path.is_file():
            raise RobotError(f"{path}: no such MJCF file")
        meta = path.parent / "robot.yaml"
        if not meta.is_file():
            raise RobotError(f"{path}: no robot.yaml beside the MJCF file ({meta})")
        return _load(meta, mjcf=path.resolve(), builtin=False)
    raise RobotError(
        f"unknown robot {text!r}; the built-in robots are: {', '.join(available) or 'none'} "
        "(or give the path of a URDF .urdf file, or of an MJCF .xml file with a robot.yaml "
        "beside it)"
    )


# --- robot.yaml -------------------------------------------------------------------------------


def _load(meta_path: Path, *, mjcf: Path | None, builtin: bool) -> Robot:
    try:
        meta = yaml.safe_load(meta_path.read_text())
    except yaml.YAMLError as error:
        raise RobotError(f"{meta_path}: not valid YAML: {error}") from None
    if not isinstance(meta, dict):
        raise RobotError(f"{meta_path}: expected a mapping of keys")
    unknown = sorted(set(meta) - set(_YAML_REQUIRED) - set(_YAML_OPTIONAL))
    # With an MJCF path given, robot.yaml need not name the model file.
    missing = [key for key in _YAML_REQUIRED if key not in meta and not (mjcf and key == "model")]
    problems = [f"missing keys {missing}"] if missing else []
    problems += [f"unknown keys {unknown}"] if unknown else []
    if problems:
        raise RobotError(
            f"{meta_path}: {'; '.join(problems)} "
            f"(keys: {', '.join(_YAML_REQUIRED + _YAML_OPTIONAL)})"
        )
    name = str(meta["name"])
    if builtin and name != meta_path.parent.name:
        raise RobotError(f"{meta_path}: name {name!r} differs from its folder name")

    source = ModelSource(
        path=mjcf or _model_path(meta["model"], meta_path, name),
        strip_visual_meshes=_model_option(meta.get("model"), "strip_visual_meshes"),
        add_sites=_sites(meta.get("add_sites") or {}, meta_path),
        joint_limits=_ranges(meta.get("joint_limits") or {}, meta_path, "joint_limits"),
    )
    legs = _mapping(meta["legs"], meta_path, "legs")
    sole_sites = _mapping(meta["sole_sites"], meta_path, "sole_sites")
    for key, value in (("legs", legs), ("sole_sites", sole_sites)):
        if set(value) != set(SIDES):
            raise RobotError(f"{meta_path}: {key} needs the keys left and right")
    robot = Robot(
        name=name,
        team=str(meta["team"]),
        height=float(meta["height"]),
        licence=str(meta["licence"]),
        source=str(meta["source"]),
        model_path=source.path,
        leg_joints={side: tuple(str(j) for j in legs[side]) for side in SIDES},
        sole_sites={side: str(sole_sites[side]) for side in SIDES},
        imu_site=str(meta["imu_site"]),
        trunk_body=str(meta["trunk_body"]),
        pressure_sensors={
            side: tuple(f"{_SIDE_PREFIX[side]}_pressure_{c}" for c in PRESSURE_CORNERS)
            for side in SIDES
        },
        foot_size=_floats(meta["foot_size"], 2, meta_path, "foot_size"),
        standing_trunk_height=float(meta["standing_trunk_height"]),
        arm_pose=_angles(meta["arm_pose"], meta_path, "arm_pose"),
        ik_seed=_angles(meta["ik_seed"], meta_path, "ik_seed"),
        default_params=WalkParams.from_dict(dict(meta.get("default_params") or {})),
        search_space=_search_space(meta["search_space"], meta_path),
        model_source=source,
    )
    return finalize_robot(robot)


def finalize_robot(robot: Robot) -> Robot:
    """Compile `robot`, check its names against the model and fill in ``actuator_joints``.

    The last step of every loader (``robot.yaml`` here, URDF in :mod:`qwalk.robots.urdf`).

    Raises:
        RobotError: MuJoCo cannot compile the model, or names of the metadata are missing.
    """
    model = _compile(robot.make_spec(), robot.name)
    _validate(robot, model)
    actuator_joints = tuple(model.joint(model.actuator_trnid[i, 0]).name for i in range(model.nu))
    return replace(robot, actuator_joints=actuator_joints)


def _model_path(entry: Any, meta_path: Path, name: str) -> Path:
    """Resolve ``model``: a file name next to robot.yaml, or ``{package, path}`` of a package."""
    if isinstance(entry, str):
        entry = {"file": entry}
    if not isinstance(entry, dict) or set(entry) - set(_MODEL_KEYS):
        raise RobotError(
            f"{meta_path}: model must be a file name or a mapping with keys {list(_MODEL_KEYS)}"
        )
    if "file" in entry:
        path = meta_path.parent / str(entry["file"])
    elif "package" in entry and "path" in entry:
        path = _package_file(entry, name)
    else:
        raise RobotError(f"{meta_path}: model needs 'file', or 'package' and 'path'")
    if not path.is_file():
        raise RobotError(f"{meta_path}: model file {path} does not exist")
    return path


def _package_file(entry: dict[str, Any], name: str) -> Path:
    """The model source hook for MJCF shipped in another Python package (e.g. the Menagerie)."""
    package = str(entry["package"])
    try:
        importlib.import_module(package)
    except ImportError:
        extra = entry.get("extra")
        distribution = entry.get("distribution", package)
        how = f"pip install {distribution}"
        if extra:
            how = f"pip install 'qwalk[{extra}]' ({distribution})"
        raise RobotError(
            f"robot {name!r} needs the Python package {package!r}, which is not installed: {how}"
        ) from None
    return Path(str(importlib.resources.files(package))) / str(entry["path"])


def _model_option(entry: Any, key: str) -> bool:
    return bool(entry.get(key, False)) if isinstance(entry, dict) else False


def _mapping(value: Any, meta_path: Path, key: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise RobotError(f"{meta_path}: {key} must be a mapping")
    return value


def _floats(value: Any, n: int, meta_path: Path, key: str) -> tuple[float, ...]:
    try:
        numbers = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        numbers = ()
    if len(numbers) != n:
        raise RobotError(f"{meta_path}: {key} must be {n} numbers, got {value!r}")
    return numbers


def _angles(value: Any, meta_path: Path, key: str) -> dict[str, float]:
    mapping = _mapping(value or {}, meta_path, key)
    try:
        return {str(k): float(v) for k, v in mapping.items()}
    except (TypeError, ValueError):
        raise RobotError(f"{meta_path}: {key} must map joint names to angles [rad]") from None


def _ranges(value: Any, meta_path: Path, key: str) -> dict[str, tuple[float, float]]:
    ranges = {}
    for name, pair in _mapping(value, meta_path, key).items():
        lo, hi = _floats(pair, 2, meta_path, f"{key}.{name}")
        if not lo < hi:
            raise RobotError(f"{meta_path}: {key}.{name} must be [lo, hi] with lo < hi")
        ranges[str(name)] = (lo, hi)
    return ranges


def _sites(value: Any, meta_path: Path) -> tuple[SiteSpec, ...]:
    sites = []
    for name, entry in _mapping(value, meta_path, "add_sites").items():
        entry = _mapping(entry, meta_path, f"add_sites.{name}")
        if "body" not in entry or "pos" not in entry:
            raise RobotError(f"{meta_path}: add_sites.{name} needs body and pos")
        sites.append(
            SiteSpec(
                name=str(name),
                body=str(entry["body"]),
                pos=_floats(entry["pos"], 3, meta_path, f"add_sites.{name}.pos"),
                quat=_floats(entry.get("quat", (1, 0, 0, 0)), 4, meta_path, f"add_sites.{name}"),
            )
        )
    return tuple(sites)


def _search_space(value: Any, meta_path: Path) -> dict[str, tuple[float, float]]:
    """Common ranges merged with the robot's, each clipped to the parameter's bounds."""
    own = _ranges(value, meta_path, "search_space")
    missing = [key for key in ROBOT_SEARCH_KEYS if key not in own]
    if missing:
        raise RobotError(f"{meta_path}: search_space lacks the robot-specific ranges {missing}")
    return merge_search_space(own, meta_path)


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


# --- validation -------------------------------------------------------------------------------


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


# --- building the spec ------------------------------------------------------------------------


def _compile(spec: mujoco.MjSpec, name: str) -> mujoco.MjModel:
    try:
        return spec.compile()
    except ValueError as error:
        raise RobotError(f"robot {name!r}: MuJoCo cannot compile the model: {error}") from None


def _build_spec(source: ModelSource, layout: _SensorLayout) -> mujoco.MjSpec:
    if source.builder is not None:
        spec = source.builder()
    else:
        try:
            spec = mujoco.MjSpec.from_file(str(source.path))
        except ValueError as error:
            raise RobotError(f"{source.path}: MuJoCo cannot read the MJCF: {error}") from None
    if source.strip_visual_meshes:
        _strip_visual_meshes(spec)
    for site in source.add_sites:
        body = spec.body(site.body)
        if body is None:
            raise RobotError(
                f"{source.path}: cannot add site {site.name!r}: no body {site.body!r} "
                f"(bodies: {', '.join(b.name for b in spec.bodies if b.name)})"
            )
        if spec.site(site.name) is None:
            body.add_site(
                name=site.name, pos=list(site.pos), quat=list(site.quat), group=SENSOR_SITE_GROUP
            )
    _set_joint_limits(spec, source)
    if spec.worldbody.geoms:
        raise RobotError(
            f"{source.path}: the MJCF has geoms on the world body (a floor?); "
            "give the robot alone, qwalk adds its own terrain"
        )
    _ensure_free_trunk(spec, layout.trunk_body, source.path)
    feet = _foot_bodies(spec, layout, source.path)
    _set_collision_groups(spec, feet)
    _ensure_sensors(spec, layout, feet, source.path)
    return spec


def _strip_visual_meshes(spec: mujoco.MjSpec) -> None:
    """Delete visual-only mesh geoms and unused meshes; show the collision geoms instead."""
    for geom in list(spec.geoms):
        if geom.contype == 0 and geom.conaffinity == 0 and geom.type == mujoco.mjtGeom.mjGEOM_MESH:
            spec.delete(geom)
    used = {geom.meshname for geom in spec.geoms if geom.type == mujoco.mjtGeom.mjGEOM_MESH}
    for mesh in list(spec.meshes):
        if mesh.name not in used:
            spec.delete(mesh)
    for geom in spec.geoms:
        geom.group = VISIBLE_GROUP


def _set_joint_limits(spec: mujoco.MjSpec, source: ModelSource) -> None:
    for name, (lo, hi) in source.joint_limits.items():
        joint = spec.joint(name)
        if joint is None:
            raise RobotError(
                f"{source.path}: joint_limits names no joint {name!r} "
                f"(joints: {', '.join(j.name for j in spec.joints if j.name)})"
            )
        # The spec keeps angles in the MJCF's unit (degrees unless compiler angle="radian").
        angular = joint.type in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_BALL)
        scale = np.rad2deg(1.0) if angular and spec.compiler.degree else 1.0
        joint.range = [lo * scale, hi * scale]
        joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    for actuator in spec.actuators:
        limits = source.joint_limits.get(actuator.target)
        if limits is None or actuator.gaintype != mujoco.mjtGain.mjGAIN_FIXED:
            continue
        lo, hi = limits
        old_lo, old_hi = actuator.ctrlrange
        if actuator.ctrllimited == mujoco.mjtLimited.mjLIMITED_FALSE or old_lo >= old_hi:
            old_lo, old_hi = lo, hi
        actuator.ctrlrange = [max(lo, old_lo), min(hi, old_hi)]
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE


def _ensure_free_trunk(spec: mujoco.MjSpec, trunk_body: str, path: Path) -> None:
    body = spec.body(trunk_body)
    if body is None:
        raise RobotError(
            f"{path}: no trunk body {trunk_body!r} "
            f"(bodies: {', '.join(b.name for b in spec.bodies if b.name)})"
        )
    if body.parent.name != spec.worldbody.name:
        raise RobotError(f"{path}: trunk body {trunk_body!r} must be a child of the world body")
    if not any(j.type == mujoco.mjtJoint.mjJNT_FREE for j in body.joints):
        if body.joints:
            raise RobotError(f"{path}: trunk body {trunk_body!r} has joints but no free joint")
        body.add_freejoint()


def _colliding(geom: mujoco.MjsGeom) -> bool:
    return geom.contype != 0 or geom.conaffinity != 0


def _foot_bodies(spec: mujoco.MjSpec, layout: _SensorLayout, path: Path) -> dict[str, Any]:
    """The body of each sole site, or its nearest fixed ancestor that has colliding geoms."""
    feet = {}
    for side in SIDES:
        site = spec.site(layout.sole_sites[side])
        if site is None:
            raise RobotError(
                f"{path}: missing sole site {layout.sole_sites[side]!r} "
                f"(sites: {', '.join(s.name for s in spec.sites if s.name) or 'none'})"
            )
        body = site.parent
        while not any(_colliding(g) for g in body.geoms):
            if body.joints or body.name in (layout.trunk_body, spec.worldbody.name):
                raise RobotError(
                    f"{path}: sole site {site.name!r} is not on a foot body with collision geoms"
                )
            body = body.parent
        feet[side] = body
    return feet


def _set_collision_groups(spec: mujoco.MjSpec, feet: Mapping[str, Any]) -> None:
    foot_names = {body.name for body in feet.values()}
    for geom in spec.geoms:
        if not _colliding(geom):
            continue
        is_foot = geom.parent.name in foot_names
        geom.contype = 1 if is_foot else 2
        geom.conaffinity = 1 if is_foot else 0


def _ensure_sensors(
    spec: mujoco.MjSpec, layout: _SensorLayout, feet: Mapping[str, Any], path: Path
) -> None:
    """Add the IMU and foot-pressure sensors (and their sites) that the model lacks."""
    existing = {sensor.name for sensor in spec.sensors}
    if spec.site(layout.imu_site) is None:
        raise RobotError(
            f"{path}: missing imu site {layout.imu_site!r} "
            f"(sites: {', '.join(s.name for s in spec.sites if s.name) or 'none'})"
        )
    for name, kind in IMU_SENSORS.items():
        if name not in existing:
            spec.add_sensor(
                name=name, type=kind, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=layout.imu_site
            )
    wanted = [
        (side, corner, f"{_SIDE_PREFIX[side]}_pressure_{corner}")
        for side in SIDES
        for corner in PRESSURE_CORNERS
    ]
    if all(name in existing for _, _, name in wanted):
        return
    sole_in_foot = _sole_poses_in_feet(spec, layout, feet)
    length, width = layout.foot_size
    half = np.array(
        [
            (length / 2 + PRESSURE_SITE_MARGIN) / 2,
            (width / 2 + PRESSURE_SITE_MARGIN) / 2,
            PRESSURE_SITE_HALF_HEIGHT,
        ]
    )
    for side, corner, name in wanted:
        if name in existing:
            continue
        if spec.site(name) is None:
            sole_pos, sole_rot = sole_in_foot[side]
            sx, sy = _CORNER_SIGNS[corner]
            offset = sole_rot @ np.array([sx * half[0], sy * half[1], 0.0])
            quat = np.empty(4)
            mujoco.mju_mat2Quat(quat, sole_rot.ravel())
            feet[side].add_site(
                name=name,
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=half.tolist(),
                pos=(sole_pos + offset).tolist(),
                quat=quat.tolist(),
                group=SENSOR_SITE_GROUP,
                rgba=[0.9, 0.2, 0.2, 0.3],
            )
        spec.add_sensor(
            name=name,
            type=mujoco.mjtSensor.mjSENS_TOUCH,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=name,
        )


def _sole_poses_in_feet(
    spec: mujoco.MjSpec, layout: _SensorLayout, feet: Mapping[str, Any]
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(position (3,) [m], rotation (3, 3)) of each sole site in its foot body's frame, at q0."""
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    poses = {}
    for side in SIDES:
        site = model.site(layout.sole_sites[side]).id
        body = model.body(feet[side].name).id
        body_rot = data.xmat[body].reshape(3, 3)
        pos = body_rot.T @ (data.site_xpos[site] - data.xpos[body])
        rot = body_rot.T @ data.site_xmat[site].reshape(3, 3)
        poses[side] = (pos, rot)
    return poses
