"""The protocol on K perturbed models: each model's figures are those of evaluating it alone, and
the statistics are what they say of them."""

from __future__ import annotations

import json

import numpy as np
import pytest

from _cli import one_line_error
from qwalk.cli.main import main
from qwalk.errors import ParameterError
from qwalk.evaluation import DIRECTIONS as ALL_DIRECTIONS
from qwalk.evaluation import ProtocolConfig, evaluate, evaluate_robust
from qwalk.evaluation.protocol import EvaluationResult
from qwalk.evaluation.robust import robust_statistic
from qwalk.robots import load_robot

WOLFGANG = load_robot("wolfgang")
SHORT = ProtocolConfig(
    ramp=((0.5, 0.5), (1.0, 1.0)),
    stop_seconds=0.5,
    standing_seconds=0.5,
    max_steps_per_direction=3,
    increments={"forward": 0.1, "backward": 0.05, "sideward": 0.025, "turn": 0.5},
)
"""A protocol short enough for a test: 2 s runs, at most three rungs."""
DIRECTIONS = ("forward", "turn")


def _speeds(result: EvaluationResult) -> list[tuple[str, float, float, bool]]:
    return [(run.direction, run.commanded, run.achieved, run.fell) for run in result.runs]


@pytest.mark.parametrize("protocol", ["paper", "fast"])
def test_each_model_scores_as_if_evaluated_alone(protocol: str) -> None:
    params = WOLFGANG.default_params
    robust = evaluate_robust(
        WOLFGANG,
        params,
        3,
        perturbation_seed=5,
        protocol=protocol,
        config=SHORT,
        directions=DIRECTIONS,
    )
    alone = [
        evaluate(
            WOLFGANG,
            params,
            protocol=protocol,
            config=SHORT,
            directions=DIRECTIONS,
            model=perturbation.apply(WOLFGANG),
        )
        for perturbation in robust.perturbations
    ]
    nominal = evaluate(WOLFGANG, params, protocol=protocol, config=SHORT, directions=DIRECTIONS)
    assert _speeds(robust.nominal) == _speeds(nominal)
    for together, single in zip(robust.perturbed, alone, strict=True):
        assert _speeds(together) == _speeds(single)
    assert robust.shared_plans > 0, "the models on one rung share their plans"
    stats = robust.stats()
    assert set(stats) == {*DIRECTIONS, "scalarized"}
    for name in DIRECTIONS:
        speeds = [result.max_speeds[name] for result in alone]
        assert stats[name].nominal == nominal.max_speeds[name]
        assert stats[name].mean == pytest.approx(np.mean(speeds), abs=1e-15)
        assert stats[name].worst == min(speeds)
        best = nominal.best_run(name)
        floor = best.commanded if best else 0.0
        walked = [
            any(r.direction == name and not r.fell and r.commanded >= floor for r in result.runs)
            for result in alone
        ]
        assert stats[name].no_fall == pytest.approx(np.mean(walked))
    scalarized = [result.scalarized for result in alone]
    assert stats["scalarized"].mean == pytest.approx(np.mean(scalarized), abs=1e-15)
    assert stats["scalarized"].worst == min(scalarized)
    worst = robust.objectives("worst")
    assert worst == tuple(min(r.max_speeds[name] for r in alone) for name in ALL_DIRECTIONS)
    median = robust.scalarized_objective("quantile", 0.5)
    assert median == pytest.approx(np.quantile(scalarized, 0.5), abs=1e-15)


def test_the_set_of_a_seed_is_reproducible_and_grows_by_appending() -> None:
    from qwalk.evaluation.robust import draw_perturbations

    four = draw_perturbations(WOLFGANG, 4, seed=2)
    assert draw_perturbations(WOLFGANG, 4, seed=2) == four
    assert draw_perturbations(WOLFGANG, 2, seed=2) == four[:2]
    assert draw_perturbations(WOLFGANG, 2, seed=3) != four[:2]


def test_fewer_than_one_model_and_an_unknown_objective_are_refused() -> None:
    with pytest.raises(ParameterError, match="at least 1 perturbed model, got 0"):
        evaluate_robust(WOLFGANG, WOLFGANG.default_params, 0)
    with pytest.raises(ParameterError, match="unknown robust objective 'median'"):
        robust_statistic([1.0], "median", 0.5)


def test_cli_bad_robust_input_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert "at least 1 perturbed model, got 0" in one_line_error(
        capsys, ["evaluate", "--robust", "0"]
    )
    assert "--perturbation-seed needs --robust K" in one_line_error(
        capsys, ["evaluate", "--perturbation-seed", "3"]
    )
    assert "invalid int value" in one_line_error(capsys, ["evaluate", "--robust", "two"])


@pytest.mark.slow
def test_cli_robust_json_reports_the_statistics(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["evaluate", "--robust", "2", "--protocol", "fast", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["models"] == 2 and len(report["perturbed"]) == 2
    assert set(report["stats"]) == {"forward", "backward", "sideward", "turn", "scalarized"}
    speeds = [model["result"]["max_speeds"]["forward"] for model in report["perturbed"]]
    assert report["stats"]["forward"]["worst"] == min(speeds)
