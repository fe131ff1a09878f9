"""Walk states as the stabilizer's parts see them."""

from __future__ import annotations

from qwalk.gait import WalkState

__all__ = ["FLYING_STATES", "HOLD_STATES"]

FLYING_STATES = (WalkState.START_STEP, WalkState.WALKING, WalkState.KICK, WalkState.STOP_STEP)
"""States with a flying foot, in which a phase reset may end the step."""
HOLD_STATES = (WalkState.IDLE, WalkState.PAUSED)
"""States in which the PID is off and the pose is held: feedback on a robot standing in double
support rocks it (in MuJoCo the pitch loop oscillates at about 2 Hz there)."""
