"""The ``qwalk`` command line: one small function per subcommand.

Results go to stdout, logs and errors to stderr. A known error (bad input) is one line and exit
status 2; ``--debug`` shows its traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from qwalk.errors import QwalkError

EXIT_RUN_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line with exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise QwalkError(f"{self.prog}: {message}")


def _add_robot(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--robot",
        default="wolfgang",
        help="built-in robot name or path to a robot (default wolfgang)",
    )


def _add_json(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def _add_stabilizer(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--stabilizer", metavar="YAML", help="stabilizer config (default: open loop)"
    )
    parser.add_argument(
        "--stabilizer-set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="change one stabilizer setting, e.g. pid.mode=orientation (repeatable)",
    )


def _stabilizer(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    from qwalk.control.stabilizer import stabilizer_config

    return stabilizer_config(args.stabilizer, args.stabilizer_set)


def _load_params(robot_name: str, params_path: str | None):  # type: ignore[no-untyped-def]
    from qwalk.gait.params import WalkParams
    from qwalk.robots.robot import load_robot

    robot = load_robot(robot_name)
    if params_path is None:
        return robot, robot.default_params
    return robot, WalkParams.from_yaml(params_path)


# --- robots -----------------------------------------------------------------------------------


def _cmd_robots(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from qwalk.robots.robot import RobotError, list_robots, load_robot

    rows = []
    for name in list_robots():
        try:
            robot = load_robot(name)
        except RobotError as error:
            rows.append({"name": name, "error": str(error)})
            continue
        model = robot.make_model()
        rows.append(
            {
                "name": name,
                "team": robot.team,
                "height": robot.height,
                "mass": float(model.body_subtreemass[1]),
                "dof": int(model.nu),
                "source": robot.source,
            }
        )
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    table = Table(title="qwalk robots")
    for column in ("name", "team", "height/m", "mass/kg", "DoF"):
        table.add_column(column, no_wrap=True)
    table.add_column(
        "source (--json for all of it)", no_wrap=True, overflow="ellipsis", max_width=60
    )
    for row in rows:
        if "error" in row:
            table.add_row(row["name"], f"[red]{row['error']}[/red]", "", "", "", "")
        else:
            table.add_row(
                row["name"],
                row["team"],
                f"{row['height']:.2f}",
                f"{row['mass']:.2f}",
                str(row["dof"]),
                row["source"],
            )
    Console().print(table)
    return 0


# --- plot -------------------------------------------------------------------------------------


def _cmd_plot(args: argparse.Namespace) -> int:
    from qwalk.cli.plot import plot_trajectories

    _, params = _load_params(args.robot, args.params)
    out = plot_trajectories(params, tuple(args.cmd), args.seconds, Path(args.out))
    print(f"wrote {out}")
    return 0


# --- walk -------------------------------------------------------------------------------------


def _cmd_walk(args: argparse.Namespace) -> int:
    from qwalk.evaluation.walk import run_walk

    robot, params = _load_params(args.robot, args.params)
    report = run_walk(
        robot,
        params,
        tuple(args.cmd),
        args.seconds,
        video=args.video,
        seed=args.seed,
        stabilizer=_stabilizer(args),
    )
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
        return 0
    print(report.summary())
    return 0


# --- evaluate ---------------------------------------------------------------------------------


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from qwalk.cli.report import evaluation_table
    from qwalk.evaluation.protocol import evaluate

    robot, params = _load_params(args.robot, args.params)
    result = evaluate(
        robot, params, protocol=args.protocol, seed=args.seed, stabilizer=_stabilizer(args)
    )
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
        return 0
    from rich.console import Console

    Console().print(evaluation_table(robot, result))
    return 0


# --- optimize ---------------------------------------------------------------------------------


def _cmd_optimize(args: argparse.Namespace) -> int:
    from qwalk.cli.report import ProgressDisplay
    from qwalk.optimize.study import StudyConfig, create_study, optimize
    from qwalk.robots.robot import load_robot

    config = StudyConfig(
        robot=args.robot,
        sampler=args.sampler,
        storage=args.storage or "",
        study_name=args.study or "",
        trials=args.trials,
        jobs=args.jobs,
        seed=args.seed,
        protocol=args.protocol,
        recipe_multivariate=args.recipe_multivariate,
        recipe_independent=args.recipe_independent,
        heartbeat_interval=args.heartbeat_interval,
        grace_period=args.grace_period,
        enqueue=tuple(_enqueued(args.robot, path) for path in args.enqueue),
    )
    # Bad robots and storages are reported before the progress bar starts.
    load_robot(config.robot)
    create_study(config)
    with ProgressDisplay(config) as display:
        outcome = optimize(config, on_progress=display.update)
    final = outcome.progress
    summary = {
        "study": config.name,
        "storage": config.storage_url,
        "complete": final.complete,
        "failed": final.failed,
        "best_scalarized": final.best_scalarized,
        "pareto_size": final.pareto_size,
    }
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(
            f"study {config.name} in {config.storage_url}: {final.complete} complete, "
            f"{final.failed} failed, best f = {final.best_scalarized:.3f}, "
            f"Pareto front {final.pareto_size}"
        )
    if outcome.lost_workers:
        print(
            f"qwalk: {outcome.lost_workers} worker(s) ended abnormally; their trials are failed",
            file=sys.stderr,
        )
        return EXIT_RUN_FAILED
    return 0


def _enqueued(robot_name: str, path: str):  # type: ignore[no-untyped-def]
    """A parameter set to try first: a YAML file, or ``default`` for the robot's defaults."""
    from qwalk.gait.params import WalkParams
    from qwalk.robots.robot import load_robot

    if path == "default":
        return load_robot(robot_name).default_params
    return WalkParams.from_yaml(path)


# --- export -----------------------------------------------------------------------------------


def _cmd_export(args: argparse.Namespace) -> int:
    from qwalk.cli.export import write_bitbots_yaml
    from qwalk.optimize.study import best_trial, load_existing_study, trial_params, trial_scalarized
    from qwalk.robots.robot import load_robot

    storage = args.storage or f"sqlite:///studies/{Path(args.robot).stem}.db"
    study = load_existing_study(args.study or f"{Path(args.robot).stem}-recipe", storage)
    trial = best_trial(study)
    robot = load_robot(study.user_attrs.get("robot", args.robot))
    params = trial_params(trial, robot)
    out = Path(args.out)
    if args.format == "bitbots":
        write_bitbots_yaml(params, out)
    else:
        params.to_yaml(out)
    print(f"wrote {out}: trial {trial.number}, f = {trial_scalarized(trial):.3f}")
    return 0


# --- bench ------------------------------------------------------------------------------------


def _cmd_bench(args: argparse.Namespace) -> int:
    if args.table:
        from qwalk.optimize.baseline import velocity_table

        print(velocity_table())
        return 0
    if args.push:
        return _bench_push(args)
    from qwalk.optimize.bench import run_bench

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

    from qwalk.evaluation.push import (
        push_benchmark,
        push_table,
        rough_ground_benchmark,
        rough_ground_table,
    )

    def progress(message: str) -> None:
        print(message, file=sys.stderr)

    stabilizer = _stabilizer(args)
    push = push_benchmark(
        args.robot, stabilizer=stabilizer, trials=args.trials, on_progress=progress
    )
    rough = rough_ground_benchmark(
        args.robot, stabilizer=stabilizer, trials=args.rough_trials, on_progress=progress
    )
    if args.json:
        print(json.dumps({"push": push, "rough_ground": rough}, indent=2))
        return 0
    console = Console()
    console.print(push_table(push))
    console.print(rough_ground_table(rough))
    return 0


def _cmd_tune_pid(args: argparse.Namespace) -> int:
    from qwalk.control.stabilizer import StabilizerConfig
    from qwalk.evaluation.push import tune_pid

    robot, params = _load_params(args.robot, args.params)
    result = tune_pid(
        robot,
        params=params,
        base=_stabilizer(args),
        mode=args.mode,
        p_values=args.p,
        d_values=args.d,
        trials=args.trials,
        seed=args.seed,
        on_progress=lambda message: print(message, file=sys.stderr),
    )
    if args.out:
        StabilizerConfig.from_dict(result["config"]).to_yaml(args.out)
    print(json.dumps(result, indent=2) if args.json else f"tuned gains: {result['config']['pid']}")
    return 0


# --- baselines -------------------------------------------------------------------------------


def _cmd_baseline(args: argparse.Namespace) -> int:
    from qwalk.optimize.baseline import write_baseline

    storage = args.storage or f"journal:///studies/{args.robot}/recipe.log"
    out = Path(args.out or f"studies/{args.robot}")
    summary = write_baseline(args.robot, args.study or f"{args.robot}-recipe", storage, out)
    print(f"wrote {out}: trial {summary.best_trial}, speeds {summary.max_speeds}")
    return 0


def _cmd_guard(args: argparse.Namespace) -> int:
    from qwalk.optimize.baseline import GUARD_RATIO, committed_baselines, guard

    failed = 0
    for folder in committed_baselines(Path(args.studies)):
        for result in guard(folder):
            verdict = "ok" if result.passed else "FAIL"
            failed += not result.passed
            print(
                f"{verdict:4} {result.robot:10} {result.direction:9} "
                f"{result.achieved:.3f} of recorded {result.recorded:.3f} "
                f"(needs {GUARD_RATIO:.0%})"
            )
    if failed:
        print(f"qwalk: {failed} direction(s) below their recorded baseline", file=sys.stderr)
        return EXIT_RUN_FAILED
    return 0


def _cmd_compare_samplers(args: argparse.Namespace) -> int:
    from qwalk.optimize.baseline import SAMPLER_COMPARISON, compare_samplers

    runs = SAMPLER_COMPARISON
    if args.trials:
        runs = tuple((sampler, args.trials) for sampler, _ in dict(SAMPLER_COMPARISON).items())
    table = compare_samplers(args.robot, Path(args.folder), runs=runs, jobs=args.jobs)
    if args.out:
        Path(args.out).write_text(table + "\n")
    print(table)
    return 0


# --- parser -----------------------------------------------------------------------------------


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="qwalk", description="Quintic-spline walking for humanoids in MuJoCo.")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of known errors")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    robots = commands.add_parser("robots", help="list the built-in robots")
    _add_json(robots)
    robots.set_defaults(run=_cmd_robots)

    plot = commands.add_parser("plot", help="plot the 12 spline trajectories and the phase")
    _add_robot(plot)
    plot.add_argument("--params", help="WalkParams YAML (default: the robot's defaults)")
    plot.add_argument(
        "--cmd", nargs=3, type=float, default=[0.2, 0.0, 0.0], metavar=("VX", "VY", "WZ")
    )
    plot.add_argument("--seconds", type=float, default=3.0)
    plot.add_argument("--out", default="trajectory.png")
    plot.set_defaults(run=_cmd_plot)

    walk = commands.add_parser("walk", help="walk in MuJoCo and report distance and speed")
    _add_robot(walk)
    walk.add_argument("--params", help="WalkParams YAML (default: the robot's defaults)")
    walk.add_argument(
        "--cmd", nargs=3, type=float, default=[0.2, 0.0, 0.0], metavar=("VX", "VY", "WZ")
    )
    walk.add_argument("--seconds", type=float, default=10.0)
    walk.add_argument("--video", help="write an MP4 of the walk here")
    walk.add_argument("--seed", type=int, default=0)
    _add_stabilizer(walk)
    _add_json(walk)
    walk.set_defaults(run=_cmd_walk)

    evaluate = commands.add_parser(
        "evaluate", help="run the paper's trial protocol on a parameter set"
    )
    _add_robot(evaluate)
    evaluate.add_argument("--params", help="WalkParams YAML (default: the robot's defaults)")
    evaluate.add_argument("--protocol", choices=("paper", "fast"), default="paper")
    evaluate.add_argument("--seed", type=int, default=0)
    _add_stabilizer(evaluate)
    _add_json(evaluate)
    evaluate.set_defaults(run=_cmd_evaluate)

    opt = commands.add_parser("optimize", help="optimize the walk parameters with Optuna")
    _add_robot(opt)
    opt.add_argument(
        "--sampler", default="recipe", help="motpe, mmotpe, tpe, mtpe, cmaes, nsga2, random, recipe"
    )
    opt.add_argument("--trials", type=int, default=30, help="trials to add in this run")
    opt.add_argument("--jobs", type=int, default=1, help="worker processes")
    opt.add_argument("--storage", help="Optuna storage URL (default sqlite:///studies/ROBOT.db)")
    opt.add_argument("--study", help="study name (default ROBOT-SAMPLER)")
    opt.add_argument("--seed", type=int, default=0)
    opt.add_argument("--protocol", choices=("paper", "fast"), default="fast")
    opt.add_argument(
        "--enqueue",
        action="append",
        default=[],
        metavar="YAML",
        help="a parameter file to try first, or 'default' for the robot's defaults (repeatable)",
    )
    opt.add_argument("--recipe-multivariate", type=int, default=1000)
    opt.add_argument("--recipe-independent", type=int, default=500)
    opt.add_argument("--heartbeat-interval", type=float, default=10.0, help=argparse.SUPPRESS)
    opt.add_argument("--grace-period", type=float, default=30.0, help=argparse.SUPPRESS)
    _add_json(opt)
    opt.set_defaults(run=_cmd_optimize)

    export = commands.add_parser("export", help="write the best trial of a study as parameters")
    _add_robot(export)
    export.add_argument("--study", help="study name (default ROBOT-recipe)")
    export.add_argument("--storage", help="Optuna storage URL (default sqlite:///studies/ROBOT.db)")
    export.add_argument("--out", default="best.yaml")
    export.add_argument("--format", choices=("qwalk", "bitbots"), default="qwalk")
    export.set_defaults(run=_cmd_export)

    bench = commands.add_parser("bench", help="performance figures")
    _add_robot(bench)
    bench.add_argument(
        "--section", action="append", help="engine, loop, trial, recipe (default: all)"
    )
    bench.add_argument(
        "--table", action="store_true", help="markdown table of every committed baseline"
    )
    bench.add_argument(
        "--push", action="store_true", help="push recovery and rough ground, stabilizer off and on"
    )
    bench.add_argument("--trials", type=int, default=20, help="seeded trials per push direction")
    bench.add_argument("--rough-trials", type=int, default=3, help="height fields (--push)")
    _add_stabilizer(bench)
    _add_json(bench)
    bench.set_defaults(run=_cmd_bench)

    tune = commands.add_parser("tune-pid", help="grid-search the stabilizer's PID gains by pushes")
    _add_robot(tune)
    tune.add_argument("--params", help="WalkParams YAML (default: the robot's defaults)")
    tune.add_argument("--mode", choices=("translation", "orientation"), default="translation")
    tune.add_argument("--p", nargs="+", type=float, help="P gains to try (default: per mode)")
    tune.add_argument("--d", nargs="+", type=float, help="D gains to try (default: per mode)")
    tune.add_argument("--trials", type=int, default=3)
    tune.add_argument("--seed", type=int, default=100)
    tune.add_argument("--out", help="write the tuned stabilizer config (YAML) here")
    _add_stabilizer(tune)
    _add_json(tune)
    tune.set_defaults(run=_cmd_tune_pid)

    baseline = commands.add_parser("baseline", help="write studies/ROBOT/ from a finished study")
    _add_robot(baseline)
    baseline.add_argument("--study", help="study name (default ROBOT-recipe)")
    baseline.add_argument("--storage", help="default journal:///studies/ROBOT/recipe.log")
    baseline.add_argument("--out", help="folder (default studies/ROBOT)")
    baseline.set_defaults(run=_cmd_baseline)

    compare = commands.add_parser(
        "compare-samplers", help="the paper's Table 1: best f per sampler at a fixed budget"
    )
    _add_robot(compare)
    compare.add_argument("--folder", default="studies/wolfgang/samplers")
    compare.add_argument("--jobs", type=int, default=2)
    compare.add_argument(
        "--trials", type=int, help="one budget for every sampler (default: the paper's)"
    )
    compare.add_argument("--out", help="write the markdown table here too")
    compare.set_defaults(run=_cmd_compare_samplers)

    check = commands.add_parser(
        "guard", help="check the committed baselines still walk as recorded"
    )
    check.add_argument("--studies", default="studies", help="folder of the baselines")
    check.set_defaults(run=_cmd_guard)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``qwalk``; returns the exit status."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args_list
    try:
        args = _build_parser().parse_args(args_list)
        run: Callable[[argparse.Namespace], int] = args.run
        return run(args)
    except QwalkError as error:
        if debug:
            raise
        print(f"qwalk: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("qwalk: interrupted; every completed trial is kept", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
