"""Every profile with its whole history out of the store, and such histories back in.

An export is a backup: restoring it into an empty store gives the same profiles, versions,
times and editors. Restoring is idempotent and never overwrites: a profile absent here is
added with its history; one here with the very same history is left as it is; one here
whose history differs is reported and left alone, as is one whose live name another live
profile here already has. Each profile is restored in a savepoint of its own, so one that
cannot be added does not undo the others.
"""

from __future__ import annotations

from sqlalchemy import select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from app.store.profiles import Store, is_name_clash, version_record, version_row
from app.store.records import History, Restored, VersionRecord
from app.store.tables import Profile, ProfileVersion, name_key


def histories(store: Store) -> list[History]:
    """Return every profile, retired ones too, each with all its versions, oldest profile first."""
    with store.reading(snapshot=True) as session:
        profiles = session.scalars(select(Profile).order_by(Profile.created_at, Profile.id)).all()
        rows = session.scalars(select(ProfileVersion).order_by(ProfileVersion.version)).all()
        by_profile: dict[str, list[VersionRecord]] = {p.id: [] for p in profiles}
        for row in rows:
            by_profile[row.profile_id].append(version_record(row))
        return [History(id=p.id, versions=tuple(by_profile[p.id])) for p in profiles]


def _same(here: list[VersionRecord], there: tuple[VersionRecord, ...]) -> bool:
    def key(v: VersionRecord) -> tuple[object, ...]:
        return (v.version, v.name, v.document, v.created_at, v.made_by, v.retires)

    return [key(v) for v in here] == [key(v) for v in there]


def _add(session: Session, history: History) -> None:
    first, last = history.versions[0], history.versions[-1]
    session.add(
        Profile(
            id=history.id,
            version=last.version,
            name=last.name,
            name_key=name_key(last.name),
            retired=last.retires,
            retired_at=last.created_at if last.retires else None,
            created_at=first.created_at,
            updated_at=last.created_at,
        )
    )
    session.flush()
    session.add_all(version_row(v) for v in history.versions)
    session.flush()


def _compared(session: Session, history: History) -> Restored:
    """Return what restoring ``history`` over the profile here with its id comes to: nothing."""
    last = history.versions[-1]
    query = select(ProfileVersion).where(ProfileVersion.profile_id == history.id)
    here = [version_record(r) for r in session.scalars(query.order_by(ProfileVersion.version))]
    if _same(here, history.versions):
        return Restored(history.id, last.name, "unchanged", "already here with the same history")
    return Restored(
        history.id,
        last.name,
        "conflict",
        f"a profile with this id is here with another history (here {len(here)} versions, "
        f"in the file {len(history.versions)}); it was left as it is",
    )


def _restore_one(session: Session, history: History) -> Restored:
    last = history.versions[-1]
    if session.get(Profile, history.id) is not None:
        return _compared(session, history)
    if not last.retires:
        taken = select(Profile.id).where(Profile.name_key == name_key(last.name), Profile.retired.is_(False))
        holder = session.scalars(taken).first()
        if holder is not None:
            return Restored(
                history.id, last.name, "conflict", f"the live profile {holder} here has this name; not added"
            )
    try:
        with session.begin_nested():
            _add(session, history)
    except IntegrityError as exc:
        if is_name_clash(exc):
            return Restored(history.id, last.name, "conflict", "a live profile here took its name; not added")
        # Another import added this profile meanwhile (PostgreSQL: its insert waited for that one).
        if session.get(Profile, history.id, populate_existing=True) is None:
            raise
        return _compared(session, history)
    return Restored(history.id, last.name, "added", f"added with its {len(history.versions)} versions")


def restore(store: Store, items: list[History]) -> list[Restored]:
    """Return what was done with each of ``items``, restored as the module docstring says.

    Each history must be complete and in order (versions 1..n, only the last retiring):
    the contract checks a file before it reaches the store.
    """
    with store.writing() as session:
        return [_restore_one(session, history) for history in items]
