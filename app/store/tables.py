"""The store's two tables: a device profile and its versions (the migrations create them).

A profile row says where a profile stands: its current version, its current name (and
that name's key, which the database keeps unique among live profiles), whether it is
retired and when. Every change adds a version row; none is ever updated or deleted, so
the versions are the profile's whole history and the profile row is their summary.
Nothing about a patient is stored here: a profile describes a device.
"""

from __future__ import annotations

import unicodedata
from datetime import UTC, datetime
from typing import Any, Final

from sqlalchemy import (
    JSON,
    Boolean,
    CheckConstraint,
    DateTime,
    ForeignKey,
    Index,
    Integer,
    MetaData,
    String,
    text,
)
from sqlalchemy.engine import Dialect
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column
from sqlalchemy.types import TypeDecorator

#: Longest name and longest editor label. [characters]
NAME_LENGTH: Final = 100
#: A name's key may be longer than the name (casefold turns "ß" into "ss"). [characters]
NAME_KEY_LENGTH: Final = 4 * NAME_LENGTH
#: The partial unique index on live profiles' names: its name is how a clash is recognised.
LIVE_NAME_INDEX: Final = "uq_profile_live_name_key"


def name_key(name: str) -> str:
    """Return what two names share when people would call them the same name.

    Unicode NFKC, case folded, runs of white space as one space: "Clinic  Exo" and
    "clinic exo" are one name. Computed here rather than by the database, so SQLite and
    PostgreSQL agree on every script.
    """
    return " ".join(unicodedata.normalize("NFKC", name).casefold().split())


class UTCDateTime(TypeDecorator[datetime]):
    """A moment in UTC, aware in Python on every backend (SQLite keeps no time zone)."""

    impl = DateTime(timezone=True)
    cache_ok = True

    def process_bind_param(self, value: datetime | None, dialect: Dialect) -> datetime | None:
        return None if value is None else value.astimezone(UTC)

    def process_result_value(self, value: Any, dialect: Dialect) -> datetime | None:
        if value is None:
            return None
        moment: datetime = value
        return moment.replace(tzinfo=UTC) if moment.tzinfo is None else moment.astimezone(UTC)


class Base(DeclarativeBase):
    """The store's tables; constraints named so migrations can refer to them on every backend."""

    metadata = MetaData(
        naming_convention={
            "pk": "pk_%(table_name)s",
            "fk": "fk_%(table_name)s_%(column_0_name)s",
            "ck": "ck_%(table_name)s_%(constraint_name)s",
            "ix": "ix_%(table_name)s_%(column_0_name)s",
            "uq": "uq_%(table_name)s_%(column_0_name)s",
        }
    )


class Profile(Base):
    """One device profile: where its history stands now."""

    __tablename__ = "profile"
    __table_args__ = (
        CheckConstraint("version >= 1", name="version_positive"),
        # Unique among live profiles only: a retired profile's name may be used again.
        Index(
            LIVE_NAME_INDEX,
            "name_key",
            unique=True,
            sqlite_where=text("NOT retired"),
            postgresql_where=text("NOT retired"),
        ),
    )

    id: Mapped[str] = mapped_column(String(36), primary_key=True, comment="A uuid4, never reused.")
    version: Mapped[int] = mapped_column(Integer, comment="The current version: the highest one.")
    name: Mapped[str] = mapped_column(String(NAME_LENGTH), comment="The current version's name.")
    name_key: Mapped[str] = mapped_column(String(NAME_KEY_LENGTH), comment="name_key(name).")
    retired: Mapped[bool] = mapped_column(Boolean, default=False)
    retired_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, comment="When version 1 was made.")
    updated_at: Mapped[datetime] = mapped_column(UTCDateTime, comment="When the current version was made.")


class ProfileVersion(Base):
    """One version of a profile, as it was made; never changed afterwards."""

    __tablename__ = "profile_version"
    __table_args__ = (CheckConstraint("version >= 1", name="version_positive"),)

    profile_id: Mapped[str] = mapped_column(ForeignKey("profile.id"), primary_key=True)
    version: Mapped[int] = mapped_column(Integer, primary_key=True, comment="1, 2, ... with no gap.")
    name: Mapped[str] = mapped_column(String(NAME_LENGTH))
    document: Mapped[dict[str, Any]] = mapped_column(JSON, comment="The profile as the contract has it.")
    created_at: Mapped[datetime] = mapped_column(UTCDateTime)
    made_by: Mapped[str | None] = mapped_column(
        String(NAME_LENGTH), comment="The label of the editor key that made it; null without keys."
    )
    retires: Mapped[bool] = mapped_column(Boolean, default=False, comment="This version retired it.")
