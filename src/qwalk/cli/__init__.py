"""The ``qwalk`` command line: argparse entry point, reports, plots, exports. Nothing imports it."""

from qwalk.cli.main import main

__all__ = ["main"]
