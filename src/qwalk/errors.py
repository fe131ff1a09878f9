"""The one root of every error qwalk raises on purpose."""

from __future__ import annotations


class QwalkError(Exception):
    """Bad input or an unusable configuration; the CLI turns it into exit status 2."""


class ParameterError(QwalkError, ValueError):
    """A walk parameter is unknown, of the wrong type or out of its bounds."""


class RobotError(QwalkError):
    """A robot cannot be found, loaded or understood (missing feet, legs, sites...)."""
