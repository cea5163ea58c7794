"""Stored device profiles: the database, its migrations, and every change kept as a version.

SQLAlchemy 2 over SQLite (the default, a file in ``STS_DATA_DIR``) or PostgreSQL
(``STS_DATABASE_URL``); Alembic migrations shipped in the package and run at start-up
(:mod:`app.store.migrate`). Only device profiles are stored, never anything about a
patient. Callers use :class:`Store` and the records and refusals of
:mod:`app.store.records`; :mod:`app.store.backup` exports and restores whole histories.
"""

from __future__ import annotations

from app.store.engine import database_url
from app.store.profiles import Store
from app.store.records import (
    History,
    NameTakenError,
    NotFoundError,
    ProfileRecord,
    Restored,
    RetiredError,
    StaleVersionError,
    StoreError,
    VersionRecord,
)

__all__ = [
    "History",
    "NameTakenError",
    "NotFoundError",
    "ProfileRecord",
    "Restored",
    "RetiredError",
    "StaleVersionError",
    "Store",
    "StoreError",
    "VersionRecord",
    "database_url",
]
