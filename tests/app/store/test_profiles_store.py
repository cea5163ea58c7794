"""The profile store on SQLite and PostgreSQL: versions, names, and no lost update under concurrency."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest
from sqlalchemy.engine import URL
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from app.store import NameTakenError, NotFoundError, RetiredError, StaleVersionError, Store, database_url
from app.store.backup import histories, restore
from app.store.profiles import VERSION_FIELDS, is_name_clash, now, version_record, version_row
from app.store.records import VersionRecord
from app.store.tables import Profile, ProfileVersion, name_key
from tests.live import ROOT


@pytest.fixture
def store(database_url: str) -> Iterator[Store]:
    s = Store(database_url_of(database_url))
    s.migrate()
    yield s
    s.close()


def database_url_of(url: str) -> URL:
    return database_url(url, ROOT / "unused")


def _doc(name: str, **more: Any) -> dict[str, Any]:
    return {"name": name, "safety_factor": 1.5, **more}


def test_a_profile_keeps_every_version(store: Store) -> None:
    made = store.create("Exo A", _doc("Exo A"), "anna")
    assert (made.version, made.retired, made.current.made_by) == (1, False, "anna")
    assert len(made.id) == 36
    assert made.id.count("-") == 4
    changed = store.update(made.id, 1, "Exo A", _doc("Exo A", notes="new strap"), None)
    assert changed.version == 2
    assert changed.current.made_by is None
    assert changed.created_at == made.created_at < changed.updated_at
    retired = store.retire(made.id, 2, "ben")
    assert (retired.version, retired.retired, retired.current.retires) == (3, True, True)
    assert retired.retired_at == retired.updated_at
    versions = store.versions(made.id)
    assert [(v.version, v.made_by, v.retires) for v in versions] == [
        (1, "anna", False),
        (2, None, False),
        (3, "ben", True),
    ]
    assert versions[0].document == _doc("Exo A")
    assert versions[2].document == versions[1].document
    assert store.version(made.id, 1) == versions[0]
    assert store.get(made.id) == retired  # a retired profile is still read


def test_times_are_utc_and_read_back_exactly(store: Store) -> None:
    made = store.create("Exo A", _doc("Exo A"), None)
    read = store.get(made.id)
    assert read.created_at == made.created_at
    assert read.created_at.utcoffset() is not None
    assert read.created_at.utcoffset().total_seconds() == 0  # type: ignore[union-attr]


def test_retired_profiles_are_listed_only_when_asked(store: Store) -> None:
    a = store.create("B exo", _doc("B exo"), None)
    b = store.create("a exo", _doc("a exo"), None)
    store.retire(a.id, None, None)
    assert [p.id for p in store.profiles()] == [b.id]
    assert [p.id for p in store.profiles(include_retired=True)] == [b.id, a.id]  # by name, case aside
    assert store.retire(a.id, None, None).version == 2  # retiring again adds nothing


def test_a_retired_profile_is_not_changed(store: Store) -> None:
    made = store.create("Exo A", _doc("Exo A"), None)
    store.retire(made.id, 1, None)
    with pytest.raises(RetiredError):
        store.update(made.id, 2, "Exo A", _doc("Exo A"), None)
    assert store.get(made.id).version == 2


def test_unknown_profiles_and_versions(store: Store) -> None:
    with pytest.raises(NotFoundError) as missing:
        store.get("nope")
    assert missing.value.version is None
    made = store.create("Exo A", _doc("Exo A"), None)
    with pytest.raises(NotFoundError) as no_version:
        store.version(made.id, 2)
    assert no_version.value.version == 2
    with pytest.raises(NotFoundError):
        store.update("nope", 1, "x", {}, None)
    with pytest.raises(NotFoundError):
        store.versions("nope")


@pytest.mark.parametrize("other", ["Exo A", "exo a", "  EXO   A ", "\uff25\uff58\uff4f \uff21"])
def test_a_live_name_is_unique_as_people_read_it(store: Store, other: str) -> None:
    first = store.create("Exo A", _doc("Exo A"), None)
    with pytest.raises(NameTakenError) as taken:
        store.create(other, _doc(other), None)
    assert taken.value.holder == first.id
    second = store.create("Exo B", _doc("Exo B"), None)
    with pytest.raises(NameTakenError):
        store.update(second.id, 1, other, _doc(other), None)
    assert store.get(second.id).version == 1  # nothing written
    store.update(first.id, 1, "exo a", _doc("exo a"), None)  # its own name, recased, is fine


def test_a_retired_name_may_be_used_again(store: Store) -> None:
    first = store.create("Exo A", _doc("Exo A"), None)
    store.retire(first.id, None, None)
    again = store.create("Exo A", _doc("Exo A"), None)
    assert again.id != first.id


def test_the_database_itself_keeps_live_names_unique(store: Store) -> None:
    """The partial unique index refuses a clash the store's own check never saw (a race)."""
    store.create("Exo A", _doc("Exo A"), None)
    moment = now()
    sneaked = Profile(
        id="x" * 36,
        version=1,
        name="EXO A",
        name_key=name_key("EXO A"),
        retired=False,
        retired_at=None,
        created_at=moment,
        updated_at=moment,
    )
    with pytest.raises(IntegrityError) as clash, Session(store.engine) as session, session.begin():
        session.add(sneaked)
    assert is_name_clash(clash.value)
    retired = Profile(**{**{c: getattr(sneaked, c) for c in ("id", "version", "name", "name_key")}})
    retired.retired, retired.retired_at, retired.created_at, retired.updated_at = True, moment, moment, moment
    with Session(store.engine) as session, session.begin():
        session.add(retired)  # retired: the name may repeat


def test_a_stale_version_is_refused_and_nothing_written(store: Store) -> None:
    made = store.create("Exo A", _doc("Exo A"), None)
    store.update(made.id, 1, "Exo A", _doc("Exo A", notes="first"), None)
    with pytest.raises(StaleVersionError) as stale:
        store.update(made.id, 1, "Exo A", _doc("Exo A", notes="second"), None)
    assert (stale.value.expected, stale.value.current) == (1, 2)
    with pytest.raises(StaleVersionError):
        store.retire(made.id, 1, None)
    assert [v.document.get("notes") for v in store.versions(made.id)] == [None, "first"]


def test_of_writers_racing_from_one_version_exactly_one_wins(store: Store) -> None:
    made = store.create("Exo A", _doc("Exo A"), None)
    start = threading.Barrier(8)

    def write(k: int) -> str:
        start.wait()
        try:
            store.update(made.id, 1, "Exo A", _doc("Exo A", notes=str(k)), f"editor {k}")
        except StaleVersionError:
            return "stale"
        return "won"

    with ThreadPoolExecutor(8) as pool:
        outcomes = list(pool.map(write, range(8)))
    assert sorted(outcomes) == ["stale"] * 7 + ["won"]
    assert [v.version for v in store.versions(made.id)] == [1, 2]


def test_no_update_is_lost_when_writers_retry(store: Store) -> None:
    """Eight writers each make five changes, reading and retrying on a stale version: all 40 land."""
    made = store.create("Exo A", _doc("Exo A", count=0), None)

    def bump(k: int) -> int:
        tries = 0
        for _ in range(5):
            while True:
                tries += 1
                seen = store.get(made.id)
                count = int(seen.current.document["count"]) + 1
                try:
                    store.update(made.id, seen.version, "Exo A", _doc("Exo A", count=count), f"w{k}")
                    break
                except StaleVersionError:
                    continue
        return tries

    with ThreadPoolExecutor(8) as pool:
        list(pool.map(bump, range(8)))
    final = store.get(made.id)
    assert final.version == 41
    assert final.current.document["count"] == 40
    versions = store.versions(made.id)
    assert [v.version for v in versions] == list(range(1, 42))
    assert [v.document["count"] for v in versions] == list(range(41))  # each change built on the last


def test_imports_of_one_backup_racing_add_each_profile_once(store: Store, tmp_path: Path) -> None:
    """Two restores of the same histories at once: each profile is added by one and found by the other."""
    source = Store(database_url_of(f"sqlite:///{tmp_path / 'source.sqlite3'}"))
    for k in range(6):
        made = source.create(f"Exo {k}", _doc(f"Exo {k}"), "anna")
        source.update(made.id, 1, f"Exo {k}", _doc(f"Exo {k}", notes="2"), None)
    items = histories(source)
    start = threading.Barrier(2)

    def run(_: int) -> list[str]:
        start.wait()
        return [done.outcome for done in restore(store, items)]

    with ThreadPoolExecutor(2) as pool:
        first, second = pool.map(run, range(2))
    assert all(sorted(pair) == ["added", "unchanged"] for pair in zip(first, second, strict=True))
    assert [(h.id, len(h.versions)) for h in histories(store)] == [(h.id, 2) for h in items]
    source.close()


def test_a_version_record_and_its_row_have_the_same_names() -> None:
    """version_record and version_row carry a version field by field between record and row."""
    assert set(VERSION_FIELDS) == set(ProfileVersion.__table__.columns.keys())
    record = VersionRecord("an-id", 2, "Exo", {"name": "Exo"}, now(), "anna", retires=True)
    row = version_row(record)
    assert version_record(row) == record
    assert version_record(row).document is not row.document  # the record holds a copy
