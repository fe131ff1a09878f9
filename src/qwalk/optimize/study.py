"""Optuna studies over the walk parameters of one robot (paper section 4).

A study maximizes the four objectives of the trial protocol (forward, backward, sideward and turn
speed), or their scalarization f = f_f + f_b + 2 f_s + 0.2 f_t for single-objective samplers.
Workers are processes that share one study through its storage: SQLite or a journal file on one
machine, PostgreSQL across machines.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import socket
import time
import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import optuna
from optuna.samplers import BaseSampler
from optuna.study import Study, StudyDirection
from optuna.trial import FrozenTrial, TrialState

from qwalk.errors import QwalkError
from qwalk.evaluation import (
    DIRECTIONS,
    PROTOCOLS,
    ROBUST_OBJECTIVES,
    EvaluationResult,
    Plausibility,
    ProtocolConfig,
    RobustResult,
    SpeedCap,
    evaluate,
    evaluate_robust,
    scalarize,
)
from qwalk.evaluation.calibrate import TRIAL_ROUNDS, TRIAL_SECONDS, calibrate_biases
from qwalk.evaluation.robust import DEFAULT_QUANTILE
from qwalk.gait import WalkParams
from qwalk.optimize.integrity import (
    FIXED_BIASES,
    NOMINAL,
    SKATING_LIMITS,
    StudyStamp,
    check_stamp,
)
from qwalk.optimize.storage import GRACE_PERIOD, HEARTBEAT_INTERVAL, open_storage
from qwalk.robots import Robot

N_OBJECTIVES = len(DIRECTIONS)
MOTPE_STARTUP_TRIALS = 11 * N_OBJECTIVES - 1
"""The reference's n_startup_trials for multi-objective TPE: 11 per objective, minus one."""

MULTI_OBJECTIVE_SAMPLERS = ("motpe", "mmotpe", "nsga2", "random", "recipe")
SINGLE_OBJECTIVE_SAMPLERS = ("tpe", "mtpe", "cmaes")
SAMPLERS = MULTI_OBJECTIVE_SAMPLERS + SINGLE_OBJECTIVE_SAMPLERS

RECIPE_MULTIVARIATE_TRIALS = 1000
RECIPE_INDEPENDENT_TRIALS = 500

WORKER_ATTR = "worker"
"""User attribute holding "host:pid" of the process that runs a trial."""
SPEED_CAP_ATTR = "speed_cap"
"""User attribute of a capped trial: its cap [vx, vy, wz] (absent: uncapped)."""


@dataclass(frozen=True, kw_only=True)
class StudyConfig:
    """Everything that defines a study run; workers rebuild their study from it."""

    robot: str
    robot_config: str = ""
    """Override YAML of an imported robot (``load_robot(robot, config=...)``); empty: none."""
    sampler: str = "recipe"
    storage: str = ""
    """Optuna storage URL; empty means sqlite:///studies/<robot>.db."""
    study_name: str = ""
    """Empty means "<robot>-<sampler>"."""
    trials: int = 30
    """Trials to add in this invocation (a second invocation adds more)."""
    jobs: int = 1
    seed: int = 0
    protocol: str = "fast"
    recipe_multivariate: int = RECIPE_MULTIVARIATE_TRIALS
    recipe_independent: int = RECIPE_INDEPENDENT_TRIALS
    heartbeat_interval: float = HEARTBEAT_INTERVAL
    grace_period: float = GRACE_PERIOD
    enqueue: tuple[WalkParams, ...] = ()
    """Known parameter sets to try first (the reference's --suggest), e.g. a hand-tuned walk."""
    allow_mixed: bool = False
    """Resume a study made with another protocol, protocol version or robot model (recorded)."""
    robust: int | None = None
    """Score each trial on this many perturbed models of the robot (None: the nominal model)."""
    robust_objective: str = "mean"
    """What of the perturbed models' speeds a robust study maximizes (:data:`ROBUST_OBJECTIVES`)."""
    robust_quantile: float = DEFAULT_QUANTILE
    """The quantile of the ``quantile`` objective [-]."""
    max_speed: SpeedCap | None = None
    """Cap of the protocol's ladders (``--max-speed``): the most robust gait at the speeds a team
    will use rather than the fastest (None: uncapped)."""
    skating_scale: float = 1.0
    """The trials' skating limits (stance slip in single and double support, slide per stance)
    as this share of the protocol's (``--skating-scale``). The committed walks sit just under
    the slide limit, and on a held-out perturbed model nearly every direction they lose is a
    skating verdict, not a fall; a study under a share below 1 looks for walks with headroom.
    Exports and baselines are still judged by the protocol's own limits."""
    calibrate_biases: bool = True
    """Fit each trial's ``x_bias``, ``y_bias`` and ``yaw_bias`` by stepping in place before it is
    scored (:func:`~qwalk.evaluation.calibrate.calibrate_biases`, ``TRIAL_ROUNDS`` rounds of
    ``TRIAL_SECONDS``), as a team calibrates its robot; False (``--fixed-biases``) walks the
    robot's own. With fixed biases a gait that drifts back in place scores 0 forward however
    well it walks: two Wolfgang recipes under protocol 4, seeded alike, found 72 walking trials
    in 191 calibrated and none in 400 with fixed biases."""

    def __post_init__(self) -> None:
        if self.sampler not in SAMPLERS:
            raise QwalkError(
                f"unknown sampler {self.sampler!r}; choose one of {', '.join(SAMPLERS)}"
            )
        if self.protocol not in PROTOCOLS:
            raise QwalkError(
                f"unknown protocol {self.protocol!r}; choose one of {', '.join(PROTOCOLS)}"
            )
        if self.trials < 1:
            raise QwalkError(f"--trials must be at least 1, got {self.trials}")
        if self.jobs < 1:
            raise QwalkError(f"--jobs must be at least 1, got {self.jobs}")
        if self.robust is not None and self.robust < 1:
            raise QwalkError(f"--robust needs at least 1 perturbed model, got {self.robust}")
        if self.robust_objective not in ROBUST_OBJECTIVES:
            raise QwalkError(
                f"unknown robust objective {self.robust_objective!r}; "
                f"choose one of {', '.join(ROBUST_OBJECTIVES)}"
            )
        if not 0.0 <= self.robust_quantile <= 1.0:
            raise QwalkError(f"--robust-quantile must lie in [0, 1], got {self.robust_quantile}")
        if not 0.0 < self.skating_scale <= 1.0:
            raise QwalkError(f"--skating-scale must lie in (0, 1], got {self.skating_scale}")

    @property
    def storage_url(self) -> str:
        return self.storage or f"sqlite:///studies/{Path(self.robot).stem}.db"

    @property
    def name(self) -> str:
        return self.study_name or f"{Path(self.robot).stem}-{self.sampler}"

    @property
    def multi_objective(self) -> bool:
        return self.sampler in MULTI_OBJECTIVE_SAMPLERS

    @property
    def protocol_config(self) -> ProtocolConfig:
        """The protocol's numbers for this study's trials: the paper's, under its cap, with
        the skating limits scaled by ``skating_scale``."""
        return ProtocolConfig(speed_cap=self.max_speed).with_skating_scale(self.skating_scale)


def make_sampler(config: StudyConfig, *, worker: int = 0) -> BaseSampler:
    """The sampler a worker uses; each worker gets its own seed so parallel runs differ."""
    seed = config.seed + worker
    samplers: dict[str, Callable[[], BaseSampler]] = {
        "motpe": lambda: _tpe(seed, multivariate=False, startup=MOTPE_STARTUP_TRIALS),
        "mmotpe": lambda: _tpe(seed, multivariate=True, startup=MOTPE_STARTUP_TRIALS),
        "tpe": lambda: _tpe(seed, multivariate=False, startup=10),
        "mtpe": lambda: _tpe(seed, multivariate=True, startup=10),
        "cmaes": lambda: optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False),
        "nsga2": lambda: optuna.samplers.NSGAIISampler(seed=seed),
        "random": lambda: optuna.samplers.RandomSampler(seed=seed),
        "recipe": lambda: RecipeSampler(
            multivariate_trials=config.recipe_multivariate,
            multivariate=_tpe(seed, multivariate=True, startup=MOTPE_STARTUP_TRIALS),
            independent=_tpe(seed, multivariate=False, startup=MOTPE_STARTUP_TRIALS),
        ),
    }
    return samplers[config.sampler]()


def _tpe(seed: int, *, multivariate: bool, startup: int) -> optuna.samplers.TPESampler:
    # constant_liar penalises RUNNING trials so that parallel workers do not propose duplicates.
    return optuna.samplers.TPESampler(
        seed=seed, multivariate=multivariate, n_startup_trials=startup, constant_liar=True
    )


class RecipeSampler(BaseSampler):
    """The paper's combination on one study: multivariate MOTPE first, then independent MOTPE.

    The switch happens when the study holds ``multivariate_trials`` finished trials, so it works
    the same for any number of workers and across resumed runs.
    """

    def __init__(
        self, *, multivariate_trials: int, multivariate: BaseSampler, independent: BaseSampler
    ) -> None:
        self._limit = multivariate_trials
        self._multivariate = multivariate
        self._independent = independent

    def _active(self, study: Study) -> BaseSampler:
        done = study._storage.get_n_trials(
            study._study_id, state=(TrialState.COMPLETE, TrialState.FAIL, TrialState.PRUNED)
        )
        return self._multivariate if done < self._limit else self._independent

    def infer_relative_search_space(self, study, trial):  # type: ignore[no-untyped-def]
        return self._active(study).infer_relative_search_space(study, trial)

    def sample_relative(self, study, trial, search_space):  # type: ignore[no-untyped-def]
        return self._active(study).sample_relative(study, trial, search_space)

    def sample_independent(self, study, trial, param_name, param_distribution):  # type: ignore[no-untyped-def]
        return self._active(study).sample_independent(study, trial, param_name, param_distribution)

    def before_trial(self, study: Study, trial: FrozenTrial) -> None:
        self._active(study).before_trial(study, trial)

    def after_trial(self, study, trial, state, values):  # type: ignore[no-untyped-def]
        self._active(study).after_trial(study, trial, state, values)


def create_study(config: StudyConfig, *, worker: int = 0) -> Study:
    """Create or load the study of a config (``load_if_exists``: a second run resumes it)."""
    storage = open_storage(
        config.storage_url,
        heartbeat_interval=config.heartbeat_interval,
        grace_period=config.grace_period,
    )
    directions = ["maximize"] * (N_OBJECTIVES if config.multi_objective else 1)
    study = optuna.create_study(
        storage=storage,
        study_name=config.name,
        directions=directions,
        sampler=make_sampler(config, worker=worker),
        load_if_exists=True,
    )
    expected = [StudyDirection.MAXIMIZE] * len(directions)
    if study.directions != expected:
        raise QwalkError(
            f"study {config.name!r} exists with {len(study.directions)} objective(s); "
            f"sampler {config.sampler!r} needs {len(directions)}: choose another --study name"
        )
    if worker == 0:
        study.set_user_attr("robot", config.robot)
        study.set_user_attr("sampler", config.sampler)
        study.set_user_attr("seed", config.seed)
        if config.multi_objective:
            study.set_metric_names(list(DIRECTIONS))
    return study


def open_study(config: StudyConfig, robot: Robot) -> Study:
    """The study of a config, checked against (or stamped with) its protocol and robot model."""
    study = create_study(config)
    stamp = StudyStamp.of(
        config.protocol,
        robot,
        robustness(config, robot),
        config.max_speed,
        biases_of(config),
        skating_of(config),
    )
    check_stamp(study, stamp, allow_mixed=config.allow_mixed)
    return study


def robustness(config: StudyConfig, robot: Robot) -> str:
    """How the study's trials are scored on perturbed models (its stamp's ``robustness``): the
    model count, the objective and a hash of the robot's perturbation ranges."""
    if config.robust is None:
        return NOMINAL
    ranges = json.dumps(asdict(robot.perturbation), sort_keys=True)
    digest = hashlib.sha256(ranges.encode()).hexdigest()[:12]
    objective = config.robust_objective
    if objective == "quantile":
        objective = f"quantile {config.robust_quantile:g}"
    return f"{config.robust} models, {objective}, ranges {digest}"


def skating_of(config: StudyConfig) -> str:
    """The skating limits of the study's trials (its stamp's ``skating``)."""
    return SKATING_LIMITS if config.skating_scale == 1.0 else f"{config.skating_scale:g} x limits"


def biases_of(config: StudyConfig) -> str:
    """How the study's trials get their biases (its stamp's ``biases``)."""
    if not config.calibrate_biases:
        return FIXED_BIASES
    return f"calibrated {TRIAL_ROUNDS} x {TRIAL_SECONDS:g} s"


def suggest_params(trial: optuna.Trial, robot: Robot) -> WalkParams:
    """Sample the robot's search space; every other parameter keeps the robot's default."""
    suggested = {
        name: trial.suggest_float(name, low, high)
        for name, (low, high) in robot.search_space.items()
    }
    return robot.default_params.replace(**suggested)


def make_objective(robot: Robot, config: StudyConfig) -> Callable[[optuna.Trial], object]:
    def objective(trial: optuna.Trial) -> object:
        trial.set_user_attr(WORKER_ATTR, f"{socket.gethostname()}:{os.getpid()}")
        params = suggest_params(trial, robot)
        if config.calibrate_biases:
            params = _calibrated(trial, robot, params, config.seed)
        if config.max_speed is not None:
            cap = config.max_speed
            trial.set_user_attr(SPEED_CAP_ATTR, [cap.vx, cap.vy, cap.wz])
        if config.robust is not None:
            return _robust_objectives(trial, robot, params, config)
        result = evaluate(
            robot,
            params,
            protocol=config.protocol,
            config=config.protocol_config,
            seed=config.seed,
        )
        _store_details(trial, params, result)
        return result.objectives if config.multi_objective else result.scalarized

    return objective


def _calibrated(trial: optuna.Trial, robot: Robot, params: WalkParams, seed: int) -> WalkParams:
    """``params`` with the biases its own walk in place asks for; the rounds are recorded, and
    the wall time they took (``qwalk bench --section recipe`` splits a trial's time with it)."""
    start = time.perf_counter()
    calibration = calibrate_biases(
        robot, params, rounds=TRIAL_ROUNDS, seconds=TRIAL_SECONDS, seed=seed
    )
    wall = round(time.perf_counter() - start, 4)
    trial.set_user_attr("calibration", {**calibration.to_dict(), "wall_seconds": wall})
    return calibration.params


def _robust_objectives(
    trial: optuna.Trial, robot: Robot, params: WalkParams, config: StudyConfig
) -> object:
    """A robust trial: the objectives over ``config.robust`` perturbed models drawn from the
    trial's own seed (its number, recorded), with the nominal model's details as in a nominal
    study and each model's speeds beside them."""
    result = evaluate_robust(
        robot,
        params,
        config.robust,  # type: ignore[arg-type]
        perturbation_seed=trial.number,
        protocol=config.protocol,
        config=config.protocol_config,
        seed=config.seed,
    )
    _store_details(trial, params, result.nominal)
    _store_robust(trial, result)
    objective, quantile = config.robust_objective, config.robust_quantile
    if config.multi_objective:
        return result.objectives(objective, quantile)
    return result.scalarized_objective(objective, quantile)


def _store_robust(trial: optuna.Trial, result: RobustResult) -> None:
    """The perturbed models' figures as user attributes; ``sim_seconds`` and ``wall_seconds``
    become those of all models."""
    trial.set_user_attr("perturbation_seed", result.perturbation_seed)
    trial.set_user_attr("sim_seconds", result.sim_seconds)
    trial.set_user_attr("wall_seconds", result.wall_seconds)
    trial.set_user_attr("nominal_scalarized", result.nominal.scalarized)
    trial.set_user_attr("robust_scalarized", [round(r.scalarized, 4) for r in result.perturbed])
    for name in DIRECTIONS:
        speeds = [round(r.max_speeds[name], 4) for r in result.perturbed]
        trial.set_user_attr(f"robust_{name}_max_speeds", speeds)


def _store_details(trial: optuna.Trial, params: WalkParams, result: EvaluationResult) -> None:
    """Per-direction details as user attributes, which optuna-dashboard shows."""
    trial.set_user_attr("scalarized", result.scalarized)
    trial.set_user_attr("standing", result.standing)
    trial.set_user_attr("reason", result.reason)
    trial.set_user_attr("sim_seconds", result.sim_seconds)
    trial.set_user_attr("wall_seconds", result.wall_seconds)
    trial.set_user_attr("walk_params", params.to_dict())
    for name in DIRECTIONS:
        runs = [run for run in result.runs if run.direction == name]
        trial.set_user_attr(f"{name}_max_speed", result.max_speeds[name])
        trial.set_user_attr(
            f"{name}_runs",
            [
                {
                    "commanded": round(run.commanded, 4),
                    "achieved": round(run.achieved, 4),
                    "fell": run.fell,
                    "sideways_drift": round(run.sideways_drift, 4),
                    "yaw_drift": round(run.yaw_drift, 4),
                    "reason": run.reason,
                    "seconds": round(run.seconds, 3),
                    "plausibility": _rounded(run.plausibility),
                }
                for run in runs
            ],
        )
    for name in ("standing", *DIRECTIONS):
        best = result.best_run(name)
        trial.set_user_attr(f"{name}_plausibility", _rounded(best and best.plausibility))


def _rounded(figures: Plausibility | None) -> dict[str, float] | None:
    """Plausibility figures for a user attribute, 4 significant digits (None stays None)."""
    if figures is None:
        return None
    return {
        name: value if isinstance(value, int) else float(f"{value:.4g}")
        for name, value in figures.to_dict().items()
    }


@dataclass(frozen=True, kw_only=True)
class Progress:
    """A snapshot of a study for the progress bar."""

    finished: int
    complete: int
    failed: int
    running: int
    best_scalarized: float
    pareto_size: int


def snapshot(study: Study) -> Progress:
    trials = study.get_trials(deepcopy=False)
    complete = [t for t in trials if t.state == TrialState.COMPLETE]
    failed = sum(t.state == TrialState.FAIL for t in trials)
    best = max((trial_scalarized(t) for t in complete), default=0.0)
    pareto = (
        len(study.best_trials) if complete and len(study.directions) > 1 else int(bool(complete))
    )
    return Progress(
        finished=len(complete) + failed,
        complete=len(complete),
        failed=failed,
        running=sum(t.state == TrialState.RUNNING for t in trials),
        best_scalarized=best,
        pareto_size=pareto,
    )


def trial_scalarized(trial: FrozenTrial) -> float:
    if len(trial.values or ()) == N_OBJECTIVES:
        return scalarize(dict(zip(DIRECTIONS, trial.values, strict=True)))
    return float(trial.values[0]) if trial.values else 0.0


def wall_seconds(trials: list[FrozenTrial]) -> float:
    """First trial start to last trial end [s]; 0 while no trial has ended."""
    starts = [t.datetime_start for t in trials if t.datetime_start]
    ends = [t.datetime_complete for t in trials if t.datetime_complete]
    return (max(ends) - min(starts)).total_seconds() if ends else 0.0


def trial_params(trial: FrozenTrial, robot: Robot | None) -> WalkParams:
    """The full parameter set of a trial: stored with it, or rebuilt from the robot's defaults."""
    if "walk_params" in trial.user_attrs:
        return WalkParams.from_dict(trial.user_attrs["walk_params"])
    if robot is None:
        raise QwalkError(f"trial {trial.number} stores no full parameter set; pass --robot")
    return robot.default_params.replace(**trial.params)


def load_existing_study(name: str, storage_url: str) -> Study:
    storage = open_storage(storage_url)
    names = [summary.study_name for summary in optuna.get_all_study_summaries(storage)]
    if name not in names:
        choices = ", ".join(names) or "none"
        raise QwalkError(f"no study {name!r} in {storage_url}; studies there: {choices}")
    return optuna.load_study(study_name=name, storage=storage)


logging.getLogger("optuna").propagate = False
# Per-trial INFO lines would drown the progress bar; the trials' details are in the storage.
optuna.logging.set_verbosity(optuna.logging.WARNING)
# Heartbeats and metric names are stable in use; Optuna still labels them experimental.
warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
