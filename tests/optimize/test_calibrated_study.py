"""Biases that fit each trial: a calibrated study's trials walk the biases their own walk in place
asks for and record how they got them; its stamp refuses a resume with fixed biases."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import optuna
import pytest

from qwalk.optimize import MixedStudyError, StudyConfig, open_storage, open_study, optimize
from qwalk.optimize.integrity import FIXED_BIASES, StudyStamp
from qwalk.optimize.study import trial_params
from qwalk.robots import load_robot

WOLFGANG = load_robot("wolfgang")
BIASES = ("x_bias", "y_bias", "yaw_bias")


def _config(url: str, *, calibrate: bool) -> StudyConfig:
    return StudyConfig(
        robot="wolfgang",
        sampler="random",
        storage=url,
        study_name="biases",
        trials=1,
        calibrate_biases=calibrate,
        enqueue=(WOLFGANG.default_params,),
    )


def test_a_calibrated_trial_walks_and_records_its_own_biases(tmp_path: Path) -> None:
    url = f"journal:///{tmp_path}/biases.log"
    optimize(_config(url, calibrate=True))
    (trial,) = optuna.load_study(study_name="biases", storage=open_storage(url)).trials
    rounds = trial.user_attrs["calibration"]["rounds"]
    assert len(rounds) == 2 and not any(r["fell"] for r in rounds)
    assert rounds[0]["biases"] == [getattr(WOLFGANG.default_params, name) for name in BIASES]
    params = trial_params(trial, WOLFGANG)
    fitted = trial.user_attrs["calibration"]["biases"]
    assert trial.user_attrs["calibration"]["wall_seconds"] > 0.0
    assert [getattr(params, name) for name in BIASES] == [fitted[name] for name in BIASES]
    assert params.x_bias != WOLFGANG.default_params.x_bias, "the walk in place moved it"
    # The default gait drifts 0.022 m/s back in place at its own x_bias; the second round, one
    # correction later, drifts less.
    assert abs(rounds[1]["drift"][0]) < abs(rounds[0]["drift"][0])

    with pytest.raises(MixedStudyError, match=r"biases calibrated 2 x 6 s \(this run: fixed\)"):
        open_study(_config(url, calibrate=False), WOLFGANG)


def test_a_fixed_bias_trial_walks_the_robots_biases_and_older_studies_were_fixed(
    tmp_path: Path,
) -> None:
    url = f"journal:///{tmp_path}/biases.log"
    optimize(_config(url, calibrate=False))
    (trial,) = optuna.load_study(study_name="biases", storage=open_storage(url)).trials
    assert "calibration" not in trial.user_attrs
    params = trial_params(trial, WOLFGANG)
    assert all(getattr(params, n) == getattr(WOLFGANG.default_params, n) for n in BIASES)

    stamped_before = asdict(StudyStamp.of("fast", WOLFGANG))
    del stamped_before["biases"]
    assert StudyStamp.of("fast", WOLFGANG, biases=FIXED_BIASES).differences(stamped_before) == []
    calibrated = StudyStamp.of("fast", WOLFGANG, biases="calibrated 2 x 6 s")
    assert calibrated.differences(stamped_before) == ["biases fixed (this run: calibrated 2 x 6 s)"]
