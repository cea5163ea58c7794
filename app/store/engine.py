"""The database connection: which URL, and how each backend is set up to keep every write.

``STS_DATABASE_URL`` is any SQLAlchemy URL; without one the store is an SQLite file in
``STS_DATA_DIR`` (:data:`SQLITE_FILE`). A plain ``postgresql://user@host:port/db`` is taken
as written: the bare driver name means psycopg 3, which ships with the product.

SQLite is opened so that an acknowledged write survives the process being killed and the
machine losing power: write-ahead log, ``synchronous=FULL`` (each commit reaches the disk
before it returns), foreign keys enforced, and a busy timeout so that writers in several
workers wait for each other instead of failing. Python's sqlite3 module would begin
transactions itself, late and deferred; it is told not to (``isolation_level = None``) and
the store begins them: ``BEGIN IMMEDIATE`` for a write (the write lock is taken first, so
two writers never both read a version and then race to change it), plain ``BEGIN`` for a
read. This is the recipe of SQLAlchemy's SQLite documentation, "Serializable isolation /
Savepoints / Transactional DDL".
"""

from __future__ import annotations

import sqlite3
import time
from pathlib import Path
from typing import Any, Final

from sqlalchemy import Engine, create_engine, event
from sqlalchemy.engine import URL, Connection, make_url

#: The SQLite file the store keeps in the data folder when no URL is set.
SQLITE_FILE: Final = "sts-torque.sqlite3"
#: How long an SQLite writer waits for another to finish before giving up. [ms]
BUSY_TIMEOUT_MS: Final = 15_000
#: How long a connection waits before it asks again for the write-ahead log (a new file's). [s]
WAL_RETRY_S: Final = 0.01
#: The execution option a write transaction carries (SQLite: BEGIN IMMEDIATE).
WRITE: Final = "sts_write"
#: Driver names taken as psycopg 3: what a PostgreSQL URL says when it names no driver.
PLAIN_POSTGRESQL: Final = ("postgresql", "postgres")


def database_url(url: str | None, data_dir: Path) -> URL:
    """Return the URL the store opens: ``url`` with a bare PostgreSQL mapped to psycopg 3, or the file.

    Without ``url``, the SQLite file :data:`SQLITE_FILE` in ``data_dir`` (made absolute, so
    the working directory may change later).
    """
    if not url:
        return URL.create("sqlite", database=str(data_dir.resolve() / SQLITE_FILE))
    parsed = make_url(url)
    if parsed.drivername in PLAIN_POSTGRESQL:
        parsed = parsed.set(drivername="postgresql+psycopg")
    return parsed


def sqlite_file(url: URL) -> Path | None:
    """Return the file of an SQLite URL (None for other backends and in-memory databases)."""
    if url.get_backend_name() != "sqlite" or url.database in (None, "", ":memory:"):
        return None
    return Path(str(url.database))


def _sqlite_connect(dbapi_connection: Any, _: Any) -> None:
    # Python's sqlite3 begins no transaction of its own; _sqlite_begin does.
    dbapi_connection.isolation_level = None
    cursor = dbapi_connection.cursor()
    cursor.execute(f"PRAGMA busy_timeout = {BUSY_TIMEOUT_MS}")
    _write_ahead_log(cursor)
    for pragma in ("synchronous = FULL", "foreign_keys = ON"):
        cursor.execute(f"PRAGMA {pragma}")
    cursor.close()


def _write_ahead_log(cursor: Any) -> None:
    """Put the database in WAL mode, waiting up to the busy timeout for the lock that takes.

    A new file's switch needs it alone, and SQLite answers "database is locked" at once, without
    the busy timeout's wait, to a connection that asks while another switches (workers starting
    together on a new database: 6 in 60 starts of four failed so). Once the file is in WAL mode
    the pragma only reads it.
    """
    deadline = time.monotonic() + BUSY_TIMEOUT_MS / 1000
    while True:
        try:
            cursor.execute("PRAGMA journal_mode = WAL")
            return
        except sqlite3.OperationalError as exc:
            if "locked" not in str(exc) or time.monotonic() > deadline:
                raise
            time.sleep(WAL_RETRY_S)


def _sqlite_begin(connection: Connection) -> None:
    immediate = connection.get_execution_options().get(WRITE, False)
    connection.exec_driver_sql("BEGIN IMMEDIATE" if immediate else "BEGIN")


def make_engine(url: URL) -> Engine:
    """Return an engine on ``url`` set up as the module docstring says (no connection made yet)."""
    if url.get_backend_name() == "sqlite":
        engine = create_engine(url)
        event.listen(engine, "connect", _sqlite_connect)
        event.listen(engine, "begin", _sqlite_begin)
        return engine
    # A connection the server dropped (a restart) is noticed before use, not by a request.
    return create_engine(url, pool_pre_ping=True)


def writer(engine: Engine) -> Engine:
    """Return ``engine`` for write transactions (same pool; on SQLite they begin IMMEDIATE)."""
    return engine.execution_options(**{WRITE: True})
