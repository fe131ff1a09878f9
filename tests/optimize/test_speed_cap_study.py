"""A capped study: its trials climb under the cap and record it, its stamp refuses another cap on
resume, and a study stamped before caps existed is an uncapped one."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import optuna
import pytest
from optuna.trial import TrialState

from _robots import held_gait
from qwalk.evaluation import DIRECTIONS, SpeedCap
from qwalk.optimize import MixedStudyError, StudyConfig, open_storage, open_study, optimize
from qwalk.optimize.integrity import NO_CAP, StudyStamp, study_speed_cap
from qwalk.robots import load_robot

WOLFGANG = load_robot("wolfgang")
CAP = SpeedCap(vx=0.05, vy=0.025, wz=0.25)
"""One rung per direction of the paper's increments: a trial is five runs."""


def _config(url: str, **changes: object) -> StudyConfig:
    config = StudyConfig(
        robot="wolfgang",
        sampler="random",
        storage=url,
        study_name="capped",
        trials=1,
        max_speed=CAP,
        enqueue=(held_gait(),),  # a first trial that walks
    )
    return replace(config, **changes)  # type: ignore[arg-type]


def _trials(url: str) -> list[optuna.trial.FrozenTrial]:
    return optuna.load_study(study_name="capped", storage=open_storage(url)).trials


@pytest.mark.parametrize(("sampler", "robust"), [("random", None), ("tpe", 2)])
def test_capped_trials_climb_under_the_cap_and_record_it(
    tmp_path: Path, sampler: str, robust: int | None
) -> None:
    url = f"journal:///{tmp_path}/capped.log"
    optimize(_config(url, sampler=sampler, robust=robust))
    optimize(_config(url, sampler=sampler, robust=robust, trials=2, jobs=2))  # resumes it
    trials = _trials(url)
    assert [trial.state for trial in trials] == [TrialState.COMPLETE] * 3
    assert trials[0].user_attrs["forward_max_speed"] > 0.0, "the held gait walks"
    for trial in trials:
        assert trial.user_attrs["speed_cap"] == [0.05, 0.025, 0.25]
        for name in DIRECTIONS:
            assert trial.user_attrs[f"{name}_max_speed"] <= CAP.of(name)
            assert all(run["commanded"] <= CAP.of(name) for run in trial.user_attrs[f"{name}_runs"])
            for speed in trial.user_attrs.get(f"robust_{name}_max_speeds", []):
                assert speed <= CAP.of(name)
    assert trials[0].values[0] <= CAP.vx + CAP.vx + 2 * CAP.vy + 0.2 * CAP.wz


def test_resuming_with_another_cap_or_none_is_refused_unless_allowed(tmp_path: Path) -> None:
    url = f"journal:///{tmp_path}/capped.log"
    study = open_study(_config(url), WOLFGANG)
    assert study.user_attrs["speed_cap"] == "0.05 0.025 0.25"
    assert study_speed_cap(study) == CAP
    faster = SpeedCap(vx=0.3, vy=0.025, wz=0.25)
    with pytest.raises(MixedStudyError, match=r"speed cap 0.05 0.025 0.25 \(this run: 0.3 0.025"):
        open_study(_config(url, max_speed=faster), WOLFGANG)
    with pytest.raises(MixedStudyError, match=r"speed cap 0.05 0.025 0.25 \(this run: none\)"):
        open_study(_config(url, max_speed=None), WOLFGANG)
    mixed = open_study(_config(url, max_speed=faster, allow_mixed=True), WOLFGANG)
    assert mixed.user_attrs["speed_cap"] == "0.05 0.025 0.25", "the study keeps its own cap"
    assert [entry["speed_cap"] for entry in mixed.user_attrs["mixed"]] == ["0.3 0.025 0.25"]


def test_a_study_stamped_before_caps_is_uncapped(tmp_path: Path) -> None:
    url = f"journal:///{tmp_path}/old.log"
    old = optuna.create_study(storage=open_storage(url), study_name="capped", direction="maximize")
    stamp = StudyStamp.of("fast", WOLFGANG)
    for name in ("protocol", "protocol_version", "model_hash", "qwalk_version", "robustness"):
        old.set_user_attr(name, getattr(stamp, name))
    assert study_speed_cap(old) is None
    # Stamped before biases were recorded too: it walked the robot's fixed ones.
    fixed = {"sampler": "tpe", "calibrate_biases": False}
    with pytest.raises(MixedStudyError, match=r"speed cap none \(this run: 0.05"):
        open_study(_config(url, **fixed), WOLFGANG)
    resumed = open_study(_config(url, **fixed, max_speed=None), WOLFGANG)
    assert resumed.user_attrs["speed_cap"] == NO_CAP
