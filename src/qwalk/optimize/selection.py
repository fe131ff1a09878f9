"""The one rule that picks "the best trial" of a study for a user (``export``, ``baseline``).

The best scalarization rewards a lopsided gait: a walk that cannot go forward at all but is fast
backwards and sideways can top it (on Wolfgang a study's best were such). A walk for a robot on a
field must walk in all four directions, and a study scored with the fast ladder is re-scored
with the paper's. So: the :data:`CANDIDATES` best Pareto trials by scalarization among those
that walk every way (all of them if none does), re-evaluated under the paper's ladder, and of
those the best that still walks every way (by the paper's scalarization). A capped study's
candidates are re-evaluated under its cap.

A robust study's candidates are ranked by robustness, not by the nominal model: each is
re-evaluated under the paper's ladder on :data:`VALIDATION_MODELS` perturbed models of set
:data:`VALIDATION_SEED` (apart from the sets its trials drew, 0 to N - 1, and from the transfer
benchmark's held-out sets, 10^9 and up, so that the pick is not tuned on what judges it), and the
best by the study's own robust statistic of the scalarized speeds wins, among those that walk
every way on the nominal model (ties: the models' mean).
"""

from __future__ import annotations

from dataclasses import dataclass

from optuna.study import Study
from optuna.trial import FrozenTrial, TrialState

from qwalk.errors import QwalkError
from qwalk.evaluation import DIRECTIONS, EvaluationResult, ProtocolConfig, evaluate
from qwalk.evaluation.robust import RobustResult, evaluate_robust
from qwalk.gait import WalkParams
from qwalk.optimize.integrity import RobustScoring, study_robustness, study_speed_cap
from qwalk.optimize.study import N_OBJECTIVES, trial_params, trial_scalarized
from qwalk.robots import Robot

__all__ = [
    "CANDIDATES",
    "VALIDATION_MODELS",
    "VALIDATION_SEED",
    "Selection",
    "candidate_trials",
    "chosen_trial",
    "select_best",
    "trial_speeds",
]

CANDIDATES = 10
"""Pareto trials, best scalarized first, that the rule re-evaluates under the paper's protocol:
the study scored the fast ladder, the pick is the best of these by the paper's."""
VALIDATION_SEED = 500_000_000
"""The perturbation set a robust study's candidates are re-scored on (module docstring)."""
VALIDATION_MODELS = 8
"""Perturbed models per candidate of a robust study."""


@dataclass(frozen=True, kw_only=True)
class Selection:
    """The picked trial, its full parameters and its evaluation under the paper's protocol
    (``robust``: on the validation models too, for a robust study)."""

    trial: FrozenTrial
    params: WalkParams
    result: EvaluationResult
    robust: RobustResult | None = None


def trial_speeds(trial: FrozenTrial) -> dict[str, float]:
    """A trial's four max speeds: its values in a multi-objective study, else the stored ones."""
    if len(trial.values or ()) == N_OBJECTIVES:
        return dict(zip(DIRECTIONS, trial.values, strict=True))
    return {name: float(trial.user_attrs.get(f"{name}_max_speed", 0.0)) for name in DIRECTIONS}


def _walks_every_way(speeds: dict[str, float]) -> bool:
    return all(speed > 0.0 for speed in speeds.values())


def candidate_trials(study: Study, limit: int = CANDIDATES) -> list[FrozenTrial]:
    """The ``limit`` best Pareto trials by scalarization among those that walk every way (all
    Pareto trials if none does); a single-objective study ranks all its completed trials."""
    if len(study.directions) > 1:
        pool = study.best_trials
    else:
        pool = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    if not pool:
        raise QwalkError(f"study {study.study_name!r} has no completed trial yet")
    walking = [trial for trial in pool if _walks_every_way(trial_speeds(trial))]
    return sorted(walking or pool, key=trial_scalarized, reverse=True)[:limit]


def select_best(study: Study, robot: Robot, limit: int = CANDIDATES) -> Selection:
    """The best of :func:`candidate_trials` under the paper's protocol (see the module)."""
    config = ProtocolConfig(speed_cap=study_speed_cap(study))
    scoring = study_robustness(study)
    if scoring is not None:
        return _select_robust(study, robot, limit, config, scoring)
    scored = []
    for trial in candidate_trials(study, limit):
        params = trial_params(trial, robot)
        result = evaluate(robot, params, protocol="paper", config=config)
        scored.append(Selection(trial=trial, params=params, result=result))
    # The same rule again on the evaluation: a candidate that walked every way in its study may
    # not under today's model (a gait that skated forward before the contact held).
    return max(
        scored,
        key=lambda pick: (_walks_every_way(pick.result.max_speeds), pick.result.scalarized),
    )


def _select_robust(
    study: Study, robot: Robot, limit: int, config: ProtocolConfig, scoring: RobustScoring
) -> Selection:
    ranked = []
    for trial in candidate_trials(study, limit):
        params = trial_params(trial, robot)
        robust = evaluate_robust(
            robot,
            params,
            VALIDATION_MODELS,
            perturbation_seed=VALIDATION_SEED,
            protocol="paper",
            config=config,
        )
        rank = (
            _walks_every_way(robust.nominal.max_speeds),
            robust.scalarized_objective(scoring.objective, scoring.quantile),
            robust.scalarized_objective("mean"),
        )
        pick = Selection(trial=trial, params=params, result=robust.nominal, robust=robust)
        ranked.append((rank, trial.number, pick))
    return max(ranked, key=lambda item: (item[0], -item[1]))[2]


def chosen_trial(study: Study, number: int) -> FrozenTrial:
    """Trial ``number`` of the study, which must be complete (``export --trial``)."""
    trials = study.get_trials(deepcopy=False)
    if not 0 <= number < len(trials):
        raise QwalkError(
            f"study {study.study_name!r} has no trial {number} (trials 0 to {len(trials) - 1})"
        )
    trial = trials[number]
    if trial.state != TrialState.COMPLETE:
        raise QwalkError(
            f"trial {number} of study {study.study_name!r} is {trial.state.name}, not COMPLETE"
        )
    return trial
