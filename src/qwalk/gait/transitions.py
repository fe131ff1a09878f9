"""The transitions of the walk state machine: which state follows a half step, given the requests
(kick, pause, single step) that are pending.

IDLE → START_MOVEMENT → START_STEP → WALKING (↔ KICK, → PAUSED → WALKING) → STOP_STEP →
STOP_MOVEMENT → IDLE. A stop (or a single step) ends the walk through STOP_STEP and
STOP_MOVEMENT; a stop during START_MOVEMENT goes back through STOP_MOVEMENT at once.
"""

from __future__ import annotations

from dataclasses import dataclass

from qwalk.gait.output import WalkState

__all__ = ["Requests", "next_state"]


@dataclass(kw_only=True, slots=True)
class Requests:
    """What the state machine has been asked for and not yet done (mutable, one per engine).

    Attributes:
        kick_left: kick with the left foot at its next WALKING half step.
        kick_right: likewise with the right foot.
        pause_requested: pause at the end of the current WALKING half step.
        time_paused: time spent in the current pause [s].
        single_step: make one step, then stop.
        single_step_stop: the walk under way is a single step; it stops whatever ``stop`` says.
    """

    kick_left: bool = False
    kick_right: bool = False
    pause_requested: bool = False
    time_paused: float = 0.0
    single_step: bool = False
    single_step_stop: bool = False


def next_state(state: WalkState, requests: Requests, stop: bool, left_flies: bool) -> WalkState:
    """The state after a half step of ``state``; the requests it answers are cleared.

    Args:
        state: the state of the half step that ends.
        requests: the pending requests (changed in place).
        stop: whether the last command asked to stop.
        left_flies: whether the left foot flies in the next half step.
    """
    stop = stop or requests.single_step_stop
    if state is WalkState.START_MOVEMENT:
        return (
            WalkState.STOP_MOVEMENT if stop and not requests.single_step else WalkState.START_STEP
        )
    if state is WalkState.START_STEP:
        nxt = WalkState.STOP_STEP if stop or requests.single_step else WalkState.WALKING
        requests.single_step = False
        return nxt
    if state is WalkState.WALKING:
        return _after_walking(requests, stop, left_flies)
    if state is WalkState.KICK:
        return WalkState.WALKING
    if state is WalkState.STOP_STEP:
        return WalkState.STOP_MOVEMENT
    requests.single_step_stop = False
    return WalkState.IDLE


def _after_walking(requests: Requests, stop: bool, left_flies: bool) -> WalkState:
    """The state after a WALKING half step: a pause, a kick, a stop step or another step."""
    if requests.pause_requested:
        requests.pause_requested = False
        requests.time_paused = 0.0
        return WalkState.PAUSED
    if (requests.kick_left and left_flies) or (requests.kick_right and not left_flies):
        requests.kick_left = requests.kick_right = False
        return WalkState.KICK
    if stop or requests.single_step:
        requests.single_step = False
        return WalkState.STOP_STEP
    return WalkState.WALKING
