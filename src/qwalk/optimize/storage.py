"""Optuna storages by URL: SQLite, PostgreSQL or MySQL (with heartbeats), or a journal file.

One place decides how a URL becomes a storage, so that the CLI, the workers and the benchmarks
open the same study the same way, and a bad URL is one line naming the problem.
"""

from __future__ import annotations

import time
from pathlib import Path
from urllib.parse import urlparse

import sqlalchemy.exc
from optuna.storages import BaseStorage, JournalStorage, RDBStorage
from optuna.storages.journal import JournalFileBackend
from sqlalchemy import Engine, event

from qwalk.errors import QwalkError

__all__ = ["GRACE_PERIOD", "HEARTBEAT_INTERVAL", "open_storage"]

HEARTBEAT_INTERVAL = 10.0
"""Seconds between a running trial's heartbeats in an RDB storage."""
GRACE_PERIOD = 30.0
"""Seconds without a heartbeat after which a RUNNING trial is failed as stale."""

SQLITE_LOCK_TIMEOUT = 60.0
"""Seconds an SQLite write waits for another worker's lock (pysqlite's default 5 s can expire on a
busy machine, and a heartbeat write that fails ends Optuna's heartbeat thread for that trial)."""

STORAGE_ATTEMPTS = 5
STORAGE_RETRY_SECONDS = 0.5
"""Back-off step between attempts to open a storage whose schema another worker creates."""


def open_storage(
    url: str, *, heartbeat_interval: float = HEARTBEAT_INTERVAL, grace_period: float = GRACE_PERIOD
) -> BaseStorage:
    """An Optuna storage for a URL: an RDB URL (sqlite, postgresql, mysql) or a journal file.

    A journal file is written ``journal:///relative/file.log`` (``journal:////absolute/...``,
    like SQLite URLs) or given as a path ending in
    ``.log`` or ``.journal``. RDB storages get heartbeats so that a killed worker's trial is failed.
    """
    if url.startswith("journal:///") or url.endswith((".log", ".journal")):
        # As in SQLAlchemy's sqlite URLs: three slashes then a relative path, four for absolute.
        path = Path(url.removeprefix("journal:///"))
        if not path.parent.is_dir():
            raise QwalkError(f"journal storage folder does not exist: {path.parent}")
        return JournalStorage(JournalFileBackend(str(path)))
    scheme = urlparse(url).scheme
    dialect = scheme.split("+")[0]
    if dialect not in ("sqlite", "postgresql", "mysql"):
        raise QwalkError(
            f"bad storage URL {url!r}: use sqlite:///FILE.db, postgresql://USER@HOST/DB, "
            "mysql://..., or journal:///FILE.log"
        )
    if dialect == "sqlite":
        db_path = Path(url.removeprefix(f"{scheme}:///"))
        if not url.startswith(f"{scheme}:///") or not db_path.name:
            raise QwalkError(f"bad storage URL {url!r}: an SQLite URL is sqlite:///path/to/file.db")
        db_path.parent.mkdir(parents=True, exist_ok=True)
    return _open_rdb(url, heartbeat_interval=heartbeat_interval, grace_period=grace_period)


def _serialize_sqlite(engine: Engine) -> None:
    """Make every transaction on ``engine`` take SQLite's write lock when it begins.

    Python's sqlite3 module opens a transaction only at the first INSERT/UPDATE, so Optuna's
    read-check-write steps run their read outside it: two workers could both see an enqueued
    trial WAITING and both take it (one then fails to tell it, "Trial#0 has already finished",
    and the study ends a trial short), or both judge the same trial stale. ``BEGIN IMMEDIATE``
    serializes those steps, as ``SELECT ... FOR UPDATE`` does on PostgreSQL; reads wait for a
    writer too, which costs nothing measurable at a few storage calls per trial.
    """

    @event.listens_for(engine, "connect")
    def _no_implicit_transactions(dbapi_connection: object, _record: object) -> None:
        dbapi_connection.isolation_level = None  # type: ignore[attr-defined]

    @event.listens_for(engine, "begin")
    def _begin_immediate(connection: sqlalchemy.Connection) -> None:
        connection.exec_driver_sql("BEGIN IMMEDIATE")

    engine.dispose()  # connections opened while Optuna set up its schema lack the hook


def _open_rdb(url: str, *, heartbeat_interval: float, grace_period: float) -> RDBStorage:
    """Open an RDB storage, retrying while another worker is creating the same tables."""
    engine_kwargs: dict[str, object] = {"pool_pre_ping": True}
    if url.startswith("sqlite"):
        engine_kwargs["connect_args"] = {"timeout": SQLITE_LOCK_TIMEOUT}
    for attempt in range(1, STORAGE_ATTEMPTS + 1):
        try:
            storage = RDBStorage(
                url,
                heartbeat_interval=int(heartbeat_interval),
                grace_period=int(grace_period),
                engine_kwargs=engine_kwargs,
            )
            if url.startswith("sqlite"):
                _serialize_sqlite(storage.engine)
            return storage
        except ImportError as error:
            raise QwalkError(f"storage {url!r} needs a database driver: {error}") from error
        except (sqlalchemy.exc.IntegrityError, sqlalchemy.exc.ProgrammingError) as error:
            # Workers started together on a new database race to create its schema: the loser
            # sees a duplicate key or a duplicate table, and finds the schema there next time.
            failure = error
            time.sleep(STORAGE_RETRY_SECONDS * attempt)
        except sqlalchemy.exc.SQLAlchemyError as error:
            message = str(error).splitlines()[0]
            raise QwalkError(f"cannot open storage {url!r}: {message}") from error
    message = str(failure).splitlines()[0]
    raise QwalkError(f"cannot open storage {url!r}: {message}") from failure
