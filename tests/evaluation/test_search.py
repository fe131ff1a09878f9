"""The search shared by the stabilizer benchmarks: growth, bisection, modes and gains."""

from __future__ import annotations

import math

import pytest

from qwalk.control import StabilizerConfig
from qwalk.errors import QwalkError
from qwalk.evaluation.search import GROWTH, gain, largest_survived, mode_configs


def test_largest_survived_grows_then_bisects_to_the_resolution() -> None:
    tried: list[float] = []

    def below(limit: float):  # type: ignore[no-untyped-def]
        def survives(value: float) -> bool:
            tried.append(value)
            return value <= limit

        return survives

    best = largest_survived([below(3.0), below(2.2)], 1.0, 40.0, 0.01)
    assert 2.2 - 0.01 <= best <= 2.2
    assert tried[:3] == [1.0, 1.0, GROWTH]


def test_largest_survived_stops_at_the_limit_and_is_zero_when_the_start_fails() -> None:
    assert largest_survived([lambda value: True], 1.0, 5.0, 0.1) == 5.0
    assert largest_survived([lambda value: False], 1.0, 5.0, 0.1) == 0.0


def test_mode_configs_and_gain() -> None:
    config = StabilizerConfig()
    assert mode_configs(config, ("off", "on")) == [("off", None), ("on", config)]
    assert mode_configs(None, ("on",))[0][1] == StabilizerConfig()
    with pytest.raises(QwalkError, match=r"unknown mode 'half'; valid: \['off', 'on'\]"):
        mode_configs(None, ("half",))
    assert gain({"off": 2.0, "on": 3.0}) == 1.5
    assert gain({"off": 0.0, "on": 3.0}) == math.inf
    assert gain({"on": 3.0}) is None
