"""Flags that several subcommands share, what they turn into, and the exit statuses."""

from __future__ import annotations

import argparse

EXIT_RUN_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130

Commands = argparse._SubParsersAction  # type: ignore[type-arg]
"""What ``add_subparsers`` returns: each subcommand module adds its parser to it."""


def add_robot(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--robot",
        default="wolfgang",
        help="built-in robot name or path to a robot: a URDF, or an MJCF file (default wolfgang)",
    )
    parser.add_argument(
        "--robot-config",
        metavar="YAML",
        help="overrides for an imported URDF or MJCF robot (format of robot.urdf.yaml)",
    )


def robot_of(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The robot of ``--robot`` and ``--robot-config``."""
    from qwalk.robots import load_robot

    return load_robot(args.robot, getattr(args, "robot_config", None))


def add_json(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def add_params(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--params", help="WalkParams YAML (default: the robot's defaults)")


def add_cmd(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--cmd", nargs=3, type=float, default=[0.2, 0.0, 0.0], metavar=("VX", "VY", "WZ")
    )


def add_stabilizer(parser: argparse.ArgumentParser) -> None:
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


def stabilizer(args: argparse.Namespace, robot=None):  # type: ignore[no-untyped-def]
    """The stabilizer config of ``--stabilizer`` and ``--stabilizer-set`` over the defaults of
    ``robot`` (default: that of ``--robot``; None: open loop)."""
    from qwalk.control import StabilizerConfig, stabilizer_config

    if args.stabilizer is None and not args.stabilizer_set:
        return None
    defaults = StabilizerConfig.for_robot(robot or robot_of(args))
    return stabilizer_config(args.stabilizer, args.stabilizer_set, defaults)


def add_max_speed(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--max-speed",
        nargs=3,
        type=float,
        metavar=("VX", "VY", "WZ"),
        help="cap the protocol's ladders: forward and backward at VX, sideward at VY [m/s], "
        "turn at WZ [rad/s]; a direction scores at most its cap (default: uncapped)",
    )


def speed_cap(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The :class:`~qwalk.evaluation.SpeedCap` of ``--max-speed`` (None: uncapped)."""
    from qwalk.evaluation import SpeedCap

    if args.max_speed is None:
        return None
    vx, vy, wz = args.max_speed
    return SpeedCap(vx=vx, vy=vy, wz=wz)


def protocol_config(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The protocol's numbers: the paper's, under ``--max-speed``."""
    from qwalk.evaluation import ProtocolConfig

    return ProtocolConfig(speed_cap=speed_cap(args))


def load_params(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The robot of ``--robot`` (:func:`robot`) and its parameters: ``--params`` if given, else
    the robot's defaults."""
    from qwalk.gait import WalkParams

    robot = robot_of(args)
    params_path = args.params
    if params_path is None:
        return robot, robot.default_params
    return robot, WalkParams.from_yaml(params_path)
