"""The override YAML of an imported robot (URDF or MJCF): where detection fails or a figure
needs changing, it has the last word.

It lies beside the URDF (``robot.urdf.yaml`` or ``robot.qwalk.yaml``), or anywhere when given
explicitly (``load_robot(path, config=...)``, ``--robot-config``; the only way for an MJCF file,
so that nothing need be written next to a model installed by another package)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from qwalk.errors import ParameterError, RobotError
from qwalk.gait import WalkParams
from qwalk.geometry import SIDES

__all__ = [
    "OVERRIDE_KEYS",
    "override_arm_pose",
    "override_default_params",
    "override_path",
    "override_search_space",
    "per_joint",
    "read_override_file",
    "read_overrides",
]

OVERRIDE_KEYS = (
    "name",
    "team",
    "height",
    "licence",
    "source",
    "trunk",
    "soles",
    "legs",
    "imu",
    "arm_pose",
    "kp",
    "effort",
    "velocity",
    "armature",
    "default_params",
    "search_space",
)
"""Keys of the override YAML of an imported robot."""


def override_path(urdf: Path) -> Path | None:
    """The override YAML of a URDF, if any: ``robot.urdf.yaml`` or ``robot.qwalk.yaml``."""
    for candidate in (urdf.with_name(urdf.name + ".yaml"), urdf.with_suffix(".qwalk.yaml")):
        if candidate.is_file():
            return candidate
    return None


def read_overrides(
    model: Path, config: str | Path | None = None
) -> tuple[dict[str, Any], Path | None]:
    """The override mapping of an imported robot and its path (``{}, None`` without one).

    ``config`` (a YAML file) if given, else the file beside a URDF (:func:`override_path`).
    """
    if config is not None:
        return read_override_file(Path(config).expanduser())
    path = override_path(model) if model.suffix.lower() == ".urdf" else None
    if path is None:
        return {}, None
    return read_override_file(path)


def read_override_file(path: Path) -> tuple[dict[str, Any], Path]:
    """The override mapping of the YAML file ``path``, keys checked, and ``path``.

    Raises:
        RobotError: no such file, not YAML, not a mapping, unknown keys, bad ``soles``/``legs``.
    """
    if not path.is_file():
        raise RobotError(f"{path}: no such robot config file")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as error:
        raise RobotError(f"{path}: not valid YAML: {str(error).splitlines()[0]}") from None
    if not isinstance(data, dict):
        raise RobotError(f"{path}: expected a mapping of keys ({', '.join(OVERRIDE_KEYS)})")
    unknown = sorted(set(data) - set(OVERRIDE_KEYS))
    if unknown:
        raise RobotError(f"{path}: unknown keys {unknown} (keys: {', '.join(OVERRIDE_KEYS)})")
    for key in ("soles", "legs"):
        if key in data and (not isinstance(data[key], dict) or set(data[key]) != set(SIDES)):
            raise RobotError(f"{path}: {key} needs the keys left and right")
    return data, path


def per_joint(value: Any, joint: str, default: float, where: Path | None, key: str) -> float:
    """An override that is one number for every joint or a mapping joint -> number."""
    if value is None:
        return default
    if isinstance(value, Mapping):
        value = value.get(joint, default)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise RobotError(f"{where}: {key} must be a number or map joint names to numbers") from None


def override_arm_pose(
    arm_pose: dict[str, float], overrides: dict[str, Any], where: Path | None
) -> dict[str, float]:
    """``arm_pose`` with the angles [rad] of the override's ``arm_pose`` (in place, returned)."""
    for name, angle in dict(overrides.get("arm_pose") or {}).items():
        if name not in arm_pose:
            raise RobotError(
                f"{where}: arm_pose names {name!r}, which is not an actuated non-leg joint "
                f"(those are: {', '.join(arm_pose) or 'none'})"
            )
        arm_pose[name] = float(angle)
    return arm_pose


def override_default_params(
    params: WalkParams, overrides: dict[str, Any], where: Path | None
) -> WalkParams:
    """``params`` with the values of the override's ``default_params``."""
    try:
        return params.replace(**dict(overrides.get("default_params") or {}))
    except ParameterError as error:
        raise RobotError(f"{where}: default_params: {error}") from None


def override_search_space(
    own: dict[str, tuple[float, float]], overrides: dict[str, Any], where: Path | None
) -> dict[str, tuple[float, float]]:
    """``own`` with the ranges of the override's ``search_space`` (in place, returned)."""
    for name, pair in dict(overrides.get("search_space") or {}).items():
        try:
            lo, hi = (float(v) for v in pair)
        except (TypeError, ValueError):
            raise RobotError(f"{where}: search_space.{name} must be [lo, hi]") from None
        own[str(name)] = (lo, hi)
    return own
