"""``qwalk tune-stabilizer``: a TPE study over the whole stabilizer config by push survival.

Each trial samples every key of :data:`~qwalk.evaluation.tuning.STABILIZER_SPACE` over the
robot's stabilizer defaults and is scored by :func:`~qwalk.evaluation.tuning.score_stabilizer`:
the sum over front, back and side of the largest impulse all push trials survive, on tuning
seeds apart from the benchmark's. Two constraints hold the walk: its mean forward speed at least
:data:`~qwalk.evaluation.tuning.MIN_SPEED_RATIO` of the open loop's and its trunk rocking at most
:data:`~qwalk.evaluation.tuning.MAX_ROCKING_RATIO` of it. They are Optuna constraints
(``Trial.set_constraint``, ``speed`` and ``rocking``, feasible at <= 0; Optuna 5's successor of
the TPE sampler's ``constraints_func``) rather than a penalty on the score: the sampler models
the feasible trials by their score and the infeasible ones by their violation, so a penalty's
arbitrary weight does not bend the push landscape, and a config that breaks a constraint need
not be pushed at all (its pushes are skipped, its value is 0).

The study is resumable: a second run with the same storage and study name continues it. The
first run measures the open loop and the robot's current defaults once (the study's user
attribute ``reference``) and enqueues the current defaults and :data:`HAND_FOUND` as its first
trials. Every trial's figures, constraints and config are its user attributes.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import optuna
from optuna.trial import FrozenTrial, Trial, TrialState

from qwalk.control import StabilizerConfig
from qwalk.errors import QwalkError
from qwalk.evaluation.search import as_robot
from qwalk.evaluation.tuning import (
    STABILIZER_SPACE,
    StabilizerFigures,
    WalkFigures,
    check_tuning,
    constraint_values,
    score_stabilizer,
    space_values,
    walk_ratios,
)
from qwalk.gait import WalkParams
from qwalk.optimize.storage import open_storage
from qwalk.robots import Robot, model_hash

__all__ = [
    "HAND_FOUND",
    "TuningSettings",
    "best_feasible",
    "default_storage",
    "feasible",
    "tune_stabilizer",
]

HAND_FOUND: dict[str, Any] = {
    "pid.roll.p": 0.02,
    "pid.roll.d": 0.01,
    "phase_reset.pressure.min_phase": 0.9,
}
"""Issue 15's setting found by hand on Wolfgang over the class defaults (2.53 / 2.74 / 1.97 N·s
on seeds 100-105, above the open loop), enqueued as the second trial."""
STARTUP_TRIALS = 8
"""Trials the TPE sampler draws at random before it models the others (the two enqueued ones
count): fewer than Optuna's 10, as a trial costs a minute and a study holds a few dozen."""


@dataclass(frozen=True, kw_only=True)
class TuningSettings:
    """What a study's trials are scored with; a resumed study must have the same.

    Attributes:
        push_trials: seeded push trials per direction.
        seed: first tuning seed (pushes ``seed .. seed + push_trials − 1``, the walk ``seed``).
        resolution: bisection resolution of the pushes [N·s].
        sampler_seed: seed of the TPE sampler.
    """

    push_trials: int = 6
    seed: int = 100
    resolution: float = 0.1
    sampler_seed: int = 0

    def __post_init__(self) -> None:
        check_tuning(self.seed, self.push_trials)
        if self.resolution <= 0:
            raise QwalkError(f"need a resolution > 0, got {self.resolution}")


def default_storage(robot: str) -> str:
    """The journal file of a robot's stabilizer study, relative to the working directory."""
    return f"journal:///studies/{robot}/stabilizer.log"


def tune_stabilizer(
    robot: str | Robot = "wolfgang",
    *,
    params: WalkParams | None = None,
    trials: int = 30,
    storage: str | None = None,
    study_name: str | None = None,
    settings: TuningSettings | None = None,
    on_progress: Callable[[str], None] | None = None,
) -> optuna.Study:
    """Run ``trials`` more trials of the robot's stabilizer study (module docstring).

    Args:
        robot: the robot (Wolfgang by default).
        params: walk parameters (default: the robot's).
        trials: trials to add to the study.
        storage: Optuna storage URL (default: :func:`default_storage`; its folder is made).
        study_name: study name (default ``<robot>-stabilizer``).
        settings: scoring settings (default :class:`TuningSettings`).
        on_progress: called with a line of text after the reference and after each trial.

    Raises:
        QwalkError: ``trials`` below 1, bad settings, a bad storage URL, or a study that exists
            with other settings, parameters or model.
    """
    if trials < 1:
        raise QwalkError(f"need trials >= 1, got {trials}")
    robot = as_robot(robot)
    params = robot.default_params if params is None else params
    settings = settings or TuningSettings()
    if storage is None:
        storage = default_storage(robot.name)
        Path(storage.removeprefix("journal:///")).parent.mkdir(parents=True, exist_ok=True)
    study = _open(storage, study_name or f"{robot.name}-stabilizer", settings)
    base = StabilizerConfig.for_robot(robot)
    open_walk = _reference(study, robot, params, base, settings, on_progress)
    if not study.trials:
        for config in (base, base.replace(HAND_FOUND)):
            study.enqueue_trial(space_values(config))
    objective = functools.partial(
        _objective, robot=robot, params=params, base=base, open_walk=open_walk, settings=settings
    )
    callbacks = [] if on_progress is None else [_progress(on_progress)]
    study.optimize(objective, n_trials=trials, callbacks=callbacks)
    return study


def _open(storage: str, name: str, settings: TuningSettings) -> optuna.Study:
    with warnings.catch_warnings():
        # The multivariate TPE is experimental in Optuna; it is what we want.
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        sampler = optuna.samplers.TPESampler(
            seed=settings.sampler_seed, multivariate=True, n_startup_trials=STARTUP_TRIALS
        )
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna.create_study(
        storage=open_storage(storage),
        study_name=name,
        direction="maximize",
        sampler=sampler,
        load_if_exists=True,
    )


def _reference(
    study: optuna.Study,
    robot: Robot,
    params: WalkParams,
    base: StabilizerConfig,
    settings: TuningSettings,
    on_progress: Callable[[str], None] | None,
) -> WalkFigures:
    """The open loop's walk figures: measured with the current defaults' (``base``) on the
    first run and stored as the study's ``reference``; checked against the study on a resume."""
    stamp = {
        "robot": robot.name,
        "model_hash": model_hash(robot),
        "params": params.to_dict(),
        "settings": asdict(settings),
    }
    reference = study.user_attrs.get("reference")
    if reference is not None:
        old = {key: reference[key] for key in stamp}
        if old != stamp:
            changed = sorted(key for key in stamp if old[key] != stamp[key])
            raise QwalkError(
                f"study {study.study_name!r} was scored with other {', '.join(changed)}: "
                "choose another --study name"
            )
        return WalkFigures(**reference["open_loop"]["walk"])
    score = functools.partial(
        score_stabilizer,
        robot,
        params=params,
        push_trials=settings.push_trials,
        seed=settings.seed,
        resolution=settings.resolution,
    )
    open_loop = score(None)
    walk_ratios(open_loop.walk, open_loop.walk)  # refuses an open loop that is no reference
    defaults = score(base)
    study.set_user_attr(
        "reference", {**stamp, "open_loop": open_loop.to_dict(), "defaults": defaults.to_dict()}
    )
    if on_progress is not None:
        on_progress(f"open loop: {_figures(open_loop)}; current defaults: {_figures(defaults)}")
    return open_loop.walk


def _objective(
    trial: Trial,
    *,
    robot: Robot,
    params: WalkParams,
    base: StabilizerConfig,
    open_walk: WalkFigures,
    settings: TuningSettings,
) -> float:
    config = base.replace(_suggest(trial))
    figures = score_stabilizer(
        robot,
        config,
        params=params,
        open_loop=open_walk,
        push_trials=settings.push_trials,
        seed=settings.seed,
        resolution=settings.resolution,
    )
    trial.set_user_attr("figures", figures.to_dict())
    speed, rocking = constraint_values(figures.walk, open_walk)
    trial.set_constraint("speed", speed)
    trial.set_constraint("rocking", rocking)
    speed_ratio, rocking_ratio = walk_ratios(figures.walk, open_walk)
    trial.set_user_attr("speed_ratio", speed_ratio)
    trial.set_user_attr("rocking_ratio", rocking_ratio)
    trial.set_user_attr("config", config.to_dict())
    return figures.score


def _suggest(trial: Trial) -> dict[str, Any]:
    """A value of every key of the search space; all are drawn, switched on or not, so that
    the multivariate TPE sees one fixed space."""
    values: dict[str, Any] = {}
    for param in STABILIZER_SPACE:
        if param.switch:
            values[param.key] = trial.suggest_categorical(param.key, (True, False))
        else:
            values[param.key] = trial.suggest_float(param.key, param.low, param.high, log=param.log)
    return values


def feasible(trial: FrozenTrial) -> bool:
    """Whether a trial is complete and meets both constraints."""
    constraints = trial.constraints.values()
    return trial.state is TrialState.COMPLETE and bool(constraints) and max(constraints) <= 0


def best_feasible(study: optuna.Study) -> FrozenTrial | None:
    """The feasible trial of the highest score (None: none is feasible yet)."""
    return max(filter(feasible, study.trials), key=lambda t: t.value, default=None)


def _progress(log: Callable[[str], None]) -> Callable[[optuna.Study, FrozenTrial], None]:
    def report(study: optuna.Study, trial: FrozenTrial) -> None:
        if trial.state is not TrialState.COMPLETE:
            return
        best = best_feasible(study)
        figures = trial.user_attrs["figures"]
        log(
            f"trial {trial.number}: {_impulses(figures['impulse'])}, speed "
            f"{trial.user_attrs['speed_ratio']:.0%} and rocking "
            f"{trial.user_attrs['rocking_ratio']:.2f}x of the open loop"
            f"{'' if feasible(trial) else ' (infeasible)'}; best feasible "
            + ("none" if best is None else f"trial {best.number}, {best.value:.2f} N·s")
        )

    return report


def _figures(figures: StabilizerFigures) -> str:
    walk = figures.walk
    return (
        f"{_impulses(figures.to_dict()['impulse'])}, {walk.speed:.3f} m/s, "
        f"rocking {walk.rocking:.2f} rad/s"
    )


def _impulses(impulse: dict[str, float]) -> str:
    if not impulse:
        return "pushes skipped"
    return "/".join(f"{value:.2f}" for value in impulse.values()) + " N·s front/back/side"
