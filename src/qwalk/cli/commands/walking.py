"""Subcommands that walk one robot: ``robots``, ``plot``, ``walk`` and ``evaluate``."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import qwalk.cli.options as options

VIDEO_CAMERAS = ("track", "fixed", "side")
"""The env's ``CAMERAS``, spelt out so that ``--help`` needs no MuJoCo import (a test checks that
they agree)."""


def register_robots(commands: options.Commands) -> None:
    robots = commands.add_parser("robots", help="list the built-in robots")
    robots.add_argument(
        "--wide", action="store_true", help="add the team and source columns (long texts)"
    )
    options.add_json(robots)
    robots.set_defaults(run=_run_robots)


def _run_robots(args: argparse.Namespace) -> int:
    rows = _robot_rows()
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    from rich.console import Console

    console = Console()
    console.print(robot_table(rows, wide=args.wide))
    for row in rows:
        if "error" in row:
            console.print(f"[red]{row['name']}: {row['error']}[/red]")
    return 0


def _robot_rows() -> list[dict]:
    """One row per built-in robot: its figures, or the error that keeps it from loading."""
    from qwalk.errors import RobotError
    from qwalk.robots import list_robots, load_robot

    rows = []
    for name in list_robots():
        try:
            robot = load_robot(name)
        except RobotError as error:
            rows.append({"name": name, "status": "error", "error": str(error)})
            continue
        model = robot.make_model()
        rows.append(
            {
                "name": name,
                "status": "ok",
                "team": robot.team,
                "height": robot.height,
                "mass": float(model.body_subtreemass[1]),
                "dof": int(model.nu),
                "servo_types": list(robot.servos.types) if robot.servos else [],
                "source": robot.source,
            }
        )
    return rows


def _servos(row: dict) -> str:
    """``18 MX-28`` for one servo type, ``20 of 3 types`` for several (--json lists them)."""
    types = row["servo_types"]
    if len(types) == 1:
        return f"{row['dof']} {types[0]}"
    return f"{row['dof']} of {len(types)} types" if types else str(row["dof"])


def robot_table(rows: list[dict], wide: bool = False):  # type: ignore[no-untyped-def]
    """The table of ``qwalk robots``: name, height, servos, status and mass, never cut (they fit
    80 columns); with ``wide`` the team and source too, which wrap."""
    from rich.table import Table

    table = Table(title="qwalk robots", show_lines=wide)
    for column in ("name", "height/m", "servos", "status", "mass/kg"):
        table.add_column(column, no_wrap=True, min_width=len(column))
    if wide:
        table.add_column("team", ratio=1)
        table.add_column("source", ratio=2)
    for row in rows:
        if "error" in row:
            cells = [row["name"], "", "", "[red]error[/red]", ""]
            table.add_row(*cells, *(["", ""] if wide else []))
            continue
        cells = [row["name"], f"{row['height']:.2f}", _servos(row), "ok", f"{row['mass']:.2f}"]
        table.add_row(*cells, *([row["team"], row["source"]] if wide else []))
    return table


def register_plot(commands: options.Commands) -> None:
    plot = commands.add_parser("plot", help="plot the 12 spline trajectories and the phase")
    options.add_robot(plot)
    options.add_params(plot)
    options.add_cmd(plot)
    plot.add_argument("--seconds", type=float, default=3.0)
    plot.add_argument("--out", default="trajectory.png")
    plot.set_defaults(run=_run_plot)


def _run_plot(args: argparse.Namespace) -> int:
    from qwalk.cli.plot import plot_trajectories

    _, params = options.load_params(args)
    out = plot_trajectories(params, tuple(args.cmd), args.seconds, Path(args.out))
    print(f"wrote {out}")
    return 0


def register_walk(commands: options.Commands) -> None:
    walk = commands.add_parser("walk", help="walk in MuJoCo and report distance and speed")
    options.add_robot(walk)
    options.add_params(walk)
    options.add_cmd(walk)
    walk.add_argument("--seconds", type=float, default=10.0)
    walk.add_argument("--video", help="write an MP4 of the walk here")
    walk.add_argument(
        "--size",
        nargs=2,
        type=int,
        metavar=("W", "H"),
        help="video frame size in pixels (default 640 480)",
    )
    walk.add_argument(
        "--camera",
        choices=VIDEO_CAMERAS,
        help="track: follows the robot from the front right; fixed: looks at the start area; "
        "side: follows from the side (default track)",
    )
    walk.add_argument(
        "--overlay", action="store_true", help="draw the command and achieved speed on the video"
    )
    walk.add_argument("--seed", type=int, default=0)
    walk.add_argument(
        "--ramp",
        type=float,
        default=0.0,
        metavar="SECONDS",
        help="raise the command linearly from standstill over this long (default 0)",
    )
    options.add_stabilizer(walk)
    options.add_json(walk)
    walk.set_defaults(run=_run_walk)


def _run_walk(args: argparse.Namespace) -> int:
    from qwalk.evaluation import run_walk

    robot, params = options.load_params(args)
    video = _video_options(args)
    report = run_walk(
        robot,
        params,
        tuple(args.cmd),
        args.seconds,
        video=video,
        seed=args.seed,
        stabilizer=options.stabilizer(args, robot),
        ramp=args.ramp,
    )
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
        return 0
    print(report.summary())
    return 0


def _video_options(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The ``VideoOptions`` of ``--video``, ``--size``, ``--camera`` and ``--overlay`` (None
    without ``--video``; a QwalkError if the others come without it)."""
    from qwalk.errors import QwalkError
    from qwalk.evaluation.video import VideoOptions

    if not args.video:
        if args.size is not None or args.camera is not None or args.overlay:
            raise QwalkError("--size, --camera and --overlay need --video")
        return None
    width, height = args.size or (640, 480)
    return VideoOptions(
        path=args.video,
        width=width,
        height=height,
        camera=args.camera or "track",
        overlay=args.overlay,
    )


def register_evaluate(commands: options.Commands) -> None:
    evaluate = commands.add_parser(
        "evaluate", help="run the paper's trial protocol on a parameter set"
    )
    options.add_robot(evaluate)
    options.add_params(evaluate)
    evaluate.add_argument("--protocol", choices=("paper", "fast"), default="paper")
    evaluate.add_argument("--seed", type=int, default=0)
    evaluate.add_argument(
        "--robust",
        type=int,
        metavar="K",
        help="also run the protocol on K perturbed models of the robot (its `perturbation` "
        "ranges) and report per direction the nominal speed, their mean, worst and no-fall share",
    )
    evaluate.add_argument(
        "--perturbation-seed",
        type=int,
        metavar="S",
        help="seed of the perturbed models (default 0; with --robust)",
    )
    options.add_max_speed(evaluate)
    options.add_stabilizer(evaluate)
    options.add_json(evaluate)
    evaluate.set_defaults(run=_run_evaluate)


def _run_evaluate(args: argparse.Namespace) -> int:
    from qwalk.cli.report import evaluation_table, plausibility_table
    from qwalk.evaluation import evaluate

    if args.robust is not None or args.perturbation_seed is not None:
        return _run_evaluate_robust(args)
    robot, params = options.load_params(args)
    result = evaluate(
        robot,
        params,
        protocol=args.protocol,
        config=options.protocol_config(args),
        seed=args.seed,
        stabilizer=options.stabilizer(args, robot),
    )
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
        return 0
    from rich.console import Console

    console = Console()
    console.print(evaluation_table(robot, result))
    console.print(plausibility_table(robot, result))
    return 0


def _run_evaluate_robust(args: argparse.Namespace) -> int:
    from qwalk.cli.report import robust_table
    from qwalk.errors import ParameterError
    from qwalk.evaluation import evaluate_robust

    if args.robust is None:
        raise ParameterError("--perturbation-seed needs --robust K")
    robot, params = options.load_params(args)
    result = evaluate_robust(
        robot,
        params,
        args.robust,
        perturbation_seed=args.perturbation_seed or 0,
        protocol=args.protocol,
        config=options.protocol_config(args),
        seed=args.seed,
        stabilizer=options.stabilizer(args, robot),
    )
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
        return 0
    from rich.console import Console

    Console().print(robust_table(robot, result))
    return 0


def register_calibrate(commands: options.Commands) -> None:
    calibrate = commands.add_parser(
        "calibrate",
        help="fit x_bias, y_bias and yaw_bias of a parameter set by stepping in place",
    )
    options.add_robot(calibrate)
    options.add_params(calibrate)
    calibrate.add_argument("--out", required=True, help="write the calibrated parameters here")
    calibrate.add_argument("--rounds", type=int, default=3, help="walks in place (default 3)")
    calibrate.add_argument(
        "--seconds", type=float, default=10.0, help="length of each walk [s] (default 10)"
    )
    options.add_json(calibrate)
    calibrate.set_defaults(run=_run_calibrate)


def _run_calibrate(args: argparse.Namespace) -> int:
    from qwalk.errors import QwalkError
    from qwalk.evaluation.calibrate import calibrate_biases

    if args.rounds < 1 or args.seconds <= 0:
        raise QwalkError(
            f"--rounds must be at least 1 and --seconds positive, got {args.rounds}, {args.seconds}"
        )
    robot, params = options.load_params(args)
    calibration = calibrate_biases(robot, params, rounds=args.rounds, seconds=args.seconds)
    calibration.params.to_yaml(args.out)
    if args.json:
        print(json.dumps(calibration.to_dict(), indent=2))
        return 0
    for number, done in enumerate(calibration.rounds, start=1):
        vx, vy, wz = done.drift
        fell = " (fell)" if done.fell else ""
        print(f"round {number}: drift {vx:+.3f} m/s, {vy:+.3f} m/s, {wz:+.3f} rad/s{fell}")
    p = calibration.params
    biases = f"x_bias {p.x_bias:.4f}, y_bias {p.y_bias:.4f}, yaw_bias {p.yaw_bias:.4f}"
    print(f"wrote {args.out}: {biases}")
    return 0
