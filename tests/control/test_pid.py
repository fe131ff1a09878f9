"""The PID controllers: terms, reset, anti-windup and output limits."""

from __future__ import annotations

import math

import pytest

from qwalk.control import PID, PIDGains, StabilizerConfig

DT = 0.008


def _ticks_to_sign_change(pid: PID, wind_seconds: float) -> int:
    """Wind ``pid`` up with error +1 for ``wind_seconds``, then count ticks of error -1 until the
    output is negative."""
    for _ in range(round(wind_seconds / DT)):
        pid.update(1.0, DT)
    ticks = 0
    while pid.update(-1.0, DT) >= 0.0:
        ticks += 1
    return ticks


def test_pid_anti_windup_unwinds_at_once() -> None:
    gains = {"p": 0.0, "i": 1.0, "d": 0.0, "i_clamp": 0.5, "limit": math.inf}
    with_antiwindup = PID(PIDGains(**gains, antiwindup=True))
    without = PID(PIDGains(**gains, antiwindup=False))
    # Integrating 1/s for 2 s: the clamped state unwinds in 0.5 s, the free one in 2 s.
    assert _ticks_to_sign_change(with_antiwindup, 2.0) * DT == pytest.approx(0.5, abs=2 * DT)
    assert _ticks_to_sign_change(without, 2.0) * DT == pytest.approx(2.0, abs=2 * DT)
    assert abs(with_antiwindup.integral) <= 0.5


def test_pid_anti_windup_stops_integrating_at_the_output_limit() -> None:
    pid = PID(PIDGains(p=0.0, i=1.0, i_clamp=10.0, limit=0.2))
    outputs = [pid.update(1.0, DT) for _ in range(500)]
    assert max(outputs) == pytest.approx(0.2)
    assert pid.integral == pytest.approx(0.2, abs=DT)


def test_pid_terms_and_reset() -> None:
    pid = PID(PIDGains(p=2.0, i=0.0, d=0.5, limit=math.inf))
    assert pid.update(0.1, DT) == pytest.approx(0.2)  # no derivative on the first tick
    assert pid.update(0.2, DT) == pytest.approx(0.4 + 0.5 * 0.1 / DT)
    pid.reset()
    assert pid.update(0.2, DT) == pytest.approx(0.4)


def test_each_pid_has_its_own_output_limit() -> None:
    config = StabilizerConfig()
    assert (config.pid.pitch.limit, config.pid.roll.limit) == (0.034, 0.038)
    pitch, roll = PID(config.pid.pitch), PID(config.pid.roll)
    assert pitch.update(-1.0, DT) == pytest.approx(-0.034)
    assert roll.update(1.0, DT) == pytest.approx(0.038)
