"""A throw-away PostgreSQL server on a loopback port, for the tests that need a real one.

It uses Debian's `postgresql` package (`.ci/run` installs it when missing). initdb refuses to run
as root, so as root the server runs as the `postgres` system user.
"""

from __future__ import annotations

import glob
import os
import shutil
import socket
import subprocess
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

STARTUP_TIMEOUT = 30.0


def _binary(name: str) -> str:
    found = shutil.which(name) or next(
        iter(sorted(glob.glob(f"/usr/lib/postgresql/*/bin/{name}"))), None
    )
    if found is None:
        raise RuntimeError(f"PostgreSQL's {name} is not installed: apt-get install postgresql")
    return found


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _as_server_user(command: list[str]) -> list[str]:
    return ["runuser", "-u", "postgres", "--", *command] if os.geteuid() == 0 else command


@contextmanager
def postgres_server() -> Iterator[str]:
    """Start a server with trust auth in a new folder; yield a SQLAlchemy URL of database `optuna`.

    The folder is made in the system temp dir (not pytest's, which only root may enter), since
    the server user must reach it.
    """
    folder = Path(tempfile.mkdtemp(prefix="qwalk-postgres-"))
    data, sockets = folder / "data", folder / "sockets"
    sockets.mkdir()
    if os.geteuid() == 0:
        shutil.chown(folder, "postgres")
        shutil.chown(sockets, "postgres")
    port = _free_port()
    _run([_binary("initdb"), "-D", str(data), "-A", "trust", "-U", "postgres"])
    options = f"-h 127.0.0.1 -p {port} -k {sockets} -c max_connections=50 -c fsync=off"
    _run(
        [
            _binary("pg_ctl"),
            "-D",
            str(data),
            "-o",
            options,
            "-l",
            str(folder / "log"),
            "-w",
            "start",
        ]
    )
    try:
        createdb = [_binary("createdb"), "-h", "127.0.0.1", "-p", str(port), "-U", "postgres"]
        deadline = time.monotonic() + STARTUP_TIMEOUT
        while subprocess.run([*createdb, "optuna"], capture_output=True).returncode:
            if time.monotonic() > deadline:
                raise RuntimeError(
                    f"PostgreSQL refused connections: {(folder / 'log').read_text()}"
                )
            time.sleep(0.5)
        yield f"postgresql+psycopg2://postgres@127.0.0.1:{port}/optuna"
    finally:
        subprocess.run(
            _as_server_user([_binary("pg_ctl"), "-D", str(data), "-m", "immediate", "stop"]),
            capture_output=True,
        )
        shutil.rmtree(folder, ignore_errors=True)


def _run(command: list[str]) -> None:
    result = subprocess.run(
        _as_server_user(command), capture_output=True, text=True, timeout=STARTUP_TIMEOUT
    )
    if result.returncode:
        raise RuntimeError(f"{' '.join(command)} failed: {result.stderr.strip()}")
