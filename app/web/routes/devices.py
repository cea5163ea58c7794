"""The device profiles' pages: the list, a profile's history and versions, retiring, the backup.

Each route reads what it was sent, makes one call into :mod:`app.service.profiles` (or
:mod:`app.service.device_backup`) and hands the answer to its template. Every change (retire,
restore) is a POST form carrying the session's CSRF token, from an editor the session knows
or, without editor keys, from the server's own machine (:mod:`app.web.editing`). The forms
that make and change a profile are in :mod:`.device_edit`.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Final

from fastapi import APIRouter, Request, Response
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import HTMLResponse, RedirectResponse
from starlette.datastructures import FormData, UploadFile

from app.contract.problems import ProblemError
from app.service import device_backup, profiles
from app.service.files import attachment
from app.store import Store
from app.web import forms, profile_view, words
from app.web.editing import CSRF_FIELD, RefusedError, check_csrf, csrf_token, editing, editor_label
from app.web.templating import page_context, render

router = APIRouter(include_in_schema=False)

#: Where a page's note of what was just done waits for the next page (the session).
DONE: Final = "done"


def store_of(request: Request) -> Store:
    """Return the app's device profile store."""
    store: Store = request.app.state.store
    return store


def context(request: Request, **extra: Any) -> dict[str, Any]:
    """Return what every devices page reads: who edits, the CSRF token, and ``extra``."""
    return page_context(
        request, editing=editing(request), csrf=csrf_token(request), csrf_field=CSRF_FIELD, **extra
    )


@contextmanager
def found(back: str = "/devices") -> Iterator[None]:
    """Turn an unknown profile or version inside the block into the page that says so (404)."""
    try:
        yield
    except ProblemError as exc:
        if exc.problem.status == 404:
            raise RefusedError(404, "not_found", back) from None
        raise


async def posted_form(request: Request, back: str) -> FormData:
    """Return the form a POST sent, once its CSRF token is the session's (403 otherwise)."""
    posted = await request.form()
    try:
        check_csrf(request, posted, back)
    except RefusedError:
        await posted.close()  # an upload sent with it is let go now
        raise
    return posted


def done(request: Request, what: str, name: str, version: int) -> Response:
    """Return the way back to the list, which says what was just done (``what``: created, saved, retired)."""
    request.session[DONE] = {"what": what, "name": name, "version": version}
    return RedirectResponse("/devices", status_code=303)


@router.get("/devices", response_class=HTMLResponse)
def devices_page(request: Request) -> Response:
    """Return the live profiles (the retired too, with ``?retired=1``), backup and restore."""
    show_retired = request.query_params.get("retired") == "1"
    answer = profiles.listed(store_of(request), show_retired)
    note = request.session.pop(DONE, None)
    page = context(
        request, profiles=profile_view.listed(answer.profiles), show_retired=show_retired, note=note
    )
    page.update(restored=None, restore_error=None, form=forms.Form(values={}))
    return render(request, "devices.html", page, {})


@router.get("/devices/{profile_id}/history", response_class=HTMLResponse)
def history_page(request: Request, profile_id: str) -> Response:
    """Return every version of a profile, the newest first, each with what it changed."""
    with found():
        answer = profiles.versions(store_of(request), profile_id)
    page = context(request, profile_id=profile_id, history=profile_view.history(answer.versions))
    return render(request, "device_history.html", page, {})


@router.get("/devices/{profile_id}/versions/{number}", response_class=HTMLResponse)
def version_page(request: Request, profile_id: str, number: str) -> Response:
    """Return one version of a profile, whole (a number that names none: the page saying so, 404)."""
    if not (number.isdigit() and 1 <= int(number) < 2**31):
        raise RefusedError(404, "not_found", f"/devices/{profile_id}/history")
    with found(f"/devices/{profile_id}/history"):
        answer = profiles.version(store_of(request), profile_id, int(number))
    page = context(request, record=answer, rows=profile_view.rows(profile_view.as_profile(answer)))
    return render(request, "device_version.html", page, {})


@router.get("/devices/{profile_id}/retire", response_class=HTMLResponse)
def retire_page(request: Request, profile_id: str) -> Response:
    """Return the question whether to retire the profile, at the version shown."""
    back = f"/devices/{profile_id}/retire"
    editor_label(request, back)
    with found():
        answer = profiles.read(store_of(request), profile_id)
    return render(request, "device_retire.html", context(request, profile=answer, stale=None), {})


@router.post("/devices/{profile_id}/retire", response_class=HTMLResponse)
async def retire(request: Request, profile_id: str) -> Response:
    """Retire the profile at the version the question showed; a later version is shown, not retired."""
    back = f"/devices/{profile_id}/retire"
    posted = await posted_form(request, back)
    label = editor_label(request, back)
    version = str(posted.get("version", ""))
    if_match = profiles.etag(profile_id, int(version)) if version.isdigit() and len(version) < 10 else None
    try:
        with found():
            answer = await run_in_threadpool(profiles.retire, store_of(request), profile_id, if_match, label)
    except ProblemError as exc:
        if exc.problem.status != 412:
            raise
        current = await run_in_threadpool(profiles.read, store_of(request), profile_id)
        response = render(request, "device_retire.html", context(request, profile=current, stale=version), {})
        response.status_code = 409  # as an edit made on a version someone changed since
        return response
    return done(request, "retired", answer.name, answer.version)


@router.get("/devices/backup.json")
def backup(request: Request) -> Response:
    """Return every profile with every version as the export file, to save."""
    answer = device_backup.exported(store_of(request))
    headers = attachment(device_backup.export_filename(answer.exported_at))
    return Response(answer.model_dump_json(indent=2), media_type="application/json", headers=headers)


async def _uploaded(posted: FormData, limit: int) -> bytes | None:
    """Return the uploaded backup's bytes (at most ``limit`` + 1), None when no file was chosen."""
    upload = posted.get("file")
    if not isinstance(upload, UploadFile) or not upload.filename:
        return None
    return await upload.read(limit + 1)


@router.post("/devices/restore", response_class=HTMLResponse)
async def restore(request: Request) -> Response:
    """Restore the uploaded backup and say what was added, already here, and left alone."""
    posted = await posted_form(request, "/devices")
    try:
        editor_label(request)  # who may restore; each version keeps its own editor
        limit = request.app.state.settings.max_body_bytes
        body = await _uploaded(posted, limit)
    finally:
        await posted.close()
    restored, refused = None, None
    if body is None:
        refused = words.restore_refused("no_file")
    elif len(body) > limit:
        refused = words.restore_refused("too_large", limit_mb=limit / 1e6)
    else:
        try:
            restored = await run_in_threadpool(device_backup.imported, store_of(request), body)
        except ProblemError as exc:
            refused = words.restore_refused(
                _restore_refusal(exc), [f"{e.field}: {e.message}" for e in exc.problem.errors]
            )
    answer = profiles.listed(store_of(request))
    page = context(request, profiles=profile_view.listed(answer.profiles), show_retired=False, note=None)
    errors = {"file": refused[0]} if refused else {}
    page.update(restored=restored, restore_error=refused, form=forms.Form(values={}, errors=errors))
    return render(request, "devices.html", page, errors)


def _restore_refusal(exc: ProblemError) -> str:
    """Return why a backup was refused: not JSON, not an export, or damaged."""
    fields = [e.field for e in exc.problem.errors]
    if fields == ["(body)"]:
        return "not_json"
    return "not_a_backup" if fields == ["format"] else "damaged"
