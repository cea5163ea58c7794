"""What the store hands out, and the refusals it raises: plain values, no database objects.

A caller (the API, the pages, the fit) never holds a session or a row: it gets frozen
records, and a refusal it can turn into its own words.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import datetime
from typing import Any


@dataclass(frozen=True)
class VersionRecord:
    """One version of a profile, as it was made.

    ``document`` is the profile as the contract has it (name, device, actuators, ...);
    ``made_by`` the label of the editor key that made it (None: made without keys);
    ``retires`` is true for the version that retired the profile (its document unchanged).
    """

    profile_id: str
    version: int
    name: str
    document: dict[str, Any] = field(repr=False)
    created_at: datetime
    made_by: str | None
    retires: bool


@dataclass(frozen=True)
class ProfileRecord:
    """A profile where it stands now: its current version and when it began and last changed."""

    id: str
    version: int
    created_at: datetime
    updated_at: datetime
    retired: bool
    retired_at: datetime | None
    current: VersionRecord


@dataclass(frozen=True)
class History:
    """A profile's whole history, version 1 first: what an export holds and an import restores."""

    id: str
    versions: tuple[VersionRecord, ...]


@dataclass(frozen=True)
class Restored:
    """What an import did with one profile: ``outcome`` is "added", "unchanged" or "conflict"."""

    id: str
    name: str
    outcome: str
    detail: str


class StoreError(Exception):
    """A change the store refused; nothing was written."""


class NotFoundError(StoreError):
    """No profile with this id (or no such version of it)."""

    def __init__(self, profile_id: str, version: int | None = None) -> None:
        super().__init__(profile_id if version is None else f"{profile_id} version {version}")
        self.profile_id, self.version = profile_id, version


class StaleVersionError(StoreError):
    """The change was based on a version that is no longer the current one."""

    def __init__(self, profile_id: str, expected: int, current: int) -> None:
        super().__init__(f"{profile_id} is at version {current}, not {expected}")
        self.profile_id, self.expected, self.current = profile_id, expected, current


class NameTakenError(StoreError):
    """Another live profile has this name (``holder``: its id, None when a race hid it)."""

    def __init__(self, name: str, holder: str | None) -> None:
        super().__init__(name)
        self.name, self.holder = name, holder


class RetiredError(StoreError):
    """The profile is retired: it is kept, and read, but no longer changed."""

    def __init__(self, profile_id: str) -> None:
        super().__init__(profile_id)
        self.profile_id = profile_id
