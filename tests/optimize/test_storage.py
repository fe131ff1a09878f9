"""Storages by URL: SQLite transactions that two workers cannot interleave."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import optuna

from qwalk.optimize.storage import open_storage

_POP_ALL = """
import json, sys, optuna
from qwalk.optimize.storage import open_storage
optuna.logging.set_verbosity(optuna.logging.ERROR)
study = optuna.load_study(study_name="race", storage=open_storage(sys.argv[1]))
taken = []
while (trial_id := study._pop_waiting_trial_id()) is not None:
    taken.append(trial_id)
print(json.dumps(taken))
"""


def test_two_workers_never_take_the_same_enqueued_trial_from_sqlite(tmp_path: Path) -> None:
    # Python's sqlite3 began a transaction only at the first write, so both workers could read an
    # enqueued trial as WAITING and both take it: 6 of 100 were taken twice before the fix.
    url = f"sqlite:///{tmp_path}/race.db"
    study = optuna.create_study(study_name="race", storage=open_storage(url))
    for x in range(200):
        study.enqueue_trial({"x": x})
    workers = [
        subprocess.Popen([sys.executable, "-c", _POP_ALL, url], stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    taken = [json.loads(worker.communicate(timeout=120)[0]) for worker in workers]
    assert all(worker.returncode == 0 for worker in workers)
    assert len(taken[0]) + len(taken[1]) == 200
    assert not set(taken[0]) & set(taken[1])
