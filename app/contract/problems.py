"""RFC 9457 problem documents: the one error shape every front end produces.

A problem names each offending field by its dotted path in the contract
(``patient.body_mass_kg``) and says what is allowed. It never carries a computed result.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, Final, TypeVar

from pydantic import BaseModel, Field, ValidationError

from app.contract import refusals
from app.contract.words import KEY, message, model_schema, not_json
from app.i18n import N_, _
from estimator.errors import InputError
from estimator.mechanics.engine import EngineUnavailableError

MEDIA_TYPE: Final = "application/problem+json"
#: A problem's type is this URN followed by its kind ("invalid-request", "too-large", ...).
TYPE_PREFIX: Final = "urn:sts-torque:problem:"
Model = TypeVar("Model", bound=BaseModel)


class FieldProblem(BaseModel):
    """One field that was refused."""

    field: str = Field(description="Dotted path in the request, e.g. patient.body_mass_kg.")
    message: str = Field(description="What is wrong and what is allowed.")


class Problem(BaseModel):
    """RFC 9457 problem details."""

    type: str = Field(description="URI naming the kind of problem.")
    title: str = Field(description="Short summary of the kind of problem.")
    status: int = Field(description="HTTP status code.")
    detail: str = Field(description="What went wrong with this request and what to do.")
    errors: list[FieldProblem] = Field(default_factory=list, description="Each refused field.")


def dotted(loc: Sequence[int | str]) -> str:
    """Return a pydantic error location as a dotted path ('' for the whole body).

    A list's item is named by its index in brackets (``device.parts[0].segment``), as the
    estimator names the fields it refuses. A dict key refused for its name
    (``coverage.knee2.[key]``) is named by the key alone.
    """
    path = ""
    for part in loc:
        if isinstance(part, int):
            path += f"[{part}]"
        elif part != KEY:
            path += f".{part}" if path else part
    return path


def field_problems(
    errors: Iterable[Mapping[str, Any]],
    schema: Mapping[str, Any] | None = None,
    skip: int = 0,
    prefix: str = "",
    whole: str = "the body",
) -> list[FieldProblem]:
    """Return pydantic error dicts as field problems in the product's words.

    ``schema`` is the JSON Schema the locations are relative to, once ``skip`` leading parts
    are dropped: it gives each message the field's whole range. ``prefix`` goes before every
    field's path (``request`` for a form part); ``whole`` names the value of an empty path.
    """
    out = []
    for err in errors:
        loc = tuple(err.get("loc", ()))[skip:]
        path = ".".join(p for p in (prefix, dotted(loc)) if p)
        text = message({**err, "loc": loc}, schema or {}, whole)
        out.append(FieldProblem(field=path or "(body)", message=text))
    return out


def validated(model: type[Model], value: Any, prefix: str = "", whole: str = "the body") -> Model:
    """Return ``value`` (parsed JSON) validated as ``model``.

    Raises
    ------
    ProblemError
        422 naming each refused field, under ``prefix`` when given.
    """
    try:
        return model.model_validate(value)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)  # the input: a height in cm is named as one
        problems = field_problems(errors, model_schema(model), prefix=prefix, whole=whole)
        raise ProblemError(invalid(problems)) from None


def parsed_json(text: str | bytes, field: str = "(body)") -> Any:
    """Return the value of JSON ``text``.

    Raises
    ------
    ProblemError
        422 on ``field`` saying where the text stops being JSON (line and column).
    """
    what = _("The body") if field == "(body)" else field
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        words = not_json(exc, what)
    except UnicodeDecodeError:
        words = _("{what} is not UTF-8 text").format(what=what)
    except RecursionError:
        words = _("{what} nests too deep to be read").format(what=what)
    raise ProblemError(invalid([FieldProblem(field=field, message=words)]))


def invalid(errors: list[FieldProblem], status: int = 422) -> Problem:
    """Return the problem for a request refused field by field."""
    fields = ", ".join(e.field for e in errors)
    detail = _("Fix these fields and send it again: {fields}.").format(fields=fields)
    return problem_of("invalid-request", status, detail, title="The request is not valid", errors=errors)


def from_input_error(exc: InputError) -> Problem:
    """Return the problem for a well-formed but physically impossible request."""
    words = refusals.translated(exc.message)  # the domain's English, in the request's language
    return invalid([FieldProblem(field=field, message=words) for field in exc.fields])


def from_engine_unavailable(exc: EngineUnavailableError) -> Problem:
    """Return the problem for a cross-check this server cannot run (501)."""
    reason = refusals.engine(str(exc))  # the domain's English, in the request's language
    return problem_of(
        "engine-unavailable",
        501,
        _("{reason} Send the request with cross_check false, or install 'pin'.").format(reason=reason),
        title="The cross-check engine is not installed",
        errors=[FieldProblem(field="cross_check", message=reason)],
    )


_TITLES: Final[Mapping[int, str]] = {
    401: "Authentication required",
    403: "Forbidden",
    404: "Not found",
    405: "Method not allowed",
    406: "Not acceptable",
    413: "The request is too large",
    409: "Conflict",
    412: "Precondition failed",
    415: "Unsupported media type",
    428: "Precondition required",
    500: "Internal error",
    503: "The server is busy",
}


def _title(status: int) -> str:
    return _TITLES.get(status, "Error")


def problem_of(
    kind: str,
    status: int,
    detail: str,
    *,
    title: str | None = None,
    errors: list[FieldProblem] | None = None,
) -> Problem:
    """Return the problem of type ``urn:sts-torque:problem:<kind>``, every error shape's one source.

    ``title`` defaults to the status's own words ("Error" for a status without them).
    """
    return Problem(
        type=f"{TYPE_PREFIX}{kind}",
        title=title or _title(status),
        status=status,
        detail=detail,
        errors=errors or [],
    )


def file_too_large(part: str, limit_bytes: int) -> Problem:
    """Return the 413 problem for an uploaded file (form part ``part``) over ``limit_bytes``."""
    size = f"{limit_bytes / 1e6:g} MB"
    detail = _("The {part} part is larger than {size}: send a shorter file.").format(part=part, size=size)
    at_most = _("at most {value}").format(value=size)
    return problem_of("too-large", 413, detail, errors=[FieldProblem(field=part, message=at_most)])


#: Starlette's own details of its errors, so that a catalogue holds them (http_problem translates).
STARLETTE_DETAILS: Final = (N_("Not Found"), N_("Method Not Allowed"), N_("Not Acceptable"))


def http_problem(status: int, detail: str) -> Problem:
    """Return the problem for a plain HTTP error (401, 404, 405, 406, ...), its detail translated.

    ``detail`` is an English sentence of a catalogue (Starlette's "Not Found") or one already
    in the request's language, which no catalogue holds and so stays as it is.
    """
    return problem_of(f"http-{status}", status, _(detail) if detail else _title(status))


class ProblemError(Exception):
    """Raised by a route to answer with ``problem`` (one handler turns it into the response).

    ``headers`` go out with it (``WWW-Authenticate`` with a 401, ``ETag`` with a 412).
    """

    def __init__(self, problem: Problem, headers: Mapping[str, str] | None = None) -> None:
        super().__init__(problem.detail)
        self.problem = problem
        self.headers = dict(headers or {})
