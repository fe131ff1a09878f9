"""Robust studies: each trial's objectives are the stated statistic of its perturbed models, the
study resumes, and it never mixes with a nominal one."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import optuna
import pytest
from optuna.trial import TrialState

from _cli import one_line_error
from _robots import held_gait
from qwalk.errors import QwalkError
from qwalk.evaluation import DIRECTIONS, SpeedCap
from qwalk.optimize import MixedStudyError, StudyConfig, open_storage, open_study, optimize
from qwalk.robots import load_robot

WOLFGANG = load_robot("wolfgang")


def _config(url: str, objective: str, trials: int, **extra: object) -> StudyConfig:
    return StudyConfig(
        robot="wolfgang",
        sampler="random",
        storage=url,
        study_name="robust",
        trials=trials,
        robust=2,
        robust_objective=objective,
        enqueue=(held_gait(),),  # a first trial that walks
        **extra,  # type: ignore[arg-type]
    )


@pytest.mark.slow
@pytest.mark.parametrize(("objective", "statistic"), [("worst", np.min), ("quantile", None)])
def test_a_robust_study_scores_the_statistic_and_resumes(
    tmp_path: Path, objective: str, statistic: object
) -> None:
    url = f"journal:///{tmp_path}/robust.log"
    # At the first rungs (the cap) the held gait walks on at least one of the two models.
    extra = {"robust_quantile": 0.5, "max_speed": SpeedCap.parse("0.05 0.025 0.25")}
    optimize(_config(url, objective, trials=1, **extra))
    optimize(_config(url, objective, trials=2, jobs=2, **extra))  # resumes it
    study = optuna.load_study(study_name="robust", storage=open_storage(url))
    assert [trial.state for trial in study.trials] == [TrialState.COMPLETE] * 3
    assert study.user_attrs["robustness"].startswith(f"2 models, {objective}")
    first = study.trials[0].user_attrs
    assert any(max(first[f"robust_{name}_max_speeds"]) > 0.0 for name in DIRECTIONS), (
        "a model walks, so the statistic is not one of zeros alone"
    )
    for trial in study.trials:
        assert trial.user_attrs["perturbation_seed"] == trial.number
        for value, name in zip(trial.values, DIRECTIONS, strict=True):
            speeds = trial.user_attrs[f"robust_{name}_max_speeds"]
            expected = np.median(speeds) if statistic is None else np.min(speeds)
            assert value == pytest.approx(expected, abs=1e-4)  # the attributes are rounded


def test_a_nominal_run_of_a_robust_study_is_refused(tmp_path: Path) -> None:
    url = f"journal:///{tmp_path}/mixed.log"
    open_study(_config(url, "mean", trials=1), WOLFGANG)
    nominal = StudyConfig(robot="wolfgang", sampler="random", storage=url, study_name="robust")
    with pytest.raises(MixedStudyError, match="robustness 2 models, mean"):
        open_study(nominal, WOLFGANG)
    with pytest.raises(MixedStudyError, match="robustness 2 models, mean"):
        open_study(_config(url, "worst", trials=1), WOLFGANG)


def test_bad_robust_settings_are_refused() -> None:
    with pytest.raises(QwalkError, match="unknown robust objective 'median'"):
        StudyConfig(robot="wolfgang", robust=2, robust_objective="median")
    with pytest.raises(QwalkError, match="--robust needs at least 1 perturbed model, got 0"):
        StudyConfig(robot="wolfgang", robust=0)


def test_cli_bad_robust_input_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert "unknown robust objective 'median'" in one_line_error(
        capsys, ["optimize", "--robust", "2", "--robust-objective", "median"]
    )
    assert "at least 1 perturbed model, got 0" in one_line_error(
        capsys, ["optimize", "--robust", "0"]
    )
