"""Does the fast ladder find what the paper's ladder finds? Measured on a study's own trials.

A study scores its trials with the ``fast`` protocol and stores the result. Re-scoring the same
parameter sets with ``--protocol paper`` gives, per direction, the paper's highest speed; the
fast one agrees when it lies within one increment of it. The study's best scalarization under
both is compared too: it decides which trial a study exports.
"""

from __future__ import annotations

import multiprocessing
from dataclasses import dataclass

from optuna.trial import FrozenTrial, TrialState

from qwalk.errors import QwalkError
from qwalk.evaluation import DIRECTIONS, ProtocolConfig, evaluate, scalarize
from qwalk.evaluation.protocol_config import NO_SHORTCUTS
from qwalk.gait import WalkParams
from qwalk.optimize.study import load_existing_study, trial_params

__all__ = ["Agreement", "fast_against_paper"]

UNCUT = ProtocolConfig(shortcuts=NO_SHORTCUTS)
"""The fast ladder as it was before its shortcuts: every run to its end."""


@dataclass(frozen=True, kw_only=True)
class Agreement:
    """The fast ladder's stored results against the paper's on the same parameter sets."""

    trials: int
    within_one_increment: float
    """Share of direction results where |fast − paper| ≤ one increment [-]."""
    best_fast: float
    """Highest scalarization among the trials, as the study scored them (fast)."""
    best_paper: float
    """Highest scalarization among the same trials under the paper's ladder."""
    sim_seconds_fast: float
    """Mean simulated seconds per trial, fast (as stored) [s]."""
    sim_seconds_paper: float
    """Mean simulated seconds per trial, paper [s]."""
    sim_seconds_uncut: float
    """Mean simulated seconds per trial of the fast ladder without its shortcuts [s]: what the
    shortcuts save."""
    wall_seconds_fast: float
    """Mean wall seconds per trial, fast (as stored) [s]."""
    wall_seconds_uncut: float
    """Mean wall seconds per trial of the fast ladder without its shortcuts [s]."""

    @property
    def best_difference(self) -> float:
        """|best fast − best paper| / best paper [-] (0 when neither walks)."""
        return abs(self.best_fast - self.best_paper) / self.best_paper if self.best_paper else 0.0

    def to_dict(self) -> dict[str, float]:
        return {
            "trials": self.trials,
            "within_one_increment": self.within_one_increment,
            "best_fast": self.best_fast,
            "best_paper": self.best_paper,
            "best_difference": self.best_difference,
            "sim_seconds_fast": self.sim_seconds_fast,
            "sim_seconds_paper": self.sim_seconds_paper,
            "sim_seconds_uncut": self.sim_seconds_uncut,
            "sim_ratio": self.sim_seconds_fast / self.sim_seconds_paper,
            "wall_seconds_fast": self.wall_seconds_fast,
            "wall_seconds_uncut": self.wall_seconds_uncut,
        }


def fast_against_paper(
    robot: str, study_name: str, storage: str, *, trials: int = 200, jobs: int = 2
) -> Agreement:
    """Re-score the first ``trials`` complete trials of a fast study with the paper's ladder."""
    study = load_existing_study(study_name, storage)
    if study.user_attrs.get("protocol", "fast") != "fast":
        raise QwalkError(f"study {study_name!r} was not scored with the fast protocol")
    chosen = [t for t in study.get_trials(deepcopy=False) if t.state == TrialState.COMPLETE]
    chosen = chosen[:trials]
    if not chosen:
        raise QwalkError(f"study {study_name!r} has no complete trial")
    seed = int(study.user_attrs.get("seed", 0))  # studies before the attribute used seed 0
    sets = [trial_params(trial, None) for trial in chosen]
    with multiprocessing.get_context("spawn").Pool(jobs) as pool:
        paper = pool.starmap(_speeds, [(robot, p, seed, "paper", None) for p in sets])
        uncut = pool.starmap(_speeds, [(robot, p, seed, "fast", UNCUT) for p in sets])
    fast = [_stored_speeds(trial) for trial in chosen]
    increments = ProtocolConfig().increments
    agree = [
        abs(f[name] - p[name]) <= increments[name] * (1 + 1e-9)
        for f, (p, _, _) in zip(fast, paper, strict=True)
        for name in DIRECTIONS
    ]
    return Agreement(
        trials=len(chosen),
        within_one_increment=sum(agree) / len(agree),
        best_fast=max(scalarize(speeds) for speeds in fast),
        best_paper=max(scalarize(speeds) for speeds, _, _ in paper),
        sim_seconds_fast=_mean([t.user_attrs.get("sim_seconds", 0.0) for t in chosen]),
        sim_seconds_paper=_mean([seconds for _, seconds, _ in paper]),
        sim_seconds_uncut=_mean([seconds for _, seconds, _ in uncut]),
        wall_seconds_fast=_mean([t.user_attrs.get("wall_seconds", 0.0) for t in chosen]),
        wall_seconds_uncut=_mean([wall for _, _, wall in uncut]),
    )


def _mean(values: list[float]) -> float:
    return sum(values) / len(values)


def _speeds(
    robot: str, params: WalkParams, seed: int, protocol: str, config: ProtocolConfig | None
) -> tuple[dict[str, float], float, float]:
    """(max speeds, simulated seconds, wall seconds) of one parameter set under a protocol."""
    result = evaluate(robot, params, protocol=protocol, seed=seed, config=config)
    return result.max_speeds, result.sim_seconds, result.wall_seconds


def _stored_speeds(trial: FrozenTrial) -> dict[str, float]:
    return {name: float(trial.user_attrs[f"{name}_max_speed"]) for name in DIRECTIONS}
