"""Alembic's migrations of the store, shipped with the product (:mod:`app.store.migrate` runs them).

A new revision: ``alembic -c app/store/alembic.ini revision -m "what changes"`` from the
checkout (with ``STS_DATABASE_URL`` or ``STS_DATA_DIR`` naming a database at head for
``--autogenerate``), then edit the file in ``versions/``; every revision must run on
SQLite and on PostgreSQL (``tests/app/store/test_migrations.py`` runs them on both).
"""
