"""The ``qwalk`` command line: the top-level parser and ``main``; the subcommands live in
:mod:`qwalk.cli.commands`, each a small unit that registers its own arguments and handler.

Results go to stdout, logs and errors to stderr. A known error (bad input) is one line and exit
status 2; ``--debug`` shows its traceback. A warning of qwalk's own (``QwalkWarning``: a robot
loaded with defaults, an unversioned study) is one line too, once per command.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import TextIO

from qwalk.cli.commands import benchmarks, checking, studies, walking
from qwalk.cli.options import EXIT_BAD_INPUT, EXIT_INTERRUPTED
from qwalk.errors import QwalkError, QwalkWarning

COMMANDS = (
    walking.register_robots,
    walking.register_plot,
    walking.register_walk,
    walking.register_evaluate,
    walking.register_calibrate,
    checking.register_robot_check,
    studies.register_optimize,
    studies.register_export,
    benchmarks.register_bench,
    benchmarks.register_tune_pid,
    benchmarks.register_tune_stabilizer,
    studies.register_baseline,
    studies.register_compare_samplers,
    studies.register_guard,
)
"""Each adds one subcommand; in the order ``qwalk --help`` lists them."""


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line with exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise QwalkError(f"{self.prog}: {message}")


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="qwalk", description="Quintic-spline walking for humanoids in MuJoCo.")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of known errors")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for register in COMMANDS:
        register(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``qwalk``; returns the exit status."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args_list
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning(warnings.showwarning)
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


def _one_line_warning(show: Callable[..., None]) -> Callable[..., None]:
    """A ``warnings.showwarning`` that prints a QwalkWarning (a robot loaded with defaults, an
    unversioned study) like an error, as one line without Python's source line; every other
    warning goes to ``show``."""

    def show_warning(
        message: Warning | str,
        category: type[Warning],
        filename: str,
        lineno: int,
        file: TextIO | None = None,
        line: str | None = None,
    ) -> None:
        if issubclass(category, QwalkWarning):
            print(f"qwalk: warning: {message}", file=sys.stderr)
            return
        show(message, category, filename, lineno, file, line)

    return show_warning


if __name__ == "__main__":
    sys.exit(main())
