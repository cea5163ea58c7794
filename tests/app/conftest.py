"""The databases the device profile store is tested on (tests/databases.py), for tests/app."""

from __future__ import annotations

from tests.databases import database_url, postgres_server

__all__ = ["database_url", "postgres_server"]
