"""The state machine's transitions: each request is answered once, by the state it asks for."""

from __future__ import annotations

import pytest

from qwalk.gait import WalkState
from qwalk.gait.transitions import Requests, next_state

S = WalkState


@pytest.mark.parametrize(
    ("state", "stop", "expected"),
    [
        (S.START_MOVEMENT, False, S.START_STEP),
        (S.START_MOVEMENT, True, S.STOP_MOVEMENT),
        (S.START_STEP, False, S.WALKING),
        (S.START_STEP, True, S.STOP_STEP),
        (S.WALKING, False, S.WALKING),
        (S.WALKING, True, S.STOP_STEP),
        (S.KICK, True, S.WALKING),
        (S.STOP_STEP, False, S.STOP_MOVEMENT),
        (S.STOP_MOVEMENT, False, S.IDLE),
    ],
)
def test_the_walk_cycle(state: WalkState, stop: bool, expected: WalkState) -> None:
    assert next_state(state, Requests(), stop, left_flies=True) is expected


def test_a_kick_waits_for_its_foot_and_is_answered_once() -> None:
    requests = Requests(kick_left=True)
    assert next_state(S.WALKING, requests, False, left_flies=False) is S.WALKING
    assert next_state(S.WALKING, requests, False, left_flies=True) is S.KICK
    assert requests == Requests()


def test_a_pause_comes_before_a_kick_and_restarts_its_timer() -> None:
    requests = Requests(pause_requested=True, time_paused=0.3, kick_right=True)
    assert next_state(S.WALKING, requests, True, left_flies=False) is S.PAUSED
    assert requests == Requests(kick_right=True)


def test_a_single_step_walks_one_step_then_stops() -> None:
    requests = Requests(single_step=True, single_step_stop=True)
    assert next_state(S.START_MOVEMENT, requests, True, left_flies=True) is S.START_STEP
    assert next_state(S.START_STEP, requests, False, left_flies=False) is S.STOP_STEP
    assert not requests.single_step and requests.single_step_stop
    assert next_state(S.STOP_STEP, requests, False, left_flies=True) is S.STOP_MOVEMENT
    assert next_state(S.STOP_MOVEMENT, requests, False, left_flies=True) is S.IDLE
    assert requests == Requests()
