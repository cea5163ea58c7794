"""Bring a database to the newest schema: run at start-up, so upgrading the product upgrades it.

The migrations ship inside the package (``app/store/migrations``), so an installed product
finds them wherever it is installed. Several workers start at once and each migrates: all
of it runs in one transaction that first takes a lock, so the first worker migrates and
the others, once it has committed, find the database at head and do nothing. On SQLite
the lock is the write lock (``BEGIN IMMEDIATE``; its DDL is transactional); on PostgreSQL a
transaction-scoped advisory lock, its DDL transactional too. A failed migration leaves the
database as it was.
"""

from __future__ import annotations

from pathlib import Path
from typing import Final

from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory
from sqlalchemy import Engine, text

from app.store.engine import writer

MIGRATIONS: Final = Path(__file__).with_name("migrations")
#: The advisory lock PostgreSQL migrations take: any fixed number the product alone uses.
MIGRATION_LOCK: Final = 0x5754_0027


def _config() -> Config:
    config = Config()
    config.set_main_option("script_location", str(MIGRATIONS))
    return config


def head() -> str:
    """Return the newest revision the product ships."""
    revision = ScriptDirectory.from_config(_config()).get_current_head()
    if revision is None:
        raise RuntimeError(f"no migrations in {MIGRATIONS}")
    return revision


def current(engine: Engine) -> str | None:
    """Return the revision ``engine``'s database is at (None: never migrated)."""
    with engine.connect() as connection:
        return MigrationContext.configure(connection).get_current_revision()


def upgrade(engine: Engine) -> None:
    """Migrate ``engine``'s database to :func:`head`, once whatever the number of workers."""
    config = _config()
    with writer(engine).connect() as connection, connection.begin():
        if connection.dialect.name == "postgresql":
            connection.execute(text("SELECT pg_advisory_xact_lock(:key)"), {"key": MIGRATION_LOCK})
        config.attributes["connection"] = connection
        command.upgrade(config, "head")
