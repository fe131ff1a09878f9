"""The registry of built-in robots, :func:`load_robot`, and the ``robot.yaml`` loader.

The built-in robots are the folders of :func:`models_dir` with a ``robot.yaml`` (metadata: legs,
sites, stance, parameters) beside an MJCF file, or a reference to an MJCF file shipped by another
Python package. A URDF path goes to the URDF import (:mod:`qwalk.robots.urdf`), an MJCF path
without a ``robot.yaml`` beside it to the MJCF import (:mod:`qwalk.robots.mjcf`).
"""

from __future__ import annotations

import importlib
import importlib.resources
from pathlib import Path
from typing import Any

import yaml

from qwalk.errors import RobotError
from qwalk.gait import WalkParams
from qwalk.geometry import SIDES
from qwalk.robots.build import ModelSource, SiteSpec, pressure_sensor_names
from qwalk.robots.mjcf import load_mjcf_robot
from qwalk.robots.perturb import ModelPerturbation, parse_perturbation
from qwalk.robots.robot import ROBOT_SEARCH_KEYS, Robot, finalize_robot, merge_search_space
from qwalk.robots.servos import parse_control_delay, parse_servos
from qwalk.robots.urdf import load_urdf_robot

__all__ = ["list_robots", "load_robot", "models_dir"]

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
_YAML_OPTIONAL = (
    "default_params",
    "add_sites",
    "joint_limits",
    "servos",
    "control_delay",
    "perturbation",
    "stabilizer",
)
_MODEL_KEYS = ("file", "package", "path", "extra", "distribution", "strip_visual_meshes")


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


def load_robot(name_or_path: str | Path, config: str | Path | None = None) -> Robot:
    """Load a built-in robot by name, or a robot of your own from a path.

    Args:
        name_or_path: A name of :func:`list_robots`; or the path of an MJCF (``.xml``) file:
            with a ``robot.yaml`` beside it, that describes it, else it is imported by
            :func:`qwalk.robots.mjcf.load_mjcf_robot` (trunk, legs, soles, servos, ranges and
            defaults found automatically); or the path of a folder with a ``robot.yaml``; or the
            path of a URDF (``.urdf``) file, imported by :func:`qwalk.robots.urdf.load_urdf_robot`
            (likewise; an optional override YAML beside it).
        config: An override YAML for an imported robot (URDF, or MJCF without ``robot.yaml``),
            the format of the URDF override file (:mod:`qwalk.robots.overrides`); it replaces
            the one beside a URDF. Nothing need be written next to the model.

    An MJCF file with a ``robot.yaml`` beside it is read by that file; to see what detection
    alone makes of it, call :func:`qwalk.robots.load_mjcf_robot` on the file instead.

    Raises:
        RobotError: Unknown name (the message lists the built-in robots), unsupported file, bad
            ``robot.yaml`` or config, a config for a robot described by a ``robot.yaml``,
            missing package of an optional model, or names of ``robot.yaml`` (joints, sites,
            bodies) the model does not have.
    """
    text = str(name_or_path)
    available = list_robots()
    path = Path(text).expanduser()
    if path.suffix.lower() == ".urdf":
        return load_urdf_robot(path, config)
    if path.suffix.lower() == ".xml" and not (path.parent / "robot.yaml").is_file():
        return load_mjcf_robot(path, config)
    if config is not None:
        raise RobotError(
            f"{text}: a robot config applies to an imported URDF or MJCF file only; this robot "
            "is described by its robot.yaml"
        )
    if text in available:
        return _load(models_dir() / text / "robot.yaml", mjcf=None, builtin=True)
    if path.is_dir() and (path / "robot.yaml").is_file():
        return _load(path / "robot.yaml", mjcf=None, builtin=False)
    if path.suffix.lower() == ".xml":
        if not path.is_file():
            raise RobotError(f"{path}: no such MJCF file")
        return _load(path.parent / "robot.yaml", mjcf=path.resolve(), builtin=False)
    raise RobotError(
        f"unknown robot {text!r}; the built-in robots are: {', '.join(available) or 'none'} "
        "(or give the path of a URDF .urdf or MJCF .xml file)"
    )


# --- robot.yaml -------------------------------------------------------------------------------


def _load(meta_path: Path, *, mjcf: Path | None, builtin: bool) -> Robot:
    """The robot of the ``robot.yaml`` at ``meta_path`` (with ``mjcf`` as its model if given)."""
    meta = _read_meta(meta_path, mjcf=mjcf)
    name = str(meta["name"])
    if builtin and name != meta_path.parent.name:
        raise RobotError(f"{meta_path}: name {name!r} differs from its folder name")

    source = ModelSource(
        path=mjcf or _model_path(meta["model"], meta_path, name),
        strip_visual_meshes=_model_option(meta.get("model"), "strip_visual_meshes"),
        add_sites=_sites(meta.get("add_sites") or {}, meta_path),
        joint_limits=_ranges(meta.get("joint_limits") or {}, meta_path, "joint_limits"),
        servos=parse_servos(meta["servos"], name) if "servos" in meta else None,
        control_delay=parse_control_delay(meta.get("control_delay", 0), name),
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
        pressure_sensors=pressure_sensor_names(),
        foot_size=_floats(meta["foot_size"], 2, meta_path, "foot_size"),
        standing_trunk_height=float(meta["standing_trunk_height"]),
        arm_pose=_angles(meta["arm_pose"], meta_path, "arm_pose"),
        ik_seed=_angles(meta["ik_seed"], meta_path, "ik_seed"),
        default_params=WalkParams.from_dict(dict(meta.get("default_params") or {})),
        search_space=_search_space(meta["search_space"], meta_path),
        model_source=source,
        perturbation=(
            parse_perturbation(meta["perturbation"], str(meta_path))
            if "perturbation" in meta
            else ModelPerturbation()
        ),
        stabilizer=_mapping(meta.get("stabilizer") or {}, meta_path, "stabilizer"),
    )
    return finalize_robot(robot)


def _read_meta(meta_path: Path, *, mjcf: Path | None) -> dict[str, Any]:
    """The mapping of ``robot.yaml``, with every required key and no unknown one."""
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
    return meta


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
