"""The ``<limit>`` of a URDF joint as published: the range, effort and velocity it gives, and the
documented defaults for what it leaves out.

CAD exports often write ``<limit effort=… velocity=…/>`` without ``lower``/``upper`` (or with
``lower = upper = 0``), or ``effort="0" velocity="0"``; a ``continuous`` joint has no range by
definition. qwalk fills these in (:data:`DEFAULT_RANGE`, :data:`DEFAULT_EFFORT_PER_WEIGHT`,
:data:`DEFAULT_VELOCITY`) and says so in one :class:`~qwalk.errors.RobotWarning` per import. A range
with ``lower > upper``, or a prismatic joint without one, is a one-line RobotError.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from qwalk.errors import RobotError, RobotWarning

__all__ = [
    "DEFAULT_EFFORT_PER_WEIGHT",
    "DEFAULT_RANGE",
    "DEFAULT_VELOCITY",
    "Limits",
    "joint_limits",
    "warn_defaults",
]

DEFAULT_RANGE = (-math.pi, math.pi)
"""[rad] Range of a hinge whose URDF gives none (``continuous``, or ``revolute`` without ``lower``
and ``upper``): every angle once, so no pose of the robot is ruled out, while the servo targets,
the action space and the IK stay bounded (a walking robot never needs a joint to wrap around)."""
DEFAULT_EFFORT_PER_WEIGHT = 0.1
"""[m] Effort of a joint without a URDF effort limit: the robot's weight times this lever."""
DEFAULT_VELOCITY = 6.0
"""[rad/s] Speed of a joint without a URDF velocity limit (about an MX-106's no-load speed)."""
_SHOWN_NAMES = 4
"""Joint names a warning lists before it only counts the rest."""


@dataclass(frozen=True, kw_only=True)
class Limits:
    """What a joint's ``<limit>`` gives: range [rad or m], effort [N m or N], velocity [rad/s or
    m/s]; None where it gives nothing usable (absent, or zero)."""

    range: tuple[float, float] | None
    effort: float | None
    velocity: float | None


def joint_limits(path: Path, joint: Any) -> Limits:
    """The usable figures of a yourdfpy joint's ``<limit>``.

    Raises:
        RobotError: ``lower > upper``, or a prismatic joint without a range.
    """
    limit = joint.limit
    if limit is None:
        return Limits(range=None, effort=None, velocity=None)
    lower, upper = _figure(limit.lower), _figure(limit.upper)
    if lower is not None and upper is not None and lower > upper:
        raise RobotError(
            f"{path}: joint {joint.name!r} has a limit with lower {lower:g} > upper {upper:g}"
        )
    span = None
    if joint.type != "continuous" and lower is not None and upper is not None and lower < upper:
        span = (lower, upper)
    if span is None and joint.type == "prismatic":
        raise RobotError(
            f"{path}: prismatic joint {joint.name!r} has no limit lower < upper [m]; qwalk gives "
            "a default range to hinges only"
        )
    return Limits(range=span, effort=_positive(limit.effort), velocity=_positive(limit.velocity))


def warn_defaults(
    path: Path,
    limits: dict[str, Limits],
    overrides: dict[str, Any],
    default_effort: float,
) -> None:
    """One RobotWarning naming the joints that take a default range, effort or velocity (none
    when every joint has its figures, from the URDF or the override YAML)."""
    parts = []
    no_range = [name for name, limit in limits.items() if limit.range is None]
    if no_range:
        parts.append(f"{_names(no_range)} without lower/upper get ±π rad")
    for key, default, unit in (
        ("effort", default_effort, "N m"),
        ("velocity", DEFAULT_VELOCITY, "rad/s"),
    ):
        override = overrides.get(key)
        missing = [
            name
            for name, limit in limits.items()
            if getattr(limit, key) is None and not _overridden(override, name)
        ]
        if missing:
            parts.append(f"{_names(missing)} without {key} get {default:.3g} {unit}")
    if parts:
        warnings.warn(f"{path}: joint defaults: {'; '.join(parts)}", RobotWarning, stacklevel=3)


def _figure(value: Any) -> float | None:
    return None if value is None else float(value)


def _positive(value: Any) -> float | None:
    """A URDF effort or velocity; None when absent or 0 (a CAD export's placeholder). A negative
    figure is kept, for the servo model to refuse in one line."""
    return None if value is None or float(value) == 0.0 else float(value)


def _overridden(value: Any, name: str) -> bool:
    """Whether an override (one number, or joint -> number) sets joint ``name``."""
    return value is not None and (not isinstance(value, Mapping) or name in value)


def _names(names: list[str]) -> str:
    """``n joint(s) (a, b, ...)``, the first few names only."""
    shown = ", ".join(repr(n) for n in names[:_SHOWN_NAMES])
    more = ", ..." if len(names) > _SHOWN_NAMES else ""
    return f"{len(names)} joint{'s' if len(names) > 1 else ''} ({shown}{more})"
