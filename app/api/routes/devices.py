"""Stored device profiles: create, read, change, retire, and back them up (``/api/v1/devices``).

Reads follow the API-key rule; every change needs an editor (:mod:`app.editors`), checked
before the body is looked at. A change names the version it was made on with ``If-Match``
(the ETag a read answered); see docs/design/contract.md, Devices and their fit.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Any, Final, TypeVar

from fastapi import APIRouter, Depends, Header, Path, Query, Request, Response
from fastapi.types import DecoratedCallable

from app.api.responses import component, problem
from app.contract.profiles import (
    DeviceExport,
    DeviceImportOut,
    DeviceProfileIn,
    DeviceProfileList,
    DeviceProfileOut,
    DeviceProfileVersionOut,
    DeviceProfileVersions,
)
from app.editors import write_label
from app.service import device_backup, profiles
from app.service.files import attachment
from app.store import Store

router = APIRouter(tags=["devices"])


def _store(request: Request) -> Store:
    store: Store = request.app.state.store
    return store


def _editor(request: Request) -> str | None:
    """Return the label the change is recorded under, or refuse it (401, 403)."""
    host = request.client.host if request.client else None
    return write_label(request.headers.get("authorization", ""), host, request.app.state.editors)


async def _raw_body(request: Request) -> bytes:
    return await request.body()


StoreDep = Annotated[Store, Depends(_store)]
#: First among a change's parameters, so that who may change is settled before the body is read.
Editor = Annotated[str | None, Depends(_editor)]
ProfileId = Annotated[str, Path(description="The profile's id (a uuid4).")]
IfMatch = Annotated[
    str | None,
    Header(description="The ETag of the version the change was made on, as its GET answered it."),
]

_ETAG: Final = {"ETag": {"description": "This version's strong validator.", "schema": {"type": "string"}}}
_LOCATION: Final = {
    "Location": {"description": "Where the new profile is read.", "schema": {"type": "string"}}
}
NOT_FOUND: Final = problem("No profile with this id (or no such version of it).")
#: What every change can be refused with beyond a bad field.
WRITE_PROBLEMS: Final[dict[int | str, dict[str, Any]]] = {
    401: problem("Editor keys are set and none was sent (Authorization: Bearer <editor key>)."),
    403: problem("The key is not an editor's, or no editor keys are set and the change came from elsewhere."),
}
CHANGE_PROBLEMS: Final[dict[int | str, dict[str, Any]]] = {
    **WRITE_PROBLEMS,
    404: NOT_FOUND,
    409: problem("Another live profile has this name, or the profile is retired."),
    412: problem("If-Match names a version that is no longer the current one."),
    428: problem("If-Match is missing: send the ETag of the version you read."),
}


Versioned = TypeVar("Versioned", DeviceProfileOut, DeviceProfileVersionOut)


def _versioned(response: Response, answer: Versioned) -> Versioned:
    """Return ``answer``, its version's ETag set in the headers of ``response``."""
    response.headers["ETag"] = profiles.etag(answer.id, answer.version)
    return answer


def _one_profile(
    method: str, summary: str, answered: str, problems: dict[int | str, dict[str, Any]]
) -> Callable[[DecoratedCallable], DecoratedCallable]:
    """Route ``method`` of ``/devices/{profile_id}``: it answers the profile at a version, with its ETag."""
    return router.api_route(
        "/devices/{profile_id}",
        methods=[method],
        response_model=DeviceProfileOut,
        summary=summary,
        responses={200: {"description": answered, "headers": _ETAG}, **problems},
    )


@router.post(
    "/devices",
    status_code=201,
    response_model=DeviceProfileOut,
    summary="Store a new device profile",
    responses={
        201: {"description": "Stored, version 1.", "headers": {**_LOCATION, **_ETAG}},
        **WRITE_PROBLEMS,
        409: problem("Another live profile has this name."),
    },
)
def create_profile(
    made_by: Editor, body: DeviceProfileIn, store: StoreDep, response: Response
) -> DeviceProfileOut:
    """Return the new profile at version 1; its Location and ETag in the headers."""
    answer = profiles.create(store, body, made_by)
    response.headers["Location"] = profiles.location(answer.id)
    return _versioned(response, answer)


@router.get("/devices", response_model=DeviceProfileList, summary="The device profiles")
def list_profiles(
    store: StoreDep,
    retired: Annotated[bool, Query(description="Also list retired profiles.")] = False,
) -> DeviceProfileList:
    """Return the live profiles at their current versions, by name (retired ones too, if asked)."""
    return profiles.listed(store, retired)


@router.get(
    "/devices/export",
    response_model=DeviceExport,
    summary="Every profile with every version, as one file",
    responses={200: {"description": "The backup, as a JSON file to save."}},
)
def export_profiles(store: StoreDep, response: Response) -> DeviceExport:
    """Return every profile, retired ones too, with all its versions: a backup POST /import restores."""
    answer = device_backup.exported(store)
    response.headers.update(attachment(device_backup.export_filename(answer.exported_at)))
    return answer


@router.post(
    "/devices/import",
    response_model=DeviceImportOut,
    summary="Restore profiles from an export",
    openapi_extra={
        "requestBody": {
            "required": True,
            "content": {"application/json": {"schema": component(DeviceExport)}},
        }
    },
    responses=WRITE_PROBLEMS,
)
def import_profiles(
    made_by: Editor, store: StoreDep, body: Annotated[bytes, Depends(_raw_body)]
) -> DeviceImportOut:
    """Return what was added, found already here, and left alone; an existing profile is never overwritten."""
    return device_backup.imported(store, body)


@_one_profile("GET", "A device profile at its current version", "The profile.", {404: NOT_FOUND})
def read_profile(profile_id: ProfileId, store: StoreDep, response: Response) -> DeviceProfileOut:
    """Return the profile at its current version (retired ones too), its ETag in the headers."""
    return _versioned(response, profiles.read(store, profile_id))


@_one_profile("PUT", "Change a device profile: a new version", "Changed: the new version.", CHANGE_PROBLEMS)
def change_profile(
    made_by: Editor,
    profile_id: ProfileId,
    body: DeviceProfileIn,
    store: StoreDep,
    response: Response,
    if_match: IfMatch = None,
) -> DeviceProfileOut:
    """Return the profile at its new version; If-Match must carry the ETag of the current one."""
    return _versioned(response, profiles.change(store, profile_id, if_match, body, made_by))


@_one_profile("DELETE", "Retire a device profile (its versions are kept)", "Retired.", CHANGE_PROBLEMS)
def retire_profile(
    made_by: Editor, profile_id: ProfileId, store: StoreDep, response: Response, if_match: IfMatch = None
) -> DeviceProfileOut:
    """Return the profile retired by a new version; If-Match, if sent, must name the current version."""
    return _versioned(response, profiles.retire(store, profile_id, if_match, made_by))


@router.get(
    "/devices/{profile_id}/versions",
    response_model=DeviceProfileVersions,
    summary="Every version of a device profile",
    responses={404: NOT_FOUND},
)
def list_versions(profile_id: ProfileId, store: StoreDep) -> DeviceProfileVersions:
    """Return every version of the profile, version 1 first."""
    return profiles.versions(store, profile_id)


@router.get(
    "/devices/{profile_id}/versions/{number}",
    response_model=DeviceProfileVersionOut,
    summary="One version of a device profile",
    responses={200: {"description": "That version.", "headers": _ETAG}, 404: NOT_FOUND},
)
def read_version(
    profile_id: ProfileId,
    number: Annotated[int, Path(ge=1, le=2**31 - 1, description="The version: 1, 2, ...")],
    store: StoreDep,
    response: Response,
) -> DeviceProfileVersionOut:
    """Return that version of the profile as it was made."""
    return _versioned(response, profiles.version(store, profile_id, number))
