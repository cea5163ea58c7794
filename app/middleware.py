"""The outermost layer: an access log without patient data, API keys and body limits.

Pure ASGI, so it sees every request and response whatever the framework does inside. It
logs one line per request: method, path (never the query string, which may hold a
patient's mass and height), status and duration. Before the application reads anything it
refuses ``/api`` requests without a valid key when keys are set (401), bodies over the
configured size (413) and POST bodies of a type the route does not take (415); a body
still arriving after the configured time gets 408. Every response leaves with the
security headers, and with ``Cache-Control: no-store`` unless it is one of the service's
own static files (results describe a patient).

An answer given before the body has all arrived (a refusal, or a body cut off at the
limit) is sent only after the rest of the body has been read and discarded, within
bounds: a lingering close (RFC 9112, section 9.6). Otherwise a client that asked for the
connection to close and sends its whole body before reading, as Python's
``urllib.request`` does, gets a reset connection instead of its 413.
"""

from __future__ import annotations

import asyncio
import hmac
import json
import logging
import time
from collections.abc import Mapping
from typing import Any, Final

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app.contract.problems import MEDIA_TYPE, Problem, http_problem, problem_of
from app.i18n import N_, _

ACCESS_LOG: Final = logging.getLogger("sts_torque.access")
#: What a POST body must be unless a path says otherwise.
JSON_ONLY: Final = ("application/json",)
#: A lingering close reads and discards up to this many times the body limit... [1]
LINGER_BODIES: Final = 4
#: ...for at most this long, and never past the body's own deadline. [s]
LINGER_S: Final = 2.0


class BodyTooLargeError(Exception):
    """A streamed request body passed the configured limit."""


class BodyTooSlowError(Exception):
    """A request body did not arrive whole within the configured time."""


def too_slow(seconds: float) -> Problem:
    """Return the 408 problem for bodies slower than ``seconds``."""
    detail = _("Send the whole request body within {seconds} s of the request line.").format(
        seconds=f"{seconds:g}"
    )
    return problem_of("too-slow", 408, detail, title="The request body came too slowly")


def too_large(limit: int) -> Problem:
    """Return the 413 problem for bodies over ``limit`` bytes."""
    detail = _("Request bodies are limited to {limit} bytes; send fewer patients per batch.").format(
        limit=limit
    )
    return problem_of("too-large", 413, detail)


def _unsupported(media: str, allowed: tuple[str, ...]) -> Problem:
    given = media or _("missing")
    detail = _("Send the body as {allowed} (Content-Type was {given}).").format(
        allowed=_(" or ").join(allowed), given=given
    )
    return problem_of("unsupported-media-type", 415, detail)


def _header(scope: Scope, name: bytes) -> str:
    for key, value in scope.get("headers", ()):
        if key == name:
            return bytes(value).decode("latin-1")
    return ""


def _has_body(scope: Scope) -> bool:
    length = _header(scope, b"content-length")
    return (length.isdigit() and int(length) > 0) or bool(_header(scope, b"transfer-encoding"))


#: Every API route needs a key when keys are set.
API_PREFIX: Final = "/api/"
UNAUTHORISED: Final = N_("Send Authorization: Bearer <API key> with every /api request.")


def key_accepted(authorization: str, keys: tuple[str, ...]) -> bool:
    """Return True when ``authorization`` is ``Bearer <k>`` for one of ``keys``.

    Every key is compared, in constant time and without an early exit, so the time taken
    says nothing about how close a guess was.
    """
    scheme, _, token = authorization.partition(" ")
    matched = False
    for key in keys:
        matched |= hmac.compare_digest(token.encode(), key.encode())
    return scheme.lower() == "bearer" and matched


class Guard:
    """ASGI middleware: access log, 401 without an API key, 413 for oversized bodies, 415 for wrong types.

    ``media_types`` maps each path that takes a POST body to the media types it accepts;
    ``api_keys`` (empty: none needed) are the keys ``/api`` requests must carry. A body
    announced over the limit to one of ``upload_pages`` is let in, to be cut off at the limit
    as it streams (:class:`BodyTooLargeError`), so that the page refuses it in words.
    """

    def __init__(
        self,
        app: ASGIApp,
        *,
        max_body_bytes: int,
        access_log: bool = True,
        media_types: Mapping[str, tuple[str, ...]] | None = None,
        api_keys: tuple[str, ...] = (),
        body_timeout_s: float = 10.0,
        upload_pages: tuple[str, ...] = (),
    ) -> None:
        self.app = app
        self.upload_pages = upload_pages
        self.api_keys = api_keys
        self.body_timeout_s = body_timeout_s
        self.max_body_bytes = max_body_bytes
        self.access_log = access_log
        self.media_types = dict(media_types or {})

    def _refusal(self, scope: Scope) -> tuple[Problem, dict[str, str]] | None:
        path = scope.get("path", "")
        # CORS preflights carry no credentials by design; the request they announce does.
        keyed = self.api_keys and path.startswith(API_PREFIX) and scope.get("method") != "OPTIONS"
        if keyed and not key_accepted(_header(scope, b"authorization"), self.api_keys):
            return http_problem(401, UNAUTHORISED), {"WWW-Authenticate": "Bearer"}
        length = _header(scope, b"content-length")
        if length.isdigit() and int(length) > self.max_body_bytes and path not in self.upload_pages:
            return too_large(self.max_body_bytes), {}
        allowed = self.media_types.get(path)
        if scope.get("method") == "POST" and allowed is not None:
            media = _header(scope, b"content-type").split(";")[0].strip().lower()
            if media not in allowed:
                return _unsupported(media, allowed), {}
        return None

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        exchange = _Exchange(scope, receive, send, self.max_body_bytes, self.body_timeout_s)
        try:
            refusal = self._refusal(scope)
            if refusal is not None:
                await send_problem(*refusal, exchange.send)
            else:
                await self.app(scope, exchange.receive, exchange.send)
        finally:
            if self.access_log:
                ACCESS_LOG.info(
                    "%s %s %d %.2fms",
                    scope.get("method", "-"),
                    scope.get("path", "-"),
                    exchange.status,
                    (time.perf_counter() - exchange.start) * 1e3,
                )


class _Exchange:
    """One request through the :class:`Guard`: its body counted against the limits, its answer secured.

    :meth:`receive` and :meth:`send` stand in for the server's own for the app behind the
    Guard; ``status`` is the answer's, for the access log (500 until one starts).
    """

    def __init__(
        self, scope: Scope, receive: Receive, send: Send, max_body_bytes: int, body_timeout_s: float
    ) -> None:
        self.scope = scope
        self._receive, self._send = receive, send
        self.max_body_bytes, self.body_timeout_s = max_body_bytes, body_timeout_s
        self.start = time.perf_counter()
        self.status = 500
        self.received = 0
        self.body_complete = False
        self.has_body = _has_body(scope)
        # A client that awaits "100 Continue" sends its body only once the app asks for it.
        self.in_flight = self.has_body and _header(scope, b"expect").lower() != "100-continue"

    async def receive(self) -> Message:
        """Return the client's next message, refusing a body too large or too slow."""
        self.in_flight = self.has_body
        if self.body_complete:  # later receives only wait for the client to go away
            return await self._receive()
        # A client that trickles its body holds a connection, never the others: past the
        # deadline it gets 408 and the connection is freed.
        left = self.body_timeout_s - (time.perf_counter() - self.start)
        try:
            async with asyncio.timeout(max(left, 0.0)):
                message = await self._receive()
        except TimeoutError:
            raise BodyTooSlowError from None
        self.body_complete = message["type"] != "http.request" or not message.get("more_body", False)
        if message["type"] == "http.request":
            self.received += len(message.get("body", b""))
            if self.received > self.max_body_bytes:
                raise BodyTooLargeError
        return message

    async def _linger(self) -> None:
        """Read on, for a while, a body the answer came before, so the client sees the answer."""
        deadline = min(self.start + self.body_timeout_s, time.perf_counter() + LINGER_S)
        while not self.body_complete and self.received <= LINGER_BODIES * self.max_body_bytes:
            left = deadline - time.perf_counter()
            if left <= 0.0:
                return
            try:
                async with asyncio.timeout(left):
                    message = await self._receive()
            except TimeoutError:
                return
            self.received += len(message.get("body", b""))
            self.body_complete = message["type"] != "http.request" or not message.get("more_body", False)

    async def send(self, message: Message) -> None:
        """Send the app's ``message``, its start with the security headers."""
        if message["type"] == "http.response.start":
            if self.in_flight and not self.body_complete:
                await self._linger()
            self.status = int(message["status"])
            message = {**message, "headers": _secured(self.scope, list(message.get("headers", [])))}
        await self._send(message)


#: On every response. Scripts and styles only from the service itself (no inline script, no
#: other origin), no framing, no referrer, no content sniffing, no powerful browser features.
SECURITY_HEADERS: Final = (
    (
        b"content-security-policy",
        b"default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
        b"object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'",
    ),
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"no-referrer"),
    (b"x-frame-options", b"DENY"),
    (b"cross-origin-opener-policy", b"same-origin"),
    (b"permissions-policy", b"camera=(), microphone=(), geolocation=(), interest-cohort=()"),
)
#: Only the service's own files may be cached: every other answer may describe a patient.
CACHEABLE_PREFIX: Final = "/static/"


def _secured(scope: Scope, headers: list[Any]) -> list[Any]:
    """Return ``headers`` with the security headers and, outside /static, Cache-Control: no-store."""
    present = {bytes(name).lower() for name, _ in headers}
    out = headers + [(name, value) for name, value in SECURITY_HEADERS if name not in present]
    if not scope.get("path", "").startswith(CACHEABLE_PREFIX):
        out = [(n, v) for n, v in out if bytes(n).lower() != b"cache-control"]
        out.append((b"cache-control", b"no-store"))
    return out


async def send_problem(problem: Problem, headers: Mapping[str, str], send: Send) -> None:
    """Send ``problem`` as a complete RFC 9457 response."""
    body = json.dumps(problem.model_dump()).encode()
    raw: list[Any] = [
        (b"content-type", MEDIA_TYPE.encode()),
        (b"content-length", str(len(body)).encode()),
    ]
    raw += [(k.lower().encode(), v.encode()) for k, v in headers.items()]
    await send({"type": "http.response.start", "status": problem.status, "headers": raw})
    await send({"type": "http.response.body", "body": body})
