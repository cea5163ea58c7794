"""Which language a request is answered in: the switch, then the cookie, then ``Accept-Language``.

A page's language is, first, the one its query asks for (``?lang=ms``, the switch every page
shows), which is then kept in the ``lang`` cookie so that every later page, link and form
stays in it; then the cookie's; then the first of ``Accept-Language`` the pages speak (by
its ``q``); English otherwise. The JSON API keeps its English names and codes and follows
``Accept-Language`` alone for its problems' words: a program's client states its language
there, and a browser's cookie should not change what a script reads.

Pure ASGI, outermost, so the Guard's own refusals are worded in the request's language too.
"""

from __future__ import annotations

from collections.abc import Iterable
from http.cookies import CookieError, SimpleCookie
from typing import Any, Final
from urllib.parse import parse_qsl

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app.i18n import DEFAULT, Language, language_of, speaking

#: The query parameter of the switch and the cookie that keeps its choice.
PARAMETER: Final = "lang"
COOKIE: Final = "lang"
#: A year: the technician's choice outlives the visit. [s]
COOKIE_MAX_AGE_S: Final = 365 * 24 * 3600
API_PREFIX: Final = "/api/"


def accepted(header: str) -> Language | None:
    """Return the language of ``Accept-Language`` the pages speak with the highest ``q``, if any.

    Ties keep the header's order (RFC 9110, 12.5.4); ``q=0`` refuses a language; ``*`` alone
    names none (the default then answers).
    """
    best: tuple[float, int, Language] | None = None
    for position, item in enumerate(header.split(",")):
        code, _, params = item.partition(";")
        q = 1.0
        for param in params.split(";"):
            name, _, value = param.strip().partition("=")
            if name.strip().lower() == "q":
                try:
                    q = float(value)
                except ValueError:
                    q = 0.0
        language = language_of(code)
        if language is None or not q > 0.0:
            continue
        if best is None or (q, -position) > (best[0], -best[1]):
            best = (q, position, language)
    return None if best is None else best[2]


def _header(headers: Iterable[tuple[bytes, bytes]], name: bytes) -> str:
    return ", ".join(bytes(v).decode("latin-1") for k, v in headers if bytes(k).lower() == name)


def _cookie(header: str) -> Language | None:
    jar: SimpleCookie = SimpleCookie()
    try:
        jar.load(header)
    except CookieError:
        return None
    morsel = jar.get(COOKIE)
    return None if morsel is None else language_of(morsel.value)


def chosen(scope: Scope) -> tuple[Language, Language | None]:
    """Return the request's language, and the one its query asks for (to keep in the cookie)."""
    headers = scope.get("headers", ())
    asked = accepted(_header(headers, b"accept-language"))
    if scope.get("path", "").startswith(API_PREFIX):
        return asked or DEFAULT, None
    query = scope.get("query_string", b"").decode("latin-1")
    switched = next(
        (language_of(v) for k, v in parse_qsl(query, keep_blank_values=True) if k == PARAMETER), None
    )
    return switched or _cookie(_header(headers, b"cookie")) or asked or DEFAULT, switched


def set_cookie(language: Language) -> tuple[bytes, bytes]:
    """Return the header that keeps ``language`` for the next pages (read by no script, sent same-site)."""
    value = f"{COOKIE}={language}; Max-Age={COOKIE_MAX_AGE_S}; Path=/; SameSite=Lax"
    return b"set-cookie", value.encode()


class LanguageChoice:
    """ASGI middleware: sets the request's language (:mod:`app.i18n`) and keeps a switch in the cookie."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        language, switched = chosen(scope)

        async def keep(message: Message) -> None:
            if message["type"] == "http.response.start" and switched is not None:
                headers: list[Any] = [*message.get("headers", []), set_cookie(switched)]
                message = {**message, "headers": headers}
            await send(message)

        with speaking(language):  # this request's context, restored once it is answered
            await self.app(scope, receive, keep)
