"""Validation of the stabilizer configs' fields, with errors that name the field."""

from __future__ import annotations

import math
import numbers

from qwalk.yamlio import FieldError

__all__ = ["check_flag", "check_nested", "check_number", "field_error"]

WHAT = "stabilizer config"
"""What the errors call the configs: ``stabilizer config 'pid.mode': ...``."""


def field_error(key: str, reason: str) -> FieldError:
    """The error of the stabilizer config field ``key`` (dotted once read from a mapping)."""
    return FieldError(WHAT, key, reason)


def check_number(obj: object, name: str, *, lo: float = -math.inf, hi: float = math.inf) -> None:
    """Check (and coerce to float) the numeric field ``name`` of the dataclass ``obj``."""
    value = getattr(obj, name)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise field_error(name, f"must be a number, got {type(value).__name__} {value!r}")
    value = float(value)
    if not lo <= value <= hi:  # also catches NaN
        raise field_error(name, f"= {value:g} is outside [{lo:g}, {hi:g}]")
    object.__setattr__(obj, name, value)


def check_flag(obj: object, name: str) -> None:
    value = getattr(obj, name)
    if not isinstance(value, bool):
        raise field_error(name, f"must be true or false, got {type(value).__name__} {value!r}")


def check_nested(obj: object, name: str, cls: type) -> None:
    value = getattr(obj, name)
    if not isinstance(value, cls):
        raise field_error(name, f"must be a {cls.__name__}, got {type(value).__name__}")
