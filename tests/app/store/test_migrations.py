"""Migrations: they build the models' schema on both backends, once, however many workers start."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import inspect
from sqlalchemy.engine import URL

from app.store import Store, database_url
from app.store.engine import make_engine
from app.store.migrate import MIGRATIONS, current, head, upgrade
from app.store.tables import LIVE_NAME_INDEX, Base
from tests.live import ROOT


def test_a_new_database_is_migrated_to_head_and_matches_the_models(database_url: str) -> None:
    engine = make_engine(_url(database_url))
    assert current(engine) is None
    upgrade(engine)
    assert current(engine) == head()
    with engine.connect() as connection:
        differences = compare_metadata(MigrationContext.configure(connection), Base.metadata)
        indexes = {i["name"]: i for i in inspect(connection).get_indexes("profile")}
    assert differences == []
    assert indexes[LIVE_NAME_INDEX]["unique"]
    upgrade(engine)  # at head already: nothing to do
    assert current(engine) == head()
    engine.dispose()


def test_workers_starting_together_migrate_once(database_url: str) -> None:
    stores = [Store(_url(database_url)) for _ in range(4)]
    with ThreadPoolExecutor(4) as pool:
        list(pool.map(lambda s: s.migrate(), stores))
    assert current(stores[0].engine) == head()
    assert stores[0].create("Exo A", {}, None).version == 1
    for s in stores:
        s.close()


def test_workers_starting_together_on_new_sqlite_files_all_start(tmp_path: Path) -> None:
    """Four workers opening a new file at once: each waits for the one switching it to WAL.

    SQLite refuses that switch at once, without the busy timeout, to a second connection;
    before the store waited for it, some 1 start in 10 of four failed "database is locked".
    """
    for n in range(100):
        stores = [Store(database_url(None, tmp_path / str(n))) for _ in range(4)]
        with ThreadPoolExecutor(4) as pool:
            list(pool.map(lambda s: s.migrate(), stores))
        assert current(stores[0].engine) == head()
        for s in stores:
            s.close()


def test_the_default_database_is_a_file_in_the_data_folder_made_when_needed(tmp_path: Path) -> None:
    folder = tmp_path / "not" / "yet"
    store = Store(database_url(None, folder))
    assert not folder.exists()  # nothing is made before the store is used
    store.migrate()
    assert (folder / "sts-torque.sqlite3").is_file()
    store.close()


def test_the_migrations_ship_in_the_wheel() -> None:
    """A non-editable install has env.py, every revision and the template alembic reads.

    .py files ship with their package (setuptools finds ``app.*``, namespace packages
    included); anything else must be package data.
    """
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    data = config.get("package-data", {}).get("app.store.migrations", [])
    shipped = [p for p in MIGRATIONS.rglob("*") if p.is_file() and "__pycache__" not in p.parts]
    others = [p.relative_to(MIGRATIONS).as_posix() for p in shipped if p.suffix != ".py"]
    assert others == ["script.py.mako"]
    assert others == data
    packages = [p.parent for p in shipped if p.suffix == ".py"]
    assert all((folder / "__init__.py").exists() for folder in packages)
    assert (MIGRATIONS / "env.py").exists()
    assert list((MIGRATIONS / "versions").glob("r0001_*.py"))


def test_the_developers_alembic_command_reads_the_store(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "alembic", "-c", "app/store/alembic.ini", "upgrade", "head"],
        cwd=ROOT,
        env={"STS_DATA_DIR": str(tmp_path), "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert current(make_engine(database_url(None, tmp_path))) == head()


def _url(url: str) -> URL:
    return database_url(url, ROOT / "unused")
