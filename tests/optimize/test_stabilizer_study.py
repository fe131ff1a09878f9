"""``qwalk tune-stabilizer``: the TPE study runs, resumes, writes a config that loads, and picks
only a feasible trial (real MuJoCo, real Optuna journal storage; few, coarse pushes)."""

from __future__ import annotations

from pathlib import Path

import optuna
import pytest
from optuna.distributions import FloatDistribution
from optuna.storages import JournalStorage
from optuna.storages.journal import JournalFileBackend

from _cli import one_line_error
from qwalk.cli.main import main
from qwalk.control import StabilizerConfig
from qwalk.errors import QwalkError
from qwalk.evaluation.tuning import STABILIZER_SPACE, WalkFigures, space_values, walk_ratios
from qwalk.optimize.stabilizer import TuningSettings, best_feasible, feasible, tune_stabilizer
from qwalk.robots import load_robot

COARSE = TuningSettings(push_trials=1, resolution=0.5)
NEARLY_OPEN_LOOP = StabilizerConfig().replace(
    {
        "pid.pitch.p": 0.003,
        "pid.pitch.d": 0.001,
        "pid.roll.p": 0.003,
        "pid.roll.d": 0.001,
        "phase_reset.pressure.active": False,
        "footstep.active": False,
        "feedforward.active": False,
    }
)
"""A config that changes the walk next to nothing: it meets both constraints."""


def _study(log: Path, name: str) -> optuna.Study:
    storage = JournalStorage(JournalFileBackend(str(log)))
    return optuna.load_study(study_name=name, storage=storage)


def test_the_search_enqueues_the_defaults_and_resumes(tmp_path: Path) -> None:
    url = f"journal:///{tmp_path}/stabilizer.log"
    wolfgang = load_robot("wolfgang")
    study = tune_stabilizer(wolfgang, trials=2, storage=url, settings=COARSE)
    assert len(study.trials) == 2
    defaults = space_values(StabilizerConfig.for_robot(wolfgang))
    assert study.trials[0].params == defaults
    assert study.trials[1].params["phase_reset.pressure.min_phase"] == 0.9
    reference = study.user_attrs["reference"]
    assert set(reference["open_loop"]["impulse"]) == {"front", "back", "side"}
    for trial in study.trials:
        assert set(trial.constraints) == {"speed", "rocking"}
        # An infeasible config is not pushed: its score would mean nothing to the sampler.
        assert bool(trial.user_attrs["figures"]["impulse"]) == feasible(trial)

    again = tune_stabilizer(wolfgang, trials=1, storage=url, settings=COARSE)
    assert len(again.trials) == 3, "the second run adds to the same study"
    assert again.user_attrs["reference"] == reference, "measured once"
    with pytest.raises(Exception, match="scored with other settings"):
        tune_stabilizer(wolfgang, trials=1, storage=url, settings=TuningSettings(push_trials=2))


def test_the_cli_writes_the_best_feasible_config(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    log = tmp_path / "stabilizer.log"
    storage = JournalStorage(JournalFileBackend(str(log)))
    study = optuna.create_study(storage=storage, study_name="s", direction="maximize")
    study.enqueue_trial(space_values(StabilizerConfig()))
    study.enqueue_trial(space_values(NEARLY_OPEN_LOOP))
    out = tmp_path / "tuned.yaml"
    argv = ["tune-stabilizer", "--trials", "2", "--push-trials", "1", "--resolution", "0.5"]
    argv += ["--storage", f"journal:///{log}", "--study", "s", "--out", str(out)]
    assert main(argv) == 0
    assert "best feasible: trial 1 of 2" in capsys.readouterr().out
    best = best_feasible(_study(log, "s"))
    assert best is not None and best.number == 1 and best.value > 0
    # The trial's keys over the robot's own defaults (those outside the space stay).
    robot_defaults = StabilizerConfig.for_robot(load_robot("wolfgang"))
    expected = robot_defaults.replace(space_values(NEARLY_OPEN_LOOP))
    assert StabilizerConfig.from_yaml(out) == expected


def test_an_infeasible_trial_is_not_picked_whatever_its_score() -> None:
    study = optuna.create_study(direction="maximize")
    space = {"pid.roll.p": FloatDistribution(0.003, 0.3, log=True)}
    for value, speed in ((5.0, 0.2), (2.0, -0.1), (3.0, 0.0)):
        study.add_trial(
            optuna.trial.create_trial(
                params={"pid.roll.p": 0.1},
                distributions=space,
                value=value,
                system_attrs={"constraints:speed": speed, "constraints:rocking": -0.1},
            )
        )
    best = best_feasible(study)
    assert best is not None and best.value == 3.0


def test_the_space_covers_the_defaults() -> None:
    for key, value in space_values(StabilizerConfig()).items():
        param = next(p for p in STABILIZER_SPACE if p.key == key)
        assert isinstance(value, bool) if param.switch else param.low <= value <= param.high, key


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--push-seed", "5"], "tuning seeds must start at 20 or above"),
        (["--push-trials", "0"], "need push trials >= 1, got 0"),
        (["--trials", "0"], "need trials >= 1, got 0"),
        (["--storage", "bogus://x"], "bad storage URL 'bogus://x'"),
        (["--out", "/no/such/folder/tuned.yaml"], "its directory does not exist"),
    ],
)
def test_bad_input_is_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, flags: list[str], message: str
) -> None:
    storage = ["--storage", f"journal:///{tmp_path}/s.log"]
    assert message in one_line_error(capsys, ["tune-stabilizer", *storage, *flags])


def test_an_open_loop_that_falls_is_no_reference() -> None:
    walk = WalkFigures(speed=0.2, rocking=0.8, fell=False)
    assert walk_ratios(walk, WalkFigures(speed=0.1, rocking=0.4, fell=False)) == (2.0, 2.0)
    with pytest.raises(QwalkError, match=r"the open-loop walk is no reference \(.*, fell\)"):
        walk_ratios(walk, WalkFigures(speed=0.0, rocking=0.0, fell=True))
