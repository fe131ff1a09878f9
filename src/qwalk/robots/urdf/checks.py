"""Checks of a parsed URDF before it is built: unique names and finite figures.

yourdfpy reads ``nan`` and ``inf`` as numbers and keeps a repeated name twice; MuJoCo would then
fail deep inside the build (or simulate NaNs), so these are one-line RobotErrors here.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import yourdfpy

from qwalk.errors import RobotError

__all__ = ["check_figures", "check_names"]


def check_names(path: Path, urdf: yourdfpy.URDF) -> None:
    """Raise a RobotError if two links or two joints share a name."""
    for kind, items in (("link", urdf.robot.links), ("joint", urdf.robot.joints)):
        repeated = sorted(name for name, n in Counter(i.name for i in items).items() if n > 1)
        if repeated:
            raise RobotError(f"{path}: duplicate {kind} names {repeated}: each must be unique")


def check_figures(path: Path, urdf: yourdfpy.URDF) -> None:
    """Raise a RobotError on a non-finite or negative mass, a non-finite inertia or origin, or a
    moving joint's axis that is not finite and non-zero."""
    for link in urdf.robot.links:
        inertial = link.inertial
        if inertial is None:
            continue
        where = f"link {link.name!r}"
        if inertial.mass is not None and not float(inertial.mass) >= 0.0:
            raise RobotError(f"{path}: {where} has the mass {inertial.mass}; it must be >= 0")
        _finite(path, f"{where} <inertia>", inertial.inertia)
        _finite(path, f"{where} <inertial> <origin>", inertial.origin)
    for joint in urdf.robot.joints:
        where = f"joint {joint.name!r}"
        _finite(path, f"{where} <origin>", joint.origin)
        if joint.axis is not None and joint.type != "fixed":  # a fixed joint's axis is unused
            _finite(path, f"{where} <axis>", joint.axis)
            if not np.any(np.asarray(joint.axis, float)):
                raise RobotError(f"{path}: {where} has the axis 0 0 0")


def _finite(path: Path, what: str, values: Any) -> None:
    if values is not None and not np.all(np.isfinite(np.asarray(values, float))):
        raise RobotError(f"{path}: {what} holds a non-finite number (nan or inf)")
