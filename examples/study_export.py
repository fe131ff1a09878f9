"""A small Optuna study of the walk parameters, then its best trial exported as YAML.

    python examples/study_export.py [OUT.yaml] [--trials 4] [--robot wolfgang]

The study lives in SQLite in a temporary folder; the same steps as ``qwalk optimize`` and
``qwalk export``, through qwalk's Python API. Load the result with ``qwalk.WalkParams.from_yaml``.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import qwalk
from qwalk.optimize import StudyConfig, create_study, optimize, select_best


def main() -> None:
    # Optuna's workers are spawned processes that re-import this file: hence main() and the guard.
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="best.yaml", help="the parameter file to write")
    parser.add_argument("--robot", default="wolfgang", help="a built-in name or a URDF/MJCF path")
    parser.add_argument("--trials", type=int, default=4, help="trials of the study")
    args = parser.parse_args()

    robot = qwalk.load_robot(args.robot)
    with tempfile.TemporaryDirectory() as folder:
        config = StudyConfig(
            robot=args.robot,
            sampler="mmotpe",  # multivariate multi-objective TPE: the paper's first stage
            storage=f"sqlite:///{Path(folder) / 'study.db'}",
            trials=args.trials,
            protocol="fast",  # the short ladder of commanded speeds, as in `qwalk optimize`
            enqueue=(robot.default_params,),  # try the hand-tuned walk first
        )
        # Worker processes (config.jobs, 1 here) evaluate trials and share the study through SQLite.
        progress = optimize(config).progress
        # The rule of `qwalk export`: the best under the paper's ladder of the top Pareto trials
        # that walk in all four directions.
        best = select_best(create_study(config), robot)
        best.params.to_yaml(args.out)

    print(f"{progress.complete} trials, best f = {progress.best_scalarized:.3f}")
    print(f"wrote {args.out}: trial {best.trial.number}")


if __name__ == "__main__":
    main()
