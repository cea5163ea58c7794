"""The forms that make and change a device profile, and the editor's sign-in and sign-out.

``/devices/new`` and ``/devices/{id}/edit`` show the profile form (:mod:`app.web.profile_form`);
a refused value comes back beside its field, as typed. An edit carries the version it was
opened at in a hidden field and is saved with it as ``If-Match``, so a change someone saved
meanwhile is never overwritten: the page says so and shows their version beside the values
typed, which a second submit saves on top of it. Every POST carries the session's CSRF token
and comes from an editor (:mod:`app.web.editing`).
"""

from __future__ import annotations

from typing import Any, Final

from fastapi import APIRouter, Request, Response
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import HTMLResponse, RedirectResponse

from app.contract.problems import ProblemError
from app.contract.profiles import DeviceProfileIn, DeviceProfileOut
from app.i18n import _
from app.service import profiles
from app.web import forms, motor_fields, profile_form, profile_view, words
from app.web.device_form import section_context
from app.web.editing import RefusedError, editor_label, safe_back, sign_in, sign_out
from app.web.form_fields import DEVICE_LABELS
from app.web.routes.devices import context, done, found, posted_form, store_of
from app.web.templating import render

router = APIRouter(include_in_schema=False)

#: The kinds a profile's device may be (a profile is a device: "nothing worn" is not one).
KIND_LABELS: Final = {kind: label for kind, label in DEVICE_LABELS.items() if kind != "none"}
WRONG_KEY: Final = "key"


def _form_page(
    request: Request, form: forms.Form, current: DeviceProfileOut | None, status: int = 200, **extra: Any
) -> Response:
    """Return the profile form showing ``form``: a new profile's, or an edit of ``current``.

    The status is 422 when a value was refused, else ``status``.
    """
    page = context(
        request,
        form=form,
        profile=current,
        joint_motor_fields=motor_fields.MOTOR_FIELDS,
        **section_context(form.values),
    )
    page.update(
        device_labels=KIND_LABELS, stale=None, merged=[], at_version=current.version if current else None
    )
    page.update(extra)
    response = render(request, "device_form.html", page, form.errors)
    if not form.errors:
        response.status_code = status
    return response


@router.get("/devices/new", response_class=HTMLResponse)
def new_page(request: Request) -> Response:
    """Return the empty form of a new profile."""
    editor_label(request, "/devices/new")
    return _form_page(request, profile_form.new_form(), None)


def _refused_name(form: forms.Form, exc: ProblemError) -> bool:
    """Put a name the store refused (a live profile has it) beside its field; False for another refusal."""
    if exc.problem.status == 409 and [e.field for e in exc.problem.errors] == ["name"]:
        form.errors["name"] = _(words.TAKEN).format(name=form.values["name"])
        return True
    return False


@router.post("/devices/new", response_class=HTMLResponse)
async def create(request: Request) -> Response:
    """Store the profile typed in, version 1, or show the form again with what to fix."""
    posted = await posted_form(request, "/devices/new")
    label = editor_label(request, "/devices/new")
    form = profile_form.read(posted)
    profile = profile_form.profile_of(form)
    if profile is None:
        return _form_page(request, form, None)
    try:
        answer = await run_in_threadpool(profiles.create, store_of(request), profile, label)
    except ProblemError as exc:
        if not _refused_name(form, exc):
            raise
        return _form_page(request, form, None)
    return done(request, "created", answer.name, answer.version)


@router.get("/devices/{profile_id}/edit", response_class=HTMLResponse)
def edit_page(request: Request, profile_id: str) -> Response:
    """Return the form showing the profile's current version, which a submit is made on."""
    editor_label(request, f"/devices/{profile_id}/edit")
    with found():
        answer = profiles.read(store_of(request), profile_id)
    if answer.retired:
        raise RefusedError(409, "retired", f"/devices/{profile_id}/history")
    form, merged = profile_form.values_of(profile_view.as_profile(answer))
    if form is None:
        page = context(request, profile=answer, segment=merged[0])
        return render(request, "device_not_editable.html", page, {})
    return _form_page(request, form, answer, merged=merged)


@router.post("/devices/{profile_id}/edit", response_class=HTMLResponse)
async def save(request: Request, profile_id: str) -> Response:
    """Save the form as the profile's next version, if nobody saved one since it was opened."""
    back = f"/devices/{profile_id}/edit"
    posted = await posted_form(request, back)
    label = editor_label(request, back)
    form = profile_form.read(posted)
    typed = str(posted.get("version", ""))
    version = int(typed) if typed.isdigit() and len(typed) < 10 else 0
    profile = profile_form.profile_of(form)
    if profile is not None:
        try:
            answer = await run_in_threadpool(
                profiles.change,
                store_of(request),
                profile_id,
                profiles.etag(profile_id, version),
                profile,
                label,
            )
        except ProblemError as exc:
            return await _not_saved(request, form, version, profile, exc)
        return done(request, "saved", answer.name, answer.version)
    return await _not_saved(request, form, version)


async def _not_saved(
    request: Request,
    form: forms.Form,
    version: int,
    profile: DeviceProfileIn | None = None,
    exc: ProblemError | None = None,
) -> Response:
    """Return the form again, not saved: a value refused (``exc`` None), a name taken, a later version.

    The current version is read to show beside the form (a 404 if it is gone).
    """
    profile_id = request.path_params["profile_id"]
    with found():
        current = await run_in_threadpool(profiles.read, store_of(request), profile_id)
    if profile is None or exc is None or _refused_name(form, exc):
        return _form_page(request, form, current, at_version=version)
    if current.retired:
        raise RefusedError(409, "retired", f"/devices/{profile_id}/history")
    if exc.problem.status != 412:
        raise exc
    theirs = profile_view.rows(profile_view.as_profile(current))
    changes = profile_view.changes(theirs, profile_view.rows(profile))
    stale = {"opened": version, "current": current, "changes": changes}
    return _form_page(request, form, current, status=409, stale=stale)


@router.get("/devices/sign-in", response_class=HTMLResponse)
def sign_in_page(request: Request) -> Response:
    """Return the form that asks for the editor key once, for the session."""
    back = safe_back(request.query_params.get("next"))
    page = context(request, back=back, form=forms.Form(values={}))
    return render(request, "device_sign_in.html", page, {})


@router.post("/devices/sign-in", response_class=HTMLResponse)
async def sign_in_post(request: Request) -> Response:
    """Remember the editor whose key was typed and go back where they came from; a wrong key is refused."""
    posted = await posted_form(request, "/devices/sign-in")
    back = safe_back(str(posted.get("next", "")))
    if sign_in(request, str(posted.get("key", "")).strip()) is None:
        form = forms.Form(values={}, errors={WRONG_KEY: _(words.WRONG_KEY)})
        response = render(request, "device_sign_in.html", context(request, back=back, form=form), form.errors)
        response.status_code = 403
        return response
    return RedirectResponse(back, status_code=303)


@router.get("/devices/sign-out")
def sign_out_page(request: Request) -> Response:
    """Forget the editor signed in and go back to the list.

    A plain link: it only forgets, and the session cookie is SameSite=Strict, so another site
    cannot make a signed-in browser follow it with its session.
    """
    sign_out(request)
    return RedirectResponse("/devices", status_code=303)
