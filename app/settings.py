"""Service settings from the environment (prefix ``STS_``), behind a cached dependency.

- ``STS_API_KEYS`` (empty): comma-separated keys; when set, ``/api/*`` needs
  ``Authorization: Bearer <key>``.
- ``STS_CORS_ORIGINS`` (empty): comma-separated origins allowed to call the API from a
  browser; empty turns CORS off.
- ``STS_MAX_BATCH`` (1000): most requests in one ``/api/v1/estimate/batch``.
- ``STS_MAX_BODY_BYTES`` (5000000): largest request body; larger ones get 413.
- ``STS_MAX_UPLOAD_BYTES`` (10000000): largest recording or force-plate file, on the API
  (413) and on the recorded-rise page.
- ``STS_MAX_CSV_BYTES`` (1000000): largest motor list, on the API (413) and the motors page.
- ``STS_BODY_TIMEOUT_S`` (10): time a request body may take to arrive; slower ones get 408.
- ``STS_HEAVY_CONCURRENCY`` (the cores): most heavy requests (simulations, recorded rises,
  large batches, populations) computed at once; ``STS_HEAVY_QUEUE`` (8): most waiting for a
  turn beyond those; any further one gets 503 with ``Retry-After`` (:mod:`app.heavy`).
- ``STS_ACCESS_LOG`` (true): one line per request with method, path, status and duration,
  never a body or a query string.
- ``STS_DATABASE_URL`` (empty): where device profiles are stored, an SQLAlchemy URL
  (``postgresql://user@host:5432/db`` is taken as psycopg 3); empty: the SQLite file
  ``sts-torque.sqlite3`` in ``STS_DATA_DIR`` (``./data``, made when first needed).
  The store is migrated to the product's schema at start-up (:mod:`app.store`).
- ``STS_EDITOR_KEYS`` (empty): comma-separated ``label:key`` (or bare ``key``, labelled
  ``editor 1``, ``editor 2``, ...): who may change device profiles. Empty: changes only
  from the loopback address (:mod:`app.editors`).
- ``STS_SECRET_KEY`` (empty): signs the pages' session cookie (the editor's sign-in and the
  CSRF token), at least 32 characters. Empty: a random one made once and kept in
  ``STS_DATA_DIR/secret-key`` (read by the owner alone), so sessions outlive a restart and
  every worker signs alike (:mod:`app.web.editing`).
- ``STS_HTTPS_ONLY`` (false): the session cookie is sent over HTTPS only (``Secure``); set it
  where the service is served over HTTPS, as it should be wherever editors sign in.

Tests pass a :class:`Settings` to :func:`app.main.create_app` instead of patching the
environment; routes read the app's own through the :func:`app_settings` dependency.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Any

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict
from starlette.requests import Request


class Settings(BaseSettings):
    """What a deployment may configure."""

    model_config = SettingsConfigDict(env_prefix="STS_", extra="ignore", frozen=True)

    api_keys: Annotated[tuple[str, ...], NoDecode] = Field(default=(), repr=False)
    cors_origins: Annotated[tuple[str, ...], NoDecode] = ()
    max_batch: int = Field(default=1000, ge=1, le=100_000)
    max_body_bytes: int = Field(default=5_000_000, ge=1024)
    max_upload_bytes: int = Field(default=10_000_000, ge=1)
    max_csv_bytes: int = Field(default=1_000_000, ge=1)
    body_timeout_s: float = Field(default=10.0, gt=0.0, le=600.0)
    access_log: bool = True
    heavy_concurrency: int = Field(default_factory=lambda: os.cpu_count() or 1, ge=1, le=1024)
    heavy_queue: int = Field(default=8, ge=0, le=10_000)
    database_url: str | None = Field(default=None, repr=False)  # may hold a password
    data_dir: Path = Path("data")
    editor_keys: Annotated[tuple[str, ...], NoDecode] = Field(default=(), repr=False)
    secret_key: str | None = Field(default=None, min_length=32, repr=False)
    https_only: bool = False

    @field_validator("secret_key", mode="before")
    @classmethod
    def _unset_when_empty(cls, value: Any) -> Any:
        return None if isinstance(value, str) and not value.strip() else value

    @field_validator("api_keys", "cors_origins", "editor_keys", mode="before")
    @classmethod
    def _split(cls, value: Any) -> Any:
        if isinstance(value, str):
            return tuple(part.strip() for part in value.split(",") if part.strip())
        return value


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """Return the settings read from the environment once."""
    return Settings()


async def app_settings(request: Request) -> Settings:
    """Return the settings the serving app was created with (async: no worker-thread hop)."""
    settings: Settings = request.app.state.settings
    return settings
