"""One study shared by several `qwalk optimize` commands through a real PostgreSQL server.

This is how a team spreads a study over machines: one database, N workers started with the same
command. The server is Debian's PostgreSQL on a loopback port, started by the fixture.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import optuna
import pytest
from optuna.trial import TrialState

from _postgres import postgres_server
from qwalk.optimize import open_storage
from qwalk.robots import load_robot

pytestmark = pytest.mark.slow

COMMAND_TIMEOUT = 300.0
"""Seconds a worker command may take for its few trials on two shared cores."""
HEARTBEAT = ["--heartbeat-interval", "1", "--grace-period", "3"]
"""Short heartbeats so that a killed worker's trial goes stale within seconds."""


@pytest.fixture(scope="module")
def postgres_url() -> Iterator[str]:
    with postgres_server() as url:
        yield url


def _worker(url: str, study: str, trials: int, *extra: str) -> subprocess.Popen[bytes]:
    command = [sys.executable, "-m", "qwalk.cli", "optimize", "--robot", "wolfgang"]
    command += ["--storage", url, "--study", study, "--sampler", "motpe", "--trials", str(trials)]
    return subprocess.Popen(
        [*command, *HEARTBEAT, *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )


def _study(url: str, name: str) -> optuna.Study:
    return optuna.load_study(study_name=name, storage=open_storage(url))


def test_four_workers_share_one_study_without_loss_or_duplicates(postgres_url: str) -> None:
    workers = [_worker(postgres_url, "load", 3, "--seed", str(seed)) for seed in range(4)]
    for worker in workers:
        _, stderr = worker.communicate(timeout=COMMAND_TIMEOUT)
        assert worker.returncode == 0, stderr.decode()
    trials = _study(postgres_url, "load").trials
    assert len(trials) == 12
    assert all(trial.state == TrialState.COMPLETE for trial in trials)
    assert sorted(trial.number for trial in trials) == list(range(12))
    parameter_sets = {tuple(sorted(trial.params.items())) for trial in trials}
    assert len(parameter_sets) == 12, "no two workers evaluated the same parameter set"


def test_a_worker_killed_mid_trial_goes_stale_and_the_rest_go_on(
    postgres_url: str, tmp_path: Path
) -> None:
    defaults = tmp_path / "defaults.yaml"
    load_robot("wolfgang").default_params.to_yaml(defaults)
    # The enqueued walk takes seconds, so the victim is inside that trial when it dies.
    victim = _worker(postgres_url, "kill", 5, "--enqueue", str(defaults))
    deadline = time.monotonic() + COMMAND_TIMEOUT
    running: list[optuna.trial.FrozenTrial] = []
    while not running and time.monotonic() < deadline:
        time.sleep(0.2)
        try:
            running = _study(postgres_url, "kill").get_trials(states=(TrialState.RUNNING,))
        except KeyError:
            continue
    assert running, "the victim never started a trial"
    # The whole command dies at once, as when a machine is lost: nothing of it cleans up.
    os.killpg(victim.pid, signal.SIGKILL)
    victim.wait(timeout=COMMAND_TIMEOUT)
    killed = running[0].number

    survivor = _worker(postgres_url, "kill", 3, "--seed", "7")
    _, stderr = survivor.communicate(timeout=COMMAND_TIMEOUT)
    assert survivor.returncode == 0, stderr.decode()
    trials = {trial.number: trial for trial in _study(postgres_url, "kill").trials}
    assert trials[killed].state == TrialState.FAIL
    assert sum(trial.state == TrialState.COMPLETE for trial in trials.values()) >= 3
    assert not [t for t in trials.values() if t.state == TrialState.RUNNING]
