"""The two databases the store runs on, for tests: an SQLite file and a PostgreSQL server of their own.

The PostgreSQL server is started by the test run and stopped at its end: ``initdb`` into a
temporary folder, ``pg_ctl start`` on a free port of 127.0.0.1 with its socket in that
folder, each test a database of its own. Debian keeps the programs under
``/usr/lib/postgresql/<version>/bin`` (``make unit`` installs its ``postgresql`` package
where they are missing). PostgreSQL refuses to run as root, so as root it runs as the
``postgres`` user (``runuser``), its folder handed to that user. Without PostgreSQL the
tests that need it are skipped on a laptop, and fail in CI (``CI`` set), as the optional
engines are (tests/conftest.py).
"""

from __future__ import annotations

import itertools
import os
import pwd
import shutil
import subprocess
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import psycopg
import pytest

from tests.live import free_port

#: Where Debian installs each PostgreSQL version's programs.
DEBIAN_GLOB = "/usr/lib/postgresql/*/bin"
#: The role and the maintenance database the tests connect with.
ROLE = "sts"
BACKENDS = ("sqlite", "postgresql")


def _version(folder: Path) -> tuple[int, ...]:
    return tuple(int(part) for part in folder.parent.name.split(".") if part.isdigit())


def postgres_bin() -> Path | None:
    """Return the folder of ``initdb`` and ``pg_ctl``: Debian's newest, else the PATH's; None if neither."""
    debian = sorted(
        (p for p in Path("/").glob(DEBIAN_GLOB.lstrip("/")) if (p / "pg_ctl").exists()), key=_version
    )
    if debian:
        return debian[-1]
    found = shutil.which("pg_ctl")
    if found and (Path(found).resolve().parent / "initdb").exists():
        return Path(found).resolve().parent
    return None


@dataclass
class PostgresServer:
    """A running server: its port, and a counter naming each test's database."""

    port: int
    folder: Path
    counter: itertools.count[int]

    def url(self, database: str) -> str:
        """Return the plain ``postgresql://`` URL of ``database`` (the store maps it to psycopg 3)."""
        return f"postgresql://{ROLE}@127.0.0.1:{self.port}/{database}"

    def new_database(self) -> str:
        """Create an empty database and return its URL."""
        name = f"test_{next(self.counter)}"
        with psycopg.connect(
            f"host=127.0.0.1 port={self.port} user={ROLE} dbname=postgres", autocommit=True
        ) as c:
            c.execute(f"CREATE DATABASE {name}")
        return self.url(name)


def _as_owner(command: list[str]) -> list[str]:
    """Return ``command`` run as ``postgres`` when this process is root, as it is otherwise."""
    return ["runuser", "-u", "postgres", "--", *command] if os.geteuid() == 0 else command


def _run(command: list[str], folder: Path) -> None:
    """Run ``command`` as the server's owner; on failure, fail with what it and the server's log said."""
    done = subprocess.run(_as_owner(command), capture_output=True, cwd=folder, check=False)
    if done.returncode != 0:
        log = folder / "log"
        said = done.stderr.decode(errors="replace") + (
            log.read_text(errors="replace") if log.exists() else ""
        )
        raise RuntimeError(f"{command[0]} failed ({done.returncode}): {said}")


def _start(programs: Path) -> PostgresServer:
    folder = Path(tempfile.mkdtemp(prefix="sts-postgres-"))
    if os.geteuid() == 0:
        owner = pwd.getpwnam("postgres")
        os.chown(folder, owner.pw_uid, owner.pw_gid)
    data, port = folder / "data", free_port()
    _run(
        [str(programs / "initdb"), "-D", str(data), "-U", ROLE, "-A", "trust", "-E", "UTF8", "--no-sync"],
        folder,
    )
    # fsync off: the tests kill the service, never this server, so nothing is lost by it.
    options = f"-p {port} -k {folder} -c listen_addresses=127.0.0.1 -c fsync=off"
    _run(
        [str(programs / "pg_ctl"), "-D", str(data), "-o", options, "-l", str(folder / "log"), "-w", "start"],
        folder,
    )
    return PostgresServer(port=port, folder=folder, counter=itertools.count(1))


def _stop(programs: Path, server: PostgresServer) -> None:
    subprocess.run(
        _as_owner([str(programs / "pg_ctl"), "-D", str(server.folder / "data"), "-m", "immediate", "stop"]),
        capture_output=True,
        check=False,
    )
    shutil.rmtree(server.folder, ignore_errors=True)


@pytest.fixture(scope="session")
def postgres_server() -> Iterator[PostgresServer]:
    """A PostgreSQL server for this test run, stopped and removed at its end."""
    programs = postgres_bin()
    if programs is None:
        words = f"PostgreSQL is not installed (no pg_ctl under {DEBIAN_GLOB} or on PATH)"
        if os.environ.get("CI"):
            pytest.fail(f"CI must run every test: {words}")
        pytest.skip(words)
    server = _start(programs)
    try:
        yield server
    finally:
        _stop(programs, server)


def fresh_database(request: pytest.FixtureRequest, backend: str, folder: Path) -> str:
    """Return the URL of an empty database on ``backend``: a file in ``folder``, or a new PostgreSQL one."""
    if backend == "sqlite":
        return f"sqlite:///{folder / 'profiles.sqlite3'}"
    server: PostgresServer = request.getfixturevalue("postgres_server")
    return server.new_database()


@pytest.fixture(params=BACKENDS)
def database_url(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    """An empty database's URL, for one test: an SQLite file in its folder, or a new PostgreSQL database."""
    return fresh_database(request, request.param, tmp_path)
