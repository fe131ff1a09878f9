"""The check of the command line's known errors: exit status 2 and one line on stderr."""

from __future__ import annotations

import pytest

from qwalk.cli.main import main


def one_line_error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    """The one stderr line of ``qwalk argv``, which must exit with status 2 without a traceback."""
    assert main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert "Traceback" not in captured.err
    assert lines[0].startswith("qwalk: error: ")
    return lines[0]
