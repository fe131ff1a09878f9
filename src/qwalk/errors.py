"""The one root of every error qwalk raises on purpose, and of the warnings it gives (a robot
loaded with defaults, a study resumed without a version)."""

from __future__ import annotations


class QwalkError(Exception):
    """Bad input or an unusable configuration; the CLI turns it into exit status 2."""


class ParameterError(QwalkError, ValueError):
    """A walk parameter is unknown, of the wrong type or out of its bounds."""


class RobotError(QwalkError):
    """A robot cannot be found, loaded or understood (missing feet, legs, sites...)."""


class QwalkWarning(UserWarning):
    """A warning the CLI prints as one line."""


class RobotWarning(QwalkWarning):
    """A robot loads, but with a default for a figure its file leaves out (the CLI prints it as
    one line)."""


class StudyWarning(QwalkWarning):
    """A study is resumed, but something about it is worth a line (it was unversioned)."""
