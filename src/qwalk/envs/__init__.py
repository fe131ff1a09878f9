"""Gymnasium environments of qwalk: ``QuinticWalk-v0``, and the one fall rule.

Registration needs only Gymnasium; the env module (and with it MuJoCo) is imported on first use.
The fall rule (:mod:`qwalk.envs.falls`, numpy only) is shared with the trial protocol.
"""

from __future__ import annotations

import importlib
from typing import Any

import gymnasium

from qwalk.envs.falls import FALL_HEIGHT_RATIO, FALL_TILT, FallRule

__all__ = [
    "DEFAULT_CONTROL_HZ",
    "ENV_ID",
    "FALL_HEIGHT_RATIO",
    "FALL_TILT",
    "MAX_EPISODE_STEPS",
    "FallRule",
    "QuinticWalkEnv",
    "register_envs",
]

ENV_ID = "QuinticWalk-v0"
DEFAULT_CONTROL_HZ = 125.0
"""Control rate of the env and the walk, as on the Bit-Bots robots [Hz]."""
EPISODE_SECONDS = 10.0
"""Episode length of ``QuinticWalk-v0`` at its default control rate [s]."""
MAX_EPISODE_STEPS = round(EPISODE_SECONDS * DEFAULT_CONTROL_HZ)
"""Truncation of ``QuinticWalk-v0``: 1250 steps of 8 ms."""


def register_envs() -> None:
    """Register ``QuinticWalk-v0`` with Gymnasium (once; later calls do nothing)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="qwalk.envs.quintic_walk:QuinticWalkEnv",
            max_episode_steps=MAX_EPISODE_STEPS,
        )


def __getattr__(name: str) -> Any:
    if name == "QuinticWalkEnv":
        return importlib.import_module("qwalk.envs.quintic_walk").QuinticWalkEnv
    raise AttributeError(f"module 'qwalk.envs' has no attribute {name!r}")
