"""``qwalk robot-check PATH``: what qwalk made of a robot, a picture of it, a stand and a walk.

The library does the work (:func:`qwalk.evaluation.check.check_robot`); this module only
formats its report. Exit status 0 when the robot stands and walks, 1 when it does not
(:attr:`~qwalk.evaluation.check.RobotCheck.passed`), 2 for a robot file qwalk cannot use.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING

import qwalk.cli.options as options

if TYPE_CHECKING:
    from rich.table import Table

    from qwalk.evaluation.check import RobotCheck

JOINT_COLUMNS = ("joint", "servo", "stall/N m", "no-load/rad/s")


def register_robot_check(commands: options.Commands) -> None:
    check = commands.add_parser(
        "robot-check",
        help="show what was detected in a robot, stand it and walk it 5 s (exit 1: it does not)",
    )
    check.add_argument("path", metavar="PATH", help="built-in robot name, URDF or MJCF file")
    check.add_argument(
        "--robot-config",
        metavar="YAML",
        help="overrides for an imported URDF or MJCF robot (format of robot.urdf.yaml)",
    )
    check.add_argument("--out", metavar="PNG", help="write a picture of the standing pose here")
    check.add_argument(
        "--speed",
        type=float,
        metavar="VX",
        help="forward command of the walk [m/s] (default: the first rung of the forward "
        "ladder, 0.05)",
    )
    options.add_json(check)
    check.set_defaults(run=_run_robot_check)


def _run_robot_check(args: argparse.Namespace) -> int:
    from qwalk.evaluation.check import check_robot, standing_picture
    from qwalk.robots import load_robot

    robot = load_robot(args.path, args.robot_config)
    if args.out:
        import matplotlib.pyplot as plt

        plt.imsave(Path(args.out), standing_picture(robot))
    report = check_robot(robot, args.speed)
    if args.json:
        print(json.dumps({**report.to_dict(), "picture": args.out}, indent=2))
    else:
        _print(report, args.out)
    return 0 if report.passed else options.EXIT_RUN_FAILED


def _print(report: RobotCheck, picture: str | None) -> None:
    from rich.console import Console

    from qwalk.evaluation.walk import plausibility_lines

    console = Console()
    console.print(robot_table(report))
    console.print(joint_table(report))
    console.print(parameter_table(report))
    if picture:
        console.print(f"wrote {picture} (sole frames: x red, y dark green, z blue)")
    console.print(walk_line(report))
    if report.plausibility is not None:
        for line in plausibility_lines(report.plausibility):
            console.print(line, highlight=False)
    if report.protocol_verdict:
        console.print(f"  the trial protocol would score this walk 0: {report.protocol_verdict}")
    colour = "green" if report.passed else "red"
    console.print(f"[{colour}]{report.robot} {report.verdict}[/{colour}]")


def robot_table(report: RobotCheck) -> Table:
    """Trunk, IMU, masses, heights, and each leg with its sole."""
    from rich.table import Table

    table = Table(title=f"{report.robot}: detected", show_header=False)
    table.add_column("what", no_wrap=True)
    table.add_column("value", overflow="fold")
    table.add_row("model", report.model_path)
    table.add_row("trunk / IMU", f"{report.trunk_body} / {report.imu_site}")
    table.add_row("mass", f"{report.mass:.2f} kg")
    table.add_row("height", f"{report.height:.3f} m")
    table.add_row("standing trunk height", f"{report.standing_trunk_height:.3f} m")
    table.add_row("sole (length x width)", "{:.3f} x {:.3f} m".format(*report.foot_size))
    for leg in report.legs:
        table.add_row(f"{leg.side} leg ({leg.mass:.2f} kg)", " → ".join(leg.joints))
        # + 0.0 turns a rounded -0.0 into 0.0.
        position = " ".join(f"{round(v, 4) + 0.0:+.4f}" for v in leg.sole_pos)
        table.add_row(f"{leg.side} sole", f"{leg.sole_site} on {leg.sole_body} at {position} m")
    return table


def _figure(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f}"


def joint_table(report: RobotCheck) -> Table:
    """The servo figures of every leg joint, hip to ankle, left leg first: the servo type of a
    built-in robot, where an imported robot's figures come from."""
    from rich.table import Table

    table = Table(title="leg servos (at the supply voltage)")
    for column in JOINT_COLUMNS:
        table.add_column(column, no_wrap=column != "servo")
    for leg in report.legs:
        for servo in leg.servos:
            table.add_row(
                servo.joint,
                servo.servo or servo.source or "-",
                _figure(servo.stall_torque),
                _figure(servo.no_load_speed),
            )
        table.add_section()
    return table


def parameter_table(report: RobotCheck) -> Table:
    """The key default parameters and every search range."""
    from rich.table import Table

    table = Table(title="default parameters and search ranges")
    for column in ("parameter", "default", "search range"):
        table.add_column(column, no_wrap=True)
    names = list(report.default_params) + [
        name for name in report.search_space if name not in report.default_params
    ]
    for name in names:
        default = report.default_params.get(name)
        bounds = report.search_space.get(name)
        table.add_row(
            name,
            "" if default is None else f"{default:.4g}",
            "" if bounds is None else f"[{bounds[0]:.4g}, {bounds[1]:.4g}]",
        )
    return table


def walk_line(report: RobotCheck) -> str:
    """The stand and the walk in one line."""
    stood = "stood" if report.stood else "fell while standing"
    return (
        f"{stood} ({report.stand_seconds:g} s); walked {report.walked_seconds:.2f} of "
        f"{report.walk_seconds:g} s at {report.command[0]:g} m/s"
        f"{', fell' if report.fell else ''}: {report.distance:.3f} of "
        f"{report.commanded_distance:.3f} m ({report.share:.0%})"
    )
