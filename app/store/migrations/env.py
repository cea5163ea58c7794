"""Alembic's entry: run the migrations on the connection :mod:`app.store.migrate` hands over.

From the command line (``alembic -c app/store/alembic.ini ...``) there is no connection
given: the store's own URL is used, from the settings (``STS_DATABASE_URL`` or the SQLite
file in ``STS_DATA_DIR``).
"""

from __future__ import annotations

from alembic import context
from sqlalchemy import Connection

from app.store.engine import database_url, make_engine, writer
from app.store.tables import Base


def _run(connection: Connection) -> None:
    # SQLite changes a table by copying it ("batch" mode); PostgreSQL alters it in place.
    context.configure(connection=connection, target_metadata=Base.metadata, render_as_batch=True)
    with context.begin_transaction():
        context.run_migrations()


def main() -> None:
    """Migrate the given connection, or the configured database from the command line."""
    given = context.config.attributes.get("connection")
    if given is not None:
        _run(given)
        return
    from app.settings import get_settings  # only here: the store itself never reads settings

    settings = get_settings()
    engine = writer(make_engine(database_url(settings.database_url, settings.data_dir)))
    with engine.connect() as connection:
        _run(connection)
        connection.commit()


main()
