"""Where the pages' templates and static files live, and how a page is answered."""

from __future__ import annotations

import re
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Final, Literal
from urllib.parse import urlencode

from fastapi import Request, Response
from fastapi.templating import Jinja2Templates
from jinja2 import pass_context
from jinja2.filters import do_format, do_round

from app import i18n
from app.contract import refusals
from app.language import PARAMETER
from app.web import cautions
from estimator import __version__
from estimator.body.anthropometry import ANTHROPOMETRIC_TABLES
from estimator.device import PART_REFERENCE
from estimator.joints import JOINTS
from estimator.motion.trajectory import TRAJECTORY_KINDS

ROOT: Final = Path(__file__).resolve().parents[2]
STATIC_DIR: Final = ROOT / "static"
TEMPLATES: Final = Jinja2Templates(directory=ROOT / "templates")
TEMPLATES.env.add_extension("jinja2.ext.i18n")
# Newstyle gettext: ``_("... %(name)s", name=x)`` escapes ``x`` and keeps autoescape (app.i18n).
TEMPLATES.env.install_gettext_callables(  # type: ignore[attr-defined]
    i18n.gettext, i18n.ngettext, newstyle=True, pgettext=i18n.pgettext, npgettext=i18n.npgettext
)
# Templates ship with the code: no file check on every page (a deployment restarts to update).
TEMPLATES.env.auto_reload = False


@pass_context
def static_url(context: Any, path: str) -> str:
    """Return the path of a file under ``/static``, behind any ``root_path`` of the app.

    A path, not ``url_for``'s absolute URL: a saved or printed page names no host.
    """
    return f"{context['request'].scope.get('root_path', '')}/static/{path}"


#: A minus before a number that rounded to zero ("-0", "-0.00"), not before "-0.05" or "10-0".
SIGNED_ZERO: Final = re.compile(r"(?<![\w.])-(?=0(?:\.0*)?(?![\d.]))")


def format_number(value: str, *args: Any, **kwargs: Any) -> str:
    """Return Jinja's ``format`` filter's text without the sign of a zero: "0 J", never "-0 J".

    A small negative (-0.2 J of work absorbed) printed with "%.0f" is "-0"; a reader takes the
    sign for a direction the value does not have. Every page's ``|format`` goes through here.
    """
    return SIGNED_ZERO.sub("", do_format(value, *args, **kwargs))


def round_number(
    value: float, precision: int = 0, method: Literal["common", "ceil", "floor"] = "common"
) -> float:
    """Return Jinja's ``round`` filter's value, a zero unsigned: -0.04 to one place shows "0.0"."""
    return do_round(value, precision, method) + 0.0  # IEEE 754: -0.0 + 0.0 is +0.0


@pass_context
def plain_gettext(context: Any, message: str) -> str:
    """Return ``message`` in the request's language, as plain text (the ``t`` filter, ``_t``).

    It takes the context so that Jinja never folds it as a constant at compile time: a
    ``"Thigh"|t`` evaluated once, in whatever language the first page was, would stay so.
    """
    return i18n.gettext(message)


TEMPLATES.env.filters["format"] = format_number
TEMPLATES.env.filters["round"] = round_number


# ``{{ label|t }}``: a sentence the code holds (a field's label, a choice's words), marked N_ there,
# in the request's language; plain text, escaped as any value is (``_()`` is for the templates' own).
@pass_context
def caution_words(context: Any, sentence: str) -> str:
    """Return an estimate's caution in the request's language (``{{ w|caution }}``, app.web.cautions)."""
    return cautions.translated(sentence)


@pass_context
def reason_words(context: Any, sentence: str) -> str:
    """Return why a simulated rise fails in the request's language (``{{ r.message|reason }}``)."""
    return refusals.reason(sentence)


TEMPLATES.env.filters["t"] = plain_gettext
TEMPLATES.env.filters["caution"] = caution_words
TEMPLATES.env.filters["reason"] = reason_words
# ``_t("...")``: the templates' own sentence as plain text, escaped as a value is, where it is handed
# to a macro as a value (a hint): "file's" then stays "file&#39;s" as it always was. `make messages`
# extracts it as it does ``_``.
TEMPLATES.env.globals["_t"] = plain_gettext


@pass_context
def answer_url(context: Any, name: str, value: str) -> str:
    """Return this page's address with form field ``name`` set to ``value``: an answer's link.

    The query is kept (a page's own fields and the patient's); a posted form's values, which
    the query does not hold, are added to it, so the answer sends the form again as a GET.
    """
    request = context["request"]
    items = [(k, v) for k, v in request.query_params.multi_items() if k != name]
    form = context.get("form")
    if request.method == "POST" and form is not None:
        known = {k for k, _ in items} | {name, "submitted"}
        items += [(k, v) for k, v in form.values.items() if isinstance(v, str) and v and k not in known]
    return f"{request.scope.get('root_path', '')}{request.url.path}?{urlencode([*items, (name, value)])}"


@pass_context
def lang_url(context: Any, path: str) -> str:
    """Return ``path`` behind any ``root_path``, with this page's ``?lang`` when its query has one.

    The cookie keeps the language from page to page; a link that names it too keeps it where
    cookies are refused. Without ``?lang`` the link is the path alone, as it always was.
    """
    request = context["request"]
    chosen = request.query_params.get(PARAMETER)
    root = request.scope.get("root_path", "")
    if i18n.language_of(chosen or "") is None:
        return f"{root}{path}"
    return f"{root}{path}{'&' if '?' in path else '?'}{urlencode([(PARAMETER, i18n.current())])}"


# JOINTS: the joints in order, for the templates to loop over rather than name.
# The registries, so that pages name tables and trajectories as the domain does.
TEMPLATES.env.globals.update(
    static_url=static_url,
    answer_url=answer_url,
    lang_url=lang_url,
    language=i18n.current,
    languages=i18n.LANGUAGES,
    language_names=i18n.NAMES,
    JOINTS=JOINTS,
    anthropometric_tables=ANTHROPOMETRIC_TABLES,
    trajectory_kinds=TRAJECTORY_KINDS,
    part_reference=PART_REFERENCE,
)


def page_context(request: Request, **extra: Any) -> dict[str, Any]:
    """Return what every page's layout reads (version, today's date, the query) and ``extra``."""
    return {
        "version": __version__,
        "today": datetime.now(UTC).date().isoformat(),
        "query": request.url.query,
        **extra,
    }


def render(request: Request, template: str, context: dict[str, Any], errors: dict[str, str]) -> Response:
    """Return the page ``template`` shows of ``context``: 422 when a field was refused; never cached."""
    response: Response = TEMPLATES.TemplateResponse(
        request, template, context, status_code=422 if errors else 200
    )
    response.headers["Cache-Control"] = "no-store"
    return response
