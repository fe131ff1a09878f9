"""The one rule that picks a study's best trial for export and baseline, on hand-made trials."""

from __future__ import annotations

from pathlib import Path

import optuna
import pytest

from _robots import held_gait
from _studies import stored_trial
from qwalk.cli.main import main
from qwalk.evaluation import SpeedCap, evaluate
from qwalk.gait import WalkParams
from qwalk.optimize import (
    StudyConfig,
    candidate_trials,
    create_study,
    open_study,
    select_best,
    trial_scalarized,
)
from qwalk.optimize.selection import VALIDATION_MODELS, VALIDATION_SEED
from qwalk.robots import load_robot

LOPSIDED = (0.0, 0.6, 0.5, 3.0)
"""No forward walk, yet the best scalarization: f = 2.2."""
BALANCED = (0.3, 0.3, 0.2, 1.0)
WALKS_ALL_WAYS = (0.4, 0.1, 0.1, 0.5)
DOMINATED = (0.1, 0.1, 0.1, 0.5)


def _study(tmp_path: Path, trials: list[tuple[float, ...]], params=None) -> optuna.Study:  # type: ignore[no-untyped-def]
    config = StudyConfig(robot="wolfgang", sampler="motpe", storage=f"journal:///{tmp_path}/s.log")
    study = create_study(config)
    robot = load_robot("wolfgang")
    for number, speeds in enumerate(trials):
        chosen = (params or {}).get(number)
        study.add_trial(stored_trial(robot, speeds, chosen))  # type: ignore[arg-type]
    return study


def test_the_candidates_walk_every_way_though_a_lopsided_trial_scalarizes_higher(
    tmp_path: Path,
) -> None:
    study = _study(tmp_path, [LOPSIDED, BALANCED, DOMINATED, WALKS_ALL_WAYS])
    top = max(study.best_trials, key=trial_scalarized)
    assert tuple(top.values) == LOPSIDED, "the best scalarization does not walk forward"
    chosen = candidate_trials(study)
    assert [tuple(trial.values) for trial in chosen] == [BALANCED, WALKS_ALL_WAYS]
    assert [tuple(trial.values) for trial in candidate_trials(study, limit=1)] == [BALANCED]


def test_without_a_trial_that_walks_every_way_all_pareto_trials_are_candidates(
    tmp_path: Path,
) -> None:
    study = _study(tmp_path, [LOPSIDED, (0.5, 0.0, 0.1, 0.2)])
    assert [tuple(t.values) for t in candidate_trials(study)] == [LOPSIDED, (0.5, 0.0, 0.1, 0.2)]


def test_a_single_objective_study_ranks_its_trials_by_their_stored_speeds(tmp_path: Path) -> None:
    url = f"journal:///{tmp_path}/tpe.log"
    study = create_study(StudyConfig(robot="wolfgang", sampler="tpe", storage=url))
    robot = load_robot("wolfgang")
    for speeds in (LOPSIDED, BALANCED):
        trial = stored_trial(robot, speeds)
        study.add_trial(
            optuna.trial.create_trial(
                value=trial.user_attrs["scalarized"],
                params=trial.params,
                distributions=trial.distributions,
                user_attrs=trial.user_attrs,
            )
        )
    assert study.best_trial.number == 0
    assert [trial.number for trial in candidate_trials(study)] == [1]


@pytest.mark.slow
def test_export_writes_the_rules_pick_and_trial_n_on_request(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    robot = load_robot("wolfgang")
    lopsided_params = robot.default_params.replace(freq=2.4, foot_rise=0.1)
    study = _study(tmp_path, [LOPSIDED, BALANCED], params={0: lopsided_params, 1: held_gait()})
    url = f"journal:///{tmp_path}/s.log"
    pick = select_best(study, robot)
    assert pick.trial.number == 1
    assert all(speed > 0.0 for speed in pick.result.max_speeds.values()), "the held gait walks"

    export = ["export", "--study", "wolfgang-motpe", "--storage", url]
    out = tmp_path / "best.yaml"
    assert main([*export, "--out", str(out)]) == 0
    assert WalkParams.from_yaml(out) == held_gait()
    assert "trial 1" in capsys.readouterr().out
    assert main([*export, "--out", str(out), "--trial", "0"]) == 0
    assert WalkParams.from_yaml(out) == lopsided_params
    capsys.readouterr()
    assert main([*export, "--out", str(out), "--trial", "5"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no trial 5" in err


@pytest.mark.slow
def test_a_robust_studys_pick_is_the_most_robust_candidate_not_the_nominal_best(
    tmp_path: Path,
) -> None:
    # Measured on the 8 validation models at the first rungs: the held gait is the best on the
    # nominal model (f 0.200, at the cap in every direction) and walks the perturbed ones worse
    # (mean 0.146) than the same gait stepping at 1.65 Hz (mean 0.162, nominal 0.183).
    robot = load_robot("wolfgang")
    fragile = held_gait()
    robust = fragile.replace(freq=1.65)
    config = StudyConfig(
        robot="wolfgang",
        sampler="motpe",
        storage=f"journal:///{tmp_path}/robust.log",
        robust=2,
        robust_objective="mean",
        max_speed=SpeedCap.parse("0.05 0.025 0.25"),
    )
    study = open_study(config, robot)  # stamped robust and capped, as optimize does
    study.add_trial(stored_trial(robot, (0.05, 0.04, 0.025, 0.25), fragile))
    study.add_trial(stored_trial(robot, (0.05, 0.05, 0.02, 0.2), robust))
    assert [trial.number for trial in candidate_trials(study)] == [0, 1]
    pick = select_best(study, robot)
    assert pick.trial.number == 1
    assert pick.robust is not None and len(pick.robust.perturbed) == VALIDATION_MODELS
    assert pick.robust.perturbation_seed == VALIDATION_SEED
    nominal = evaluate(robot, fragile, protocol="paper", config=config.protocol_config)
    assert nominal.scalarized > pick.result.scalarized, "the nominal rule would pick trial 0"
