"""Device profiles between the contract and the store, for the API now and the pages and the fit later.

Each function takes the :class:`~app.store.Store` and contract values, and answers
contract values; a refusal of the store becomes its problem here, naming its field (the
name taken: ``name``; a stale or missing ``If-Match``: that header), so no route catches
one. Versions are guarded by ETags (:func:`etag`): a strong validator made of the
profile's id and version, which change together with every change.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Final

from app.contract.problems import FieldProblem, Problem, ProblemError, http_problem, invalid
from app.contract.profiles import (
    UUID4_PATTERN,
    DeviceProfileIn,
    DeviceProfileList,
    DeviceProfileOut,
    DeviceProfileVersionOut,
    DeviceProfileVersions,
    too_small,
)
from app.i18n import gettext
from app.store import (
    NameTakenError,
    NotFoundError,
    ProfileRecord,
    RetiredError,
    StaleVersionError,
    Store,
    VersionRecord,
)

IF_MATCH: Final = "If-Match"
NAME_TAKEN_TYPE: Final = "urn:sts-torque:problem:name-taken"
#: Where a profile lives in the API (its Location).
DEVICES_PATH: Final = "/api/v1/devices"
_UUID4: Final = re.compile(UUID4_PATTERN)


def etag(profile_id: str, version: int) -> str:
    """Return the strong ETag of ``profile_id`` at ``version``: ``"<id>.<version>"``."""
    return f'"{profile_id}.{version}"'


def location(profile_id: str) -> str:
    """Return the path a profile is read at."""
    return f"{DEVICES_PATH}/{profile_id}"


def _not_found(profile_id: str, version: int | None = None) -> ProblemError:
    if version is None:
        words = gettext("No device profile has the id {id}: GET {path} lists them.").format(
            id=repr(profile_id), path=DEVICES_PATH
        )
        return ProblemError(_named(http_problem(404, words), "id", words))
    words = gettext("Device profile {id} has no version {version}: GET {path}/versions.").format(
        id=profile_id, version=version, path=location(profile_id)
    )
    return ProblemError(_named(http_problem(404, words), "version", words))


def _named(problem: Problem, field: str, message: str) -> Problem:
    problem.errors = [FieldProblem(field=field, message=message)]
    return problem


def known_id(profile_id: str) -> str:
    """Return ``profile_id`` if it can be a profile's id (a uuid4); 404 otherwise, unasked of the store."""
    if not _UUID4.match(profile_id):
        raise _not_found(profile_id)
    return profile_id


@contextmanager
def _refusals(name: str | None = None) -> Iterator[None]:
    """Turn the store's refusals inside the block into problems naming their fields."""
    try:
        yield
    except NotFoundError as exc:
        raise _not_found(exc.profile_id, exc.version) from None
    except NameTakenError as exc:
        if exc.holder:
            words = gettext(
                "name: another live device profile (profile {holder}) is called {name}; choose another name"
            )
        else:
            words = gettext("name: another live device profile is called {name}; choose another name")
        words = words.format(holder=exc.holder, name=repr(name))
        raise ProblemError(
            Problem(
                type=NAME_TAKEN_TYPE,
                title="Another live device profile has this name",
                status=409,
                detail=gettext("Choose another name: {name} is taken.").format(name=repr(name)),
                errors=[FieldProblem(field="name", message=words)],
            )
        ) from None
    except RetiredError as exc:
        words = gettext("Device profile {id} is retired: it is kept as it was and not changed.").format(
            id=exc.profile_id
        )
        raise ProblemError(_named(http_problem(409, words), "id", words)) from None
    except StaleVersionError as exc:
        words = gettext(
            "This device profile changed since you read it: it is at version {current}, your "
            "If-Match names version {expected}. GET it again, make your change on that version "
            "and send it with its ETag."
        ).format(current=exc.current, expected=exc.expected)
        raise ProblemError(
            _named(http_problem(412, words), IF_MATCH, words), {"ETag": etag(exc.profile_id, exc.current)}
        ) from None


def expected_version(if_match: str | None, profile_id: str, required: bool = True) -> int | None:
    """Return the version ``If-Match`` names for ``profile_id`` (None when absent and not ``required``).

    Raises
    ------
    ProblemError
        428 when it is absent (or ``*``) and ``required``; 412 when it names no version of
        this profile (a weak tag never matches: If-Match compares strongly, RFC 9110 13.1.1).
    """
    tags = [tag.strip() for tag in (if_match or "").split(",") if tag.strip()]
    if not tags or tags == ["*"]:
        if not required:
            return None
        words = gettext(
            "Changing a device profile needs If-Match with the ETag of the version you read: GET "
            "{path} and send its ETag back, so that a change someone made "
            "meanwhile is never overwritten."
        ).format(path=location(profile_id))
        raise ProblemError(_named(http_problem(428, words), IF_MATCH, words))
    for tag in tags:
        inner = tag[1:-1] if len(tag) >= 2 and tag[0] == tag[-1] == '"' else ""
        owner, _, number = inner.rpartition(".")
        if owner == profile_id and number.isdigit() and len(number) < 10:
            return int(number)
    words = gettext(
        "If-Match names no version of device profile {id}: send the ETag its GET answered."
    ).format(id=profile_id)
    raise ProblemError(_named(http_problem(412, words), IF_MATCH, words))


def _made(version: VersionRecord) -> dict[str, Any]:
    """Return what both answers show of ``version``: who made it, and the profile it holds."""
    profile = DeviceProfileIn.model_validate(version.document)
    return {
        "made_by": version.made_by,
        "name": profile.name,
        "device": profile.device,
        "actuators": profile.actuators,
        "safety_factor": profile.safety_factor,
        "notes": profile.notes,
    }


def profile_out(record: ProfileRecord) -> DeviceProfileOut:
    """Return a stored profile as the contract answers it."""
    return DeviceProfileOut(
        id=record.id,
        version=record.version,
        created_at=record.created_at,
        updated_at=record.updated_at,
        retired=record.retired,
        retired_at=record.retired_at,
        **_made(record.current),
    )


def version_out(record: VersionRecord) -> DeviceProfileVersionOut:
    """Return a stored version as the contract answers it."""
    return DeviceProfileVersionOut(
        id=record.profile_id,
        version=record.version,
        created_at=record.created_at,
        retires=record.retires,
        **_made(record),
    )


def document(profile: DeviceProfileIn) -> dict[str, Any]:
    """Return ``profile`` as the store keeps it (JSON values); refuses motors too small to be actuators."""
    problems = too_small(profile)
    if problems:
        raise ProblemError(invalid(problems))
    return profile.model_dump(mode="json")


def create(store: Store, profile: DeviceProfileIn, made_by: str | None) -> DeviceProfileOut:
    """Return the new profile, version 1."""
    stored = document(profile)
    with _refusals(name=profile.name):
        return profile_out(store.create(profile.name, stored, made_by))


def change(
    store: Store, profile_id: str, if_match: str | None, profile: DeviceProfileIn, made_by: str | None
) -> DeviceProfileOut:
    """Return ``profile_id`` at its new version holding ``profile``, if ``If-Match`` names the current one."""
    expected = expected_version(if_match, known_id(profile_id), required=True)
    stored = document(profile)
    with _refusals(profile.name):
        return profile_out(store.update(profile_id, expected or 0, profile.name, stored, made_by))


def retire(store: Store, profile_id: str, if_match: str | None, made_by: str | None) -> DeviceProfileOut:
    """Return ``profile_id`` retired (by a new version; its versions kept). ``If-Match`` guards if given."""
    expected = expected_version(if_match, known_id(profile_id), required=False)
    with _refusals():
        return profile_out(store.retire(profile_id, expected, made_by))


def read(store: Store, profile_id: str) -> DeviceProfileOut:
    """Return ``profile_id`` at its current version, retired or not."""
    known_id(profile_id)
    with _refusals():
        return profile_out(store.get(profile_id))


def listed(store: Store, include_retired: bool = False) -> DeviceProfileList:
    """Return the live profiles (and the retired ones, if asked), by name."""
    return DeviceProfileList(profiles=[profile_out(p) for p in store.profiles(include_retired)])


def versions(store: Store, profile_id: str) -> DeviceProfileVersions:
    """Return every version of ``profile_id``, version 1 first."""
    known_id(profile_id)
    with _refusals():
        return DeviceProfileVersions(
            id=profile_id, versions=[version_out(v) for v in store.versions(profile_id)]
        )


def version(store: Store, profile_id: str, number: int) -> DeviceProfileVersionOut:
    """Return version ``number`` of ``profile_id``."""
    known_id(profile_id)
    with _refusals():
        return version_out(store.version(profile_id, number))


def profile_in(store: Store, profile_id: str) -> tuple[DeviceProfileOut, DeviceProfileIn]:
    """Return ``profile_id`` at its current version as answered and as the contract takes it.

    The fit (``POST /api/v1/devices/{id}/fit``) starts here: the device to wear is
    ``[1].device``, the actuators per joint ``[1].actuators``, the version ``[0].version``.
    """
    known_id(profile_id)
    with _refusals():
        record = store.get(profile_id)
    return profile_out(record), DeviceProfileIn.model_validate(record.current.document)
