"""The search shared by the stabilizer benchmarks: growth, bisection, modes and gains."""

from __future__ import annotations

import math

import pytest

from qwalk.control import StabilizerConfig
from qwalk.errors import QwalkError
from qwalk.evaluation.search import (
    GROWTH,
    gain,
    largest_survived,
    largest_survived_on_grid,
    mode_configs,
    survival_curve,
)
from qwalk.robots import load_robot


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
    robot = load_robot("wolfgang")
    config = StabilizerConfig()
    assert mode_configs(config, ("off", "on"), robot) == [("off", None), ("on", config)]
    assert mode_configs(None, ("on",), robot)[0][1] == StabilizerConfig.for_robot(robot)
    with pytest.raises(QwalkError, match=r"unknown mode 'half'; valid: \['off', 'on'\]"):
        mode_configs(None, ("half",), robot)
    assert gain({"off": 2.0, "on": 3.0}) == 1.5
    assert gain({"off": 0.0, "on": 3.0}) == math.inf
    assert gain({"on": 3.0}) is None


def _threshold_trials(limits: list[float], tried: list[float]):  # type: ignore[no-untyped-def]
    """Trials that survive a value up to their limit, recording every value tried."""

    def trial(limit: float):  # type: ignore[no-untyped-def]
        def survives(value: float) -> bool:
            tried.append(value)
            return value <= limit

        return survives

    return [trial(limit) for limit in limits]


def test_a_survival_curve_runs_every_trial_at_every_value_until_none_survives() -> None:
    tried: list[float] = []
    curve = survival_curve(_threshold_trials([1.2, 2.1, 2.9, 0.7], tried), 0.5, 40.0)
    assert curve.values == (0.5, 1.0, 1.5, 2.0, 2.5, 3.0)
    assert curve.survived == (1.0, 0.75, 0.5, 0.5, 0.25, 0.0)
    assert len(tried) == 4 * len(curve.values) and curve.trials == 4
    assert curve.first_loss() == 1
    assert curve.largest_at_least(0.5) == 2.0 and curve.largest_at_least(1.0) == 0.5
    assert curve.to_dict() == {"values": list(curve.values), "survived": list(curve.survived)}


def test_a_survival_curve_stops_at_the_limit_and_checks_its_step() -> None:
    curve = survival_curve([lambda value: True], 1.0, 3.5)
    assert curve.values == (1.0, 2.0, 3.0) and curve.first_loss() is None
    assert largest_survived_on_grid(curve, [lambda value: True], 0.1) == 3.0
    with pytest.raises(QwalkError, match="need 0 < step <= limit"):
        survival_curve([lambda value: True], 0.0, 3.0)


def test_the_all_survive_figure_of_a_curve_is_bisected_inside_its_first_loss() -> None:
    tried: list[float] = []
    trials = _threshold_trials([1.2, 2.1, 2.9, 0.7], tried)
    curve = survival_curve(trials, 0.5, 40.0)
    tried.clear()
    best = largest_survived_on_grid(curve, trials, 0.01)
    assert 0.7 - 0.01 <= best <= 0.7
    assert all(0.5 < value < 1.0 for value in tried)  # only inside the grid step of the loss
    # A trial that falls at every value: 0, bisected below the first grid value.
    nothing = survival_curve([lambda value: False], 0.5, 40.0)
    assert nothing.survived == (0.0,)
    assert largest_survived_on_grid(nothing, [lambda value: False], 0.1) == 0.0
