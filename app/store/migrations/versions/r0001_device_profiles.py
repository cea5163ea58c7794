"""Device profiles and their versions (issue 27).

Revision ID: 0001
Revises:
Create Date: 2026-12-22
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0001"
down_revision: str | Sequence[str] | None = None
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

#: Written out rather than imported: a revision stays as it ran, whatever the models become.
LIVE_NAME_INDEX = "uq_profile_live_name_key"


def upgrade() -> None:
    op.create_table(
        "profile",
        sa.Column("id", sa.String(36), nullable=False, comment="A uuid4, never reused."),
        sa.Column("version", sa.Integer(), nullable=False, comment="The current version: the highest one."),
        sa.Column("name", sa.String(100), nullable=False, comment="The current version's name."),
        sa.Column("name_key", sa.String(400), nullable=False, comment="name_key(name)."),
        sa.Column("retired", sa.Boolean(), nullable=False),
        sa.Column("retired_at", sa.DateTime(timezone=True), nullable=True),
        sa.Column(
            "created_at", sa.DateTime(timezone=True), nullable=False, comment="When version 1 was made."
        ),
        sa.Column(
            "updated_at",
            sa.DateTime(timezone=True),
            nullable=False,
            comment="When the current version was made.",
        ),
        sa.CheckConstraint("version >= 1", name=op.f("ck_profile_version_positive")),
        sa.PrimaryKeyConstraint("id", name=op.f("pk_profile")),
    )
    op.create_index(
        LIVE_NAME_INDEX,
        "profile",
        ["name_key"],
        unique=True,
        sqlite_where=sa.text("NOT retired"),
        postgresql_where=sa.text("NOT retired"),
    )
    op.create_table(
        "profile_version",
        sa.Column("profile_id", sa.String(36), nullable=False),
        sa.Column("version", sa.Integer(), nullable=False, comment="1, 2, ... with no gap."),
        sa.Column("name", sa.String(100), nullable=False),
        sa.Column("document", sa.JSON(), nullable=False, comment="The profile as the contract has it."),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.Column(
            "made_by",
            sa.String(100),
            nullable=True,
            comment="The label of the editor key that made it; null without keys.",
        ),
        sa.Column("retires", sa.Boolean(), nullable=False, comment="This version retired it."),
        sa.CheckConstraint("version >= 1", name=op.f("ck_profile_version_version_positive")),
        sa.ForeignKeyConstraint(["profile_id"], ["profile.id"], name=op.f("fk_profile_version_profile_id")),
        sa.PrimaryKeyConstraint("profile_id", "version", name=op.f("pk_profile_version")),
    )


def downgrade() -> None:
    op.drop_table("profile_version")
    op.drop_index(LIVE_NAME_INDEX, table_name="profile")
    op.drop_table("profile")
