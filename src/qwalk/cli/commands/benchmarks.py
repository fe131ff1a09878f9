"""Subcommands that measure: ``bench`` (performance, baselines, push recovery), ``tune-pid`` and
``tune-stabilizer``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import qwalk.cli.options as options


def register_bench(commands: options.Commands) -> None:
    bench = commands.add_parser("bench", help="performance figures")
    options.add_robot(bench)
    bench.add_argument(
        "--section",
        action="append",
        help="engine, loop, trial, recipe (default: these four), agreement, robust",
    )
    bench.add_argument(
        "--table", action="store_true", help="markdown table of every committed baseline"
    )
    bench.add_argument(
        "--push", action="store_true", help="push recovery and rough ground, stabilizer off and on"
    )
    bench.add_argument("--trials", type=int, default=20, help="seeded trials per push direction")
    bench.add_argument(
        "--curve-step",
        type=float,
        default=0.25,
        metavar="N_S",
        help="impulse step of the push survival curves (--push; default 0.25 N·s; 0: no curves, "
        "the all-survive search alone, about a quarter of the pushes)",
    )
    bench.add_argument("--plot", metavar="PNG", help="draw the push survival curves here (--push)")
    bench.add_argument("--rough-trials", type=int, default=3, help="height fields (--push)")
    options.add_stabilizer(bench)
    options.add_json(bench)
    bench.set_defaults(run=_run_bench)


def _run_bench(args: argparse.Namespace) -> int:
    if args.table:
        from qwalk.optimize import velocity_table

        print(velocity_table())
        return 0
    if args.push:
        return _bench_push(args)
    from qwalk.optimize import run_bench

    report = run_bench(sections=args.section, robot=args.robot)
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    from rich.console import Console

    from qwalk.cli.report import bench_table

    Console().print(bench_table(report))
    return 0


def _bench_push(args: argparse.Namespace) -> int:
    from rich.console import Console

    from qwalk.errors import QwalkError
    from qwalk.evaluation import (
        push_benchmark,
        push_curve_table,
        push_table,
        rough_ground_benchmark,
        rough_ground_table,
    )

    curve_step = args.curve_step or None
    if args.plot and curve_step is None:
        raise QwalkError("--plot draws the survival curves: it needs a --curve-step above 0")
    if args.plot and not Path(args.plot).parent.is_dir():  # known before the long benchmark
        raise QwalkError(f"cannot write {args.plot}: its directory does not exist")
    config = options.stabilizer(args)
    push = push_benchmark(
        args.robot,
        stabilizer=config,
        trials=args.trials,
        curve_step=curve_step,
        on_progress=_log,
    )
    if args.plot:
        from qwalk.cli.plot import plot_survival_curves

        _log(f"wrote {plot_survival_curves(push, args.plot)}")
    rough = rough_ground_benchmark(
        args.robot, stabilizer=config, trials=args.rough_trials, on_progress=_log
    )
    if args.json:
        print(json.dumps({"push": push, "rough_ground": rough}, indent=2))
        return 0
    console = Console()
    console.print(push_table(push))
    if curve_step is not None:
        console.print(push_curve_table(push))
    console.print(rough_ground_table(rough))
    return 0


def _log(message: str) -> None:
    """Progress of a benchmark, on stderr so that stdout holds the results only."""
    print(message, file=sys.stderr)


def register_tune_pid(commands: options.Commands) -> None:
    tune = commands.add_parser("tune-pid", help="grid-search the stabilizer's PID gains by pushes")
    options.add_robot(tune)
    options.add_params(tune)
    tune.add_argument("--mode", choices=("translation", "orientation"), default="translation")
    tune.add_argument("--p", nargs="+", type=float, help="P gains to try (default: per mode)")
    tune.add_argument("--d", nargs="+", type=float, help="D gains to try (default: per mode)")
    tune.add_argument("--trials", type=int, default=3)
    tune.add_argument("--seed", type=int, default=100)
    tune.add_argument("--out", help="write the tuned stabilizer config (YAML) here")
    options.add_stabilizer(tune)
    options.add_json(tune)
    tune.set_defaults(run=_run_tune_pid)


def _run_tune_pid(args: argparse.Namespace) -> int:
    from qwalk.control import StabilizerConfig
    from qwalk.evaluation import tune_pid

    robot, params = options.load_params(args)
    result = tune_pid(
        robot,
        params=params,
        base=options.stabilizer(args, robot),
        mode=args.mode,
        p_values=args.p,
        d_values=args.d,
        trials=args.trials,
        seed=args.seed,
        on_progress=_log,
    )
    if args.out:
        StabilizerConfig.from_dict(result["config"]).to_yaml(args.out)
    print(json.dumps(result, indent=2) if args.json else f"tuned gains: {result['config']['pid']}")
    return 0


def register_tune_stabilizer(commands: options.Commands) -> None:
    tune = commands.add_parser(
        "tune-stabilizer",
        help="TPE search of the whole stabilizer config by pushes, the walk as constraints",
    )
    options.add_robot(tune)
    options.add_params(tune)
    tune.add_argument("--trials", type=int, default=30, help="trials to add to the study")
    tune.add_argument(
        "--storage", help="Optuna storage URL (default journal:///studies/<robot>/stabilizer.log)"
    )
    tune.add_argument("--study", help="study name (default <robot>-stabilizer)")
    tune.add_argument("--seed", type=int, default=0, help="seed of the TPE sampler")
    tune.add_argument(
        "--push-seed",
        type=int,
        default=100,
        help="first tuning seed (>= 20, apart from the benchmark's 0-19; default 100)",
    )
    tune.add_argument("--push-trials", type=int, default=6, help="push trials per direction")
    tune.add_argument(
        "--resolution", type=float, default=0.1, help="push bisection resolution [N·s]"
    )
    tune.add_argument("--out", help="write the best feasible config (stabilizer YAML) here")
    options.add_json(tune)
    tune.set_defaults(run=_run_tune_stabilizer)


def _run_tune_stabilizer(args: argparse.Namespace) -> int:
    from qwalk.control import StabilizerConfig
    from qwalk.errors import QwalkError
    from qwalk.optimize.stabilizer import TuningSettings, best_feasible, tune_stabilizer

    if args.out and not Path(args.out).parent.is_dir():  # known before the long search
        raise QwalkError(f"cannot write {args.out}: its directory does not exist")
    robot, params = options.load_params(args)
    settings = TuningSettings(
        push_trials=args.push_trials,
        seed=args.push_seed,
        resolution=args.resolution,
        sampler_seed=args.seed,
    )
    study = tune_stabilizer(
        robot,
        params=params,
        trials=args.trials,
        storage=args.storage,
        study_name=args.study,
        settings=settings,
        on_progress=_log,
    )
    best = best_feasible(study)
    if best is None:
        _log(f"no feasible trial in {len(study.trials)}: nothing written")
        return options.EXIT_RUN_FAILED
    if args.out:
        StabilizerConfig.from_dict(best.user_attrs["config"]).to_yaml(args.out)
        _log(f"wrote {args.out}")
    summary = {
        "study": study.study_name,
        "trials": len(study.trials),
        "best_trial": best.number,
        "score": best.value,
        "figures": best.user_attrs["figures"],
        "speed_ratio": best.user_attrs["speed_ratio"],
        "rocking_ratio": best.user_attrs["rocking_ratio"],
        "reference": study.user_attrs["reference"],
        "config": best.user_attrs["config"],
    }
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(
        f"best feasible: trial {best.number} of {len(study.trials)}, {best.value:.2f} N·s "
        f"({best.user_attrs['figures']['impulse']}), speed {best.user_attrs['speed_ratio']:.0%}, "
        f"rocking {best.user_attrs['rocking_ratio']:.2f}x of the open loop"
    )
    return 0
