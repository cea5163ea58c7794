"""Changing device profiles from the pages: the session cookie, the editor signed in, the CSRF token.

The pages take changes by the API's rule (:mod:`app.editors`, :func:`~app.editors.label_for`):
with editor keys set every change needs one, with none set changes come from the server's own
machine only. A browser's form sends no ``Authorization`` header, so the editor types the key
once ("sign in as editor") and the session remembers who signed in:

- The session is Starlette's ``SessionMiddleware``: a cookie signed with the service's secret
  (itsdangerous), HttpOnly (no script reads it), SameSite=Strict (never sent with a request
  another site starts), ``Secure`` where ``STS_HTTPS_ONLY`` is set, for at most
  :data:`SESSION_MAX_AGE_S`. It is signed, not encrypted, so it does not hold the key itself
  but its fingerprint (an HMAC of the key under the secret); each change looks up the editor
  whose key has that fingerprint, every key compared in constant time. A key taken out of
  ``STS_EDITOR_KEYS`` signs its sessions out.
- The secret is ``STS_SECRET_KEY`` or, unset, one made at random once and kept in
  ``STS_DATA_DIR/secret-key`` with 0600 permissions, so sessions outlive a restart and every
  worker signs alike (the first worker to write it wins; the others read it).
- Every POST form carries the session's CSRF token in a hidden field (:data:`CSRF_FIELD`); a
  POST without it, or with another, is refused (403, :class:`RefusedError`) before anything it
  sends is used. The token is made when a page first shows a form and made anew when an
  editor signs in or out.
"""

from __future__ import annotations

import contextlib
import hashlib
import hmac
import os
import secrets
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

from fastapi import FastAPI, Request, Response
from starlette.middleware.sessions import SessionMiddleware

from app.contract.problems import ProblemError
from app.editors import EditorKey, editor_for, label_for
from app.settings import Settings
from app.web.templating import page_context, render

#: The file in ``STS_DATA_DIR`` that keeps the secret made when ``STS_SECRET_KEY`` is unset.
SECRET_FILE: Final = "secret-key"
#: Shortest secret taken (``STS_SECRET_KEY`` or the kept file). [characters]
MIN_SECRET: Final = 32
SESSION_COOKIE: Final = "sts_session"
#: How long a session lasts after it last changed: a working day. [s]
SESSION_MAX_AGE_S: Final = 12 * 3600
#: The hidden field of every POST form that carries the session's CSRF token.
CSRF_FIELD: Final = "csrf_token"
#: Where a session keeps its CSRF token and the signed-in editor's key fingerprint.
_CSRF, _EDITOR = "csrf", "editor"
#: Where the pages send an editor whose request named nowhere safe to go back to.
HOME: Final = "/devices"


def _read_secret(path: Path) -> str:
    text = path.read_text(encoding="utf-8").strip()
    if len(text) < MIN_SECRET:
        raise ValueError(
            f"{path} holds no secret of at least {MIN_SECRET} characters: remove it (a new one is made) "
            "or set STS_SECRET_KEY"
        )
    return text


def kept_secret(path: Path) -> str:
    """Return the secret kept at ``path``, making it (random, 0600) if there is none yet.

    Written whole to a file of its own, then linked into place: a worker never reads half a
    secret, and of several starting together the first link wins and the rest read it.
    """
    try:
        return _read_secret(path)
    except FileNotFoundError:
        pass
    path.parent.mkdir(parents=True, exist_ok=True)
    made = path.with_name(f".{path.name}.{secrets.token_hex(8)}")
    handle = os.open(made, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as out:
            out.write(secrets.token_urlsafe(48) + "\n")
            out.flush()
            os.fsync(out.fileno())
        with contextlib.suppress(FileExistsError):  # another worker's came first: theirs is kept
            os.link(made, path)
    finally:
        made.unlink(missing_ok=True)
    return _read_secret(path)


def session_secret(settings: Settings) -> str:
    """Return the secret that signs sessions: ``STS_SECRET_KEY``, or the one kept in the data folder."""
    return settings.secret_key or kept_secret(settings.data_dir / SECRET_FILE)


class RefusedError(Exception):
    """A page's change refused before anything was done; the page says why (:func:`install`).

    ``reason``: "csrf" (403: the form's token is missing or wrong), "sign_in" (401: editor
    keys are set and nobody signed in), "not_here" (403: no keys are set and the request is
    not from the server's own machine), "not_found" (404).
    """

    def __init__(self, status: int, reason: str, back: str = HOME) -> None:
        super().__init__(reason)
        self.status, self.reason, self.back = status, reason, safe_back(back)


def safe_back(path: str | None) -> str:
    """Return ``path`` if it is a page of the devices' own (never another site), else :data:`HOME`."""
    if path and path.startswith(HOME) and not any(bad in path for bad in ("//", "\\", "\n", "\r")):
        return path
    return HOME


def csrf_token(request: Request) -> str:
    """Return the session's CSRF token, made now if it has none."""
    token = request.session.get(_CSRF)
    if not isinstance(token, str) or not token:
        token = secrets.token_urlsafe(32)
        request.session[_CSRF] = token
    return token


def check_csrf(request: Request, posted: Mapping[str, Any], back: str = HOME) -> None:
    """Return if ``posted`` carries the session's CSRF token (compared in constant time); else refuse.

    ``back`` is the page the refusal offers to open again (the form's own).
    """
    sent, kept = posted.get(CSRF_FIELD), request.session.get(_CSRF)
    if not (
        isinstance(sent, str)
        and isinstance(kept, str)
        and kept
        and hmac.compare_digest(sent.encode(), kept.encode())
    ):
        raise RefusedError(403, "csrf", back)


def _fingerprint(request: Request, key: str) -> str:
    secret: str = request.app.state.session_secret
    return hmac.new(secret.encode(), b"sts-torque editor key\0" + key.encode(), hashlib.sha256).hexdigest()


def signed_in(request: Request) -> EditorKey | None:
    """Return the editor whose key has the session's fingerprint; None if none signed in (or key removed)."""
    kept = request.session.get(_EDITOR)
    if not isinstance(kept, str):
        return None
    found = None
    for editor in request.app.state.editors:  # every key, no early exit
        if hmac.compare_digest(_fingerprint(request, editor.key), kept):
            found = editor
    return found


def sign_in(request: Request, key: str) -> EditorKey | None:
    """Return the editor of ``key``, remembered in the session with a new CSRF token; None if none."""
    editor = editor_for(key, request.app.state.editors)
    if editor is not None:
        request.session.clear()
        request.session[_EDITOR] = _fingerprint(request, editor.key)
        csrf_token(request)
    return editor


def sign_out(request: Request) -> None:
    """Forget the editor signed in, and the CSRF token with them."""
    request.session.clear()


@dataclass(frozen=True)
class Editing:
    """Who may change profiles from this request, by the API's rule (:func:`app.editors.label_for`)."""

    #: Editor keys are set: changes need an editor signed in.
    keys_set: bool
    #: The label of the editor signed in (None: nobody).
    editor: str | None
    #: 200 when changes are taken; 401 when an editor must sign in; 403 when none may from here.
    status: int
    #: What a change records as ``made_by`` (None without keys).
    label: str | None = None

    @property
    def allowed(self) -> bool:
        """True when this request may change profiles."""
        return self.status == 200


def editing(request: Request) -> Editing:
    """Return who may change profiles from ``request``: the session's editor, from where it came."""
    keys: tuple[EditorKey, ...] = request.app.state.editors
    editor = signed_in(request)
    host = request.client.host if request.client else None
    name = editor.label if editor else None
    try:
        label = label_for(editor.key if editor else None, host, keys)
    except ProblemError as exc:
        return Editing(bool(keys), name, exc.problem.status)
    return Editing(bool(keys), name, 200, label)


def editor_label(request: Request, back: str = HOME) -> str | None:
    """Return the label a change from ``request`` is recorded under, or refuse it (401, 403)."""
    who = editing(request)
    if not who.allowed:
        raise RefusedError(who.status, "sign_in" if who.status == 401 else "not_here", back)
    return who.label


def install(app: FastAPI, settings: Settings) -> None:
    """Give ``app`` its sessions (cookie as the module says) and the page of a refused change."""
    app.state.session_secret = session_secret(settings)
    app.add_middleware(
        SessionMiddleware,
        secret_key=app.state.session_secret,
        session_cookie=SESSION_COOKIE,
        max_age=SESSION_MAX_AGE_S,
        same_site="strict",
        https_only=settings.https_only,
    )

    @app.exception_handler(RefusedError)
    async def _refused(request: Request, exc: RefusedError) -> Response:
        context = page_context(
            request, reason=exc.reason, back=exc.back, editing=editing(request), csrf=csrf_token(request)
        )
        response = render(request, "device_refused.html", context, {})
        response.status_code = exc.status
        return response
