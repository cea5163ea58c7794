"""Every device profile with every version out as one file, and such a file back in.

The file is the contract's :class:`~app.contract.profiles.DeviceExport`: a backup that
restores the same ids, versions, times and editors (:mod:`app.store.backup` says what a
restore does with a profile already here). A file that is not an export is told so before
anything in it is read as a profile.
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any, Final

from app.contract.problems import FieldProblem, ProblemError, invalid, parsed_json, validated
from app.contract.profiles import (
    EXPORT_FORMAT,
    EXPORT_FORMAT_VERSION,
    DeviceExport,
    DeviceImportOut,
    DeviceProfileIn,
    ExportedProfile,
    ExportedVersion,
    ImportedOut,
    is_export,
)
from app.service.profiles import document
from app.store import History, Store, VersionRecord
from app.store.backup import histories, restore
from estimator import __version__

NOT_AN_EXPORT: Final = (
    "This file is not an STS Torque device export: an export is the file GET /api/v1/devices/export "
    f'saves, a JSON object that begins {{"format": "{EXPORT_FORMAT}", ...}}. Send that file as it was saved.'
)


def exported(store: Store) -> DeviceExport:
    """Return every profile, retired ones too, with every version."""
    profiles = [
        ExportedProfile(
            id=h.id,
            versions=[
                ExportedVersion(
                    version=v.version,
                    created_at=v.created_at,
                    made_by=v.made_by,
                    retires=v.retires,
                    profile=DeviceProfileIn.model_validate(v.document),
                )
                for v in h.versions
            ],
        )
        for h in histories(store)
    ]
    return DeviceExport(
        format=EXPORT_FORMAT,
        format_version=EXPORT_FORMAT_VERSION,
        exported_at=datetime.now(UTC),
        product_version=__version__,
        profiles=profiles,
    )


def export_filename(moment: datetime) -> str:
    """Return the name an export made at ``moment`` is saved under."""
    return f"sts-torque-devices-{moment.strftime('%Y-%m-%d')}.json"


def _history(profile: ExportedProfile, where: str) -> History:
    versions = []
    for k, v in enumerate(profile.versions):
        try:
            stored = document(v.profile)
        except ProblemError as exc:  # a motor too small: named where it sits in the file
            problems = [
                FieldProblem(field=f"{where}.versions[{k}].profile.{e.field}", message=e.message)
                for e in exc.problem.errors
            ]
            raise ProblemError(invalid(problems)) from None
        versions.append(
            VersionRecord(
                profile_id=profile.id,
                version=v.version,
                name=v.profile.name,
                document=stored,
                created_at=v.created_at,
                made_by=v.made_by,
                retires=v.retires,
            )
        )
    return History(id=profile.id, versions=tuple(versions))


def imported(store: Store, body: bytes) -> DeviceImportOut:
    """Return what restoring the export ``body`` did, profile by profile.

    Raises
    ------
    ProblemError
        422: not JSON, not an export (on ``format``), or an export with a refused field.
    """
    value: Any = parsed_json(body)
    if not is_export(value):
        raise ProblemError(invalid([FieldProblem(field="format", message=NOT_AN_EXPORT)]))
    export = validated(DeviceExport, value)
    items = [_history(p, f"profiles[{k}]") for k, p in enumerate(export.profiles)]
    answer = DeviceImportOut(added=[], unchanged=[], conflicts=[])
    lists = {"added": answer.added, "unchanged": answer.unchanged, "conflict": answer.conflicts}
    for done in restore(store, items):
        lists[done.outcome].append(ImportedOut(id=done.id, name=done.name, detail=done.detail))
    return answer
