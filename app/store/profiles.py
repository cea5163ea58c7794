"""The device profile store: create, change, retire and read profiles, every change a new version.

Nothing is overwritten or deleted. A change is one transaction: the profile row moves from
the version the caller read to the next one by compare-and-set,

    UPDATE profile SET version = v + 1, ... WHERE id = :id AND version = v AND NOT retired

and only if that touched the row is version v + 1 added; otherwise the caller's version
was stale (:class:`StaleVersionError`) and nothing is written. Two writers that read the
same version can therefore never both succeed, on either backend: PostgreSQL holds the
second UPDATE on the row lock until the first commits and then finds the version moved on
(read committed re-checks the WHERE clause); SQLite lets one writer at a time begin
(``BEGIN IMMEDIATE``, :mod:`app.store.engine`). Names are unique among live profiles by a
partial unique index the database keeps (:data:`app.store.tables.LIVE_NAME_INDEX`); a
clash is :class:`NameTakenError`.
"""

from __future__ import annotations

import threading
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import fields
from datetime import UTC, datetime
from typing import Any, Final

from sqlalchemy import CursorResult, Engine, select, update
from sqlalchemy.engine import URL
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from app.store.engine import make_engine, sqlite_file, writer
from app.store.migrate import upgrade
from app.store.records import (
    NameTakenError,
    NotFoundError,
    ProfileRecord,
    RetiredError,
    StaleVersionError,
    VersionRecord,
)
from app.store.tables import LIVE_NAME_INDEX, Profile, ProfileVersion, name_key


def now() -> datetime:
    """Return the current moment, in UTC."""
    return datetime.now(UTC)


#: A version's record and its row share their names: each field of the record is a column of the row.
VERSION_FIELDS: Final = tuple(f.name for f in fields(VersionRecord))


def version_record(row: ProfileVersion) -> VersionRecord:
    """Return a version row as its record (its document a copy)."""
    values = {name: getattr(row, name) for name in VERSION_FIELDS}
    return VersionRecord(**{**values, "document": dict(row.document)})


def version_row(record: VersionRecord) -> ProfileVersion:
    """Return a version's record as the row that stores it."""
    return ProfileVersion(**{name: getattr(record, name) for name in VERSION_FIELDS})


def profile_record(row: Profile, current: ProfileVersion) -> ProfileRecord:
    """Return a profile row and its current version row as the profile's record."""
    return ProfileRecord(
        id=row.id,
        version=row.version,
        created_at=row.created_at,
        updated_at=row.updated_at,
        retired=row.retired,
        retired_at=row.retired_at,
        current=version_record(current),
    )


def is_name_clash(exc: IntegrityError) -> bool:
    """Return True when ``exc`` is the live-name index refusing a name (SQLite or PostgreSQL)."""
    diag = getattr(exc.orig, "diag", None)
    if diag is not None:  # psycopg names the index
        return getattr(diag, "constraint_name", None) == LIVE_NAME_INDEX
    return "profile.name_key" in str(exc.orig)  # SQLite names the column


class Store:
    """Device profiles in the database at ``url``; migrated before first use.

    The application migrates at start-up (:meth:`migrate`); a store used before that (a test
    client that runs no lifespan) migrates on first use.
    """

    def __init__(self, url: URL) -> None:
        self.url = url
        self.engine: Engine = make_engine(url)
        self._writer = writer(self.engine)
        self._ready = False
        self._lock = threading.Lock()

    def migrate(self) -> None:
        """Bring the database to the product's schema, making the SQLite file's folder if missing."""
        with self._lock:
            path = sqlite_file(self.url)
            if path is not None:
                path.parent.mkdir(parents=True, exist_ok=True)
            upgrade(self.engine)
            self._ready = True

    def close(self) -> None:
        """Close the pool's connections."""
        self.engine.dispose()

    def _ensure_migrated(self) -> None:
        if not self._ready:
            with self._lock:
                ready = self._ready
            if not ready:
                self.migrate()

    @contextmanager
    def reading(self, snapshot: bool = False) -> Iterator[Session]:
        """Yield a session in a read transaction.

        ``snapshot``: every query of it sees the database as of its first (PostgreSQL:
        repeatable read; an SQLite read transaction always does), for reads of several
        tables that must agree, such as an export.
        """
        self._ensure_migrated()
        engine = self.engine
        if snapshot and engine.dialect.name == "postgresql":
            engine = engine.execution_options(isolation_level="REPEATABLE READ")
        with Session(engine, expire_on_commit=False) as session, session.begin():
            yield session

    @contextmanager
    def writing(self) -> Iterator[Session]:
        """Yield a session in a write transaction, committed when the block ends without error.

        A live-name clash the index reports (two writers racing for a name) is
        :class:`NameTakenError`.
        """
        self._ensure_migrated()
        try:
            with Session(self._writer, expire_on_commit=False) as session, session.begin():
                yield session
        except IntegrityError as exc:
            if is_name_clash(exc):
                raise NameTakenError("", None) from None
            raise

    # Reading.

    def _current(self, session: Session, profile_id: str) -> tuple[Profile, ProfileVersion]:
        row = session.get(Profile, profile_id)
        if row is None:
            raise NotFoundError(profile_id)
        version = session.get(ProfileVersion, (profile_id, row.version))
        if version is None:  # the foreign key and the transaction make this impossible
            raise RuntimeError(f"profile {profile_id} lacks its version {row.version}")
        return row, version

    def get(self, profile_id: str) -> ProfileRecord:
        """Return the profile ``profile_id`` at its current version, retired or not."""
        with self.reading() as session:
            return profile_record(*self._current(session, profile_id))

    def profiles(self, include_retired: bool = False) -> list[ProfileRecord]:
        """Return the live profiles (and the retired ones, if asked), by name."""
        query = select(Profile, ProfileVersion).join(
            ProfileVersion,
            (ProfileVersion.profile_id == Profile.id) & (ProfileVersion.version == Profile.version),
        )
        if not include_retired:
            query = query.where(Profile.retired.is_(False))
        with self.reading() as session:
            rows = session.execute(query.order_by(Profile.name_key, Profile.id)).all()
            return [profile_record(profile, version) for profile, version in rows]

    def versions(self, profile_id: str) -> list[VersionRecord]:
        """Return every version of ``profile_id``, version 1 first."""
        with self.reading() as session:
            if session.get(Profile, profile_id) is None:
                raise NotFoundError(profile_id)
            query = select(ProfileVersion).where(ProfileVersion.profile_id == profile_id)
            rows = session.scalars(query.order_by(ProfileVersion.version)).all()
            return [version_record(row) for row in rows]

    def version(self, profile_id: str, number: int) -> VersionRecord:
        """Return version ``number`` of ``profile_id``."""
        with self.reading() as session:
            row = session.get(ProfileVersion, (profile_id, number))
            if row is None:
                if session.get(Profile, profile_id) is None:
                    raise NotFoundError(profile_id)
                raise NotFoundError(profile_id, number)
            return version_record(row)

    # Changing.

    def _check_name(self, session: Session, name: str, profile_id: str | None) -> None:
        """Raise NameTakenError when a live profile other than ``profile_id`` has ``name``."""
        query = select(Profile.id).where(Profile.name_key == name_key(name), Profile.retired.is_(False))
        holder = session.scalars(query).first()
        if holder is not None and holder != profile_id:
            raise NameTakenError(name, holder)

    def create(self, name: str, document: dict[str, Any], made_by: str | None) -> ProfileRecord:
        """Return the new profile ``name`` at version 1, holding ``document``."""
        moment = now()
        profile = Profile(
            id=str(uuid.uuid4()),
            version=1,
            name=name,
            name_key=name_key(name),
            retired=False,
            retired_at=None,
            created_at=moment,
            updated_at=moment,
        )
        first = ProfileVersion(
            profile_id=profile.id,
            version=1,
            name=name,
            document=document,
            created_at=moment,
            made_by=made_by,
            retires=False,
        )
        with self.writing() as session:
            self._check_name(session, name, None)
            session.add(profile)
            session.flush()  # the profile row before its version's foreign key
            session.add(first)
        return profile_record(profile, first)

    def _advance(self, session: Session, profile_id: str, expected: int, values: dict[str, Any]) -> Profile:
        """Move ``profile_id`` from version ``expected`` to the next (compare-and-set), or raise why not."""
        moved = session.execute(
            update(Profile)
            .where(Profile.id == profile_id, Profile.version == expected, Profile.retired.is_(False))
            .values(version=expected + 1, **values)
            .execution_options(synchronize_session=False)
        )
        if not isinstance(moved, CursorResult) or moved.rowcount != 1:
            row = session.get(Profile, profile_id)
            if row is None:
                raise NotFoundError(profile_id)
            if row.retired:
                raise RetiredError(profile_id)
            raise StaleVersionError(profile_id, expected, row.version)
        row = session.get(Profile, profile_id, populate_existing=True)
        if row is None:
            raise NotFoundError(profile_id)
        return row

    def update(
        self,
        profile_id: str,
        expected_version: int,
        name: str,
        document: dict[str, Any],
        made_by: str | None,
    ) -> ProfileRecord:
        """Return ``profile_id`` at its new version holding ``document``, made from ``expected_version``.

        Raises StaleVersionError when the profile is no longer at ``expected_version``,
        RetiredError when it is retired, NameTakenError when another live profile is
        called ``name``; nothing is written then.
        """
        moment = now()
        with self.writing() as session:
            self._check_name(session, name, profile_id)
            values = {"name": name, "name_key": name_key(name), "updated_at": moment}
            row = self._advance(session, profile_id, expected_version, values)
            made = ProfileVersion(
                profile_id=profile_id,
                version=row.version,
                name=name,
                document=document,
                created_at=moment,
                made_by=made_by,
                retires=False,
            )
            session.add(made)
        return profile_record(row, made)

    def retire(self, profile_id: str, expected_version: int | None, made_by: str | None) -> ProfileRecord:
        """Return ``profile_id`` retired by a new version, its document unchanged.

        ``expected_version`` (None: whatever is current) guards as in :meth:`update`. A
        profile already retired is returned as it is, with no new version.
        """
        moment = now()
        with self.writing() as session:
            row, current = self._current(session, profile_id)
            if row.retired:
                return profile_record(row, current)
            expected = row.version if expected_version is None else expected_version
            values = {"retired": True, "retired_at": moment, "updated_at": moment}
            row = self._advance(session, profile_id, expected, values)
            made = ProfileVersion(
                profile_id=profile_id,
                version=row.version,
                name=current.name,
                document=dict(current.document),
                created_at=moment,
                made_by=made_by,
                retires=True,
            )
            session.add(made)
        return profile_record(row, made)
