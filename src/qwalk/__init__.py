"""qwalk: quintic-spline omnidirectional walking for humanoids, tuned in MuJoCo with Optuna.

Importing the package registers the Gymnasium environment ``QuinticWalk-v0``. The engine side
(``WalkParams``, ``WalkEngine``) is numpy only; the MuJoCo side is imported on first use, so the
engine can be used and timed without MuJoCo.
"""

from __future__ import annotations

import importlib
import os
import sys
from typing import Any

# MuJoCo picks its OpenGL backend once, at its first import: headless Linux needs EGL.
if sys.platform.startswith("linux") and "DISPLAY" not in os.environ:
    os.environ.setdefault("MUJOCO_GL", "egl")

from qwalk.envs import register_envs as _register_envs
from qwalk.errors import ParameterError, QwalkError, RobotError
from qwalk.gait import WalkEngine, WalkOutput, WalkParams, WalkState

_register_envs()

_LAZY = {
    "WalkController": "qwalk.control",
    "VectorWalkController": "qwalk.control",
    "EvaluationResult": "qwalk.evaluation",
    "evaluate": "qwalk.evaluation",
    "Robot": "qwalk.robots",
    "derive_search_space": "qwalk.robots",
    "list_robots": "qwalk.robots",
    "load_robot": "qwalk.robots",
    "WalkReport": "qwalk.evaluation",
    "run_walk": "qwalk.evaluation",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'qwalk' has no attribute {name!r}")


__all__ = [
    "EvaluationResult",
    "ParameterError",
    "QwalkError",
    "Robot",
    "RobotError",
    "VectorWalkController",
    "WalkController",
    "WalkEngine",
    "WalkOutput",
    "WalkParams",
    "WalkReport",
    "WalkState",
    "derive_search_space",
    "evaluate",
    "list_robots",
    "load_robot",
    "run_walk",
]
