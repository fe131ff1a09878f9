"""The scripts in examples/ run as a user runs them, and do what they say."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import qwalk

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

pytestmark = pytest.mark.slow


def _run(script: str, *args: str, cwd: Path) -> str:
    """Run an example in a fresh interpreter; its stdout (fails with its stderr)."""
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_walk_video_writes_an_mp4(tmp_path: Path) -> None:
    out = tmp_path / "walk.mp4"
    stdout = _run("walk_video.py", str(out), "--seconds", "2", cwd=tmp_path)
    assert out.stat().st_size > 0
    assert str(out) in stdout and "FELL" not in stdout


def test_gym_loop_walks_forward(tmp_path: Path) -> None:
    stdout = _run("gym_loop.py", "--seconds", "3", cwd=tmp_path)
    match = re.search(r"walked (-?\d+\.\d+) m forward .* fell: (\w+)", stdout)
    assert match, stdout
    assert float(match.group(1)) > 0.2
    assert match.group(2) == "False"


def test_study_export_writes_loadable_parameters(tmp_path: Path) -> None:
    out = tmp_path / "best.yaml"
    stdout = _run("study_export.py", str(out), "--trials", "2", cwd=tmp_path)
    params = qwalk.WalkParams.from_yaml(out)
    assert params.freq > 0.0
    assert re.search(r"^2 trials", stdout, re.MULTILINE), stdout
