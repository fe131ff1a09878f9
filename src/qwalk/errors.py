"""The one root of every error qwalk raises on purpose, and the warning of a robot it loads with
defaults."""

from __future__ import annotations


class QwalkError(Exception):
    """Bad input or an unusable configuration; the CLI turns it into exit status 2."""


class ParameterError(QwalkError, ValueError):
    """A walk parameter is unknown, of the wrong type or out of its bounds."""


class RobotError(QwalkError):
    """A robot cannot be found, loaded or understood (missing feet, legs, sites...)."""


class RobotWarning(UserWarning):
    """A robot loads, but with a default for a figure its file leaves out (the CLI prints it as
    one line)."""
