"""qwalk: quintic-spline omnidirectional walking for humanoids, tuned in MuJoCo with Optuna."""

from __future__ import annotations

from qwalk.errors import ParameterError, QwalkError, RobotError

__all__ = ["ParameterError", "QwalkError", "RobotError"]
