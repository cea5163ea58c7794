"""Who may change device profiles: editor keys (``STS_EDITOR_KEYS``), or the server's own machine.

Reading profiles follows the API-key rule of :mod:`app.middleware` (with ``STS_API_KEYS``
set, every ``/api`` request needs a key; an editor key counts as one). Changing them
(create, change, retire, import) needs more:

- with editor keys set, every change carries one, ``Authorization: Bearer <key>``, from
  any address, the server's own included: 401 without a key, 403 with one that is not an
  editor's;
- with none set, changes are taken only from the loopback address (127.0.0.0/8, ::1), so
  ``make run`` on one's own machine works at once; from any other address they get 403.

Each version records the label of the key that made it (None: a loopback change without
keys). ``STS_EDITOR_KEYS`` is comma-separated ``label:key`` (the label is everything before
the first colon) or a bare ``key``, labelled ``editor 1``, ``editor 2``, ... by its place.
Keys are compared in constant time, every key each time.

Behind a reverse proxy on the same machine every request arrives from loopback unless the
proxy says who sent it (uvicorn reads ``X-Forwarded-For`` from 127.0.0.1): set editor keys
there. The pages apply :func:`label_for` to the editor their session cookie names (signed in
once with the key, :mod:`app.web.editing`); the API applies :func:`write_label` to a request's
own header.
"""

from __future__ import annotations

import hmac
import ipaddress
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Final

from app.contract.problems import FieldProblem, ProblemError, http_problem
from app.i18n import N_

#: Longest label (it is stored with each version it made). [characters]
MAX_LABEL: Final = 100
#: Shortest key: anything shorter is guessed. [characters]
MIN_KEY: Final = 8
HEADER: Final = "Authorization"


@dataclass(frozen=True)
class EditorKey:
    """One editor key and the label its changes are recorded under."""

    label: str
    key: str = field(repr=False)


def parse(entries: Iterable[str]) -> tuple[EditorKey, ...]:
    """Return the editor keys of ``STS_EDITOR_KEYS`` entries (``label:key`` or ``key``).

    Raises
    ------
    ValueError
        An entry without a key, a key shorter than :data:`MIN_KEY`, a label over
        :data:`MAX_LABEL` characters, or a key or label given twice.
    """
    keys = []
    for n, entry in enumerate(entries, start=1):
        label, colon, key = entry.partition(":")
        label, key = (label.strip(), key.strip()) if colon else ("", label.strip())
        label = label or f"editor {n}"
        if len(key) < MIN_KEY:
            raise ValueError(
                f"STS_EDITOR_KEYS entry {n} ({label}): a key needs at least {MIN_KEY} characters"
            )
        if len(label) > MAX_LABEL:
            raise ValueError(f"STS_EDITOR_KEYS entry {n}: a label is at most {MAX_LABEL} characters")
        keys.append(EditorKey(label, key))
    for what, values in (("key", [k.key for k in keys]), ("label", [k.label for k in keys])):
        if len(set(values)) != len(values):
            raise ValueError(f"STS_EDITOR_KEYS gives a {what} twice: each editor needs their own")
    return tuple(keys)


def editor_for(key: str, keys: tuple[EditorKey, ...]) -> EditorKey | None:
    """Return the editor whose key is ``key``, or None; every key compared, in constant time."""
    found = None
    for candidate in keys:
        if hmac.compare_digest(key.encode(), candidate.key.encode()):
            found = candidate
    return found


def bearer(authorization: str) -> str | None:
    """Return the token of an ``Authorization: Bearer <token>`` value, None for anything else."""
    scheme, _, token = authorization.strip().partition(" ")
    return token.strip() if scheme.lower() == "bearer" and token.strip() else None


def is_loopback(host: str | None) -> bool:
    """Return True for an address of this machine's loopback (127.0.0.0/8, ::1, IPv4-mapped too)."""
    try:
        address = ipaddress.ip_address(host or "")
    except ValueError:
        return False
    mapped = getattr(address, "ipv4_mapped", None)
    return bool((mapped or address).is_loopback)


def api_keys(api: tuple[str, ...], editors: tuple[EditorKey, ...]) -> tuple[str, ...]:
    """Return the keys ``/api`` reads accept: none when no API key is set, else API and editor keys."""
    return (*api, *(e.key for e in editors)) if api else ()


def _refused(status: int, detail: str) -> ProblemError:
    problem = http_problem(status, detail)  # translated there
    problem.errors = [FieldProblem(field=HEADER, message=problem.detail)]
    # A 401 says how to authenticate (RFC 9110, section 11.6.1).
    return ProblemError(problem, {"WWW-Authenticate": "Bearer"} if status == 401 else None)


NO_KEYS: Final = N_(
    "This server takes changes to device profiles only from its own machine, since no editor keys "
    "are set: make the change there, or have STS_EDITOR_KEYS set and send Authorization: Bearer "
    "<editor key>."
)
MISSING: Final = N_("Changing device profiles needs an editor key: send Authorization: Bearer <editor key>.")
WRONG: Final = N_("This key may not change device profiles: send an editor key (one of STS_EDITOR_KEYS).")


def label_for(key: str | None, client_host: str | None, keys: tuple[EditorKey, ...]) -> str | None:
    """Return the label a change by ``key`` from ``client_host`` is recorded under (None: no keys set).

    Raises
    ------
    ProblemError
        401 when editor keys are set and ``key`` is None; 403 when ``key`` is not one of
        them, or when none are set and ``client_host`` is not loopback.
    """
    if not keys:
        if is_loopback(client_host):
            return None
        raise _refused(403, NO_KEYS)
    if key is None:
        raise _refused(401, MISSING)
    editor = editor_for(key, keys)
    if editor is None:
        raise _refused(403, WRONG)
    return editor.label


def write_label(authorization: str, client_host: str | None, keys: tuple[EditorKey, ...]) -> str | None:
    """Return :func:`label_for` the bearer token of an ``Authorization`` header value ("" for none)."""
    return label_for(bearer(authorization), client_host, keys)
