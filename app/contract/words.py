"""The product's own words for a refused value: what is wrong and what is allowed, in user units.

pydantic reports an error by its type (``less_than_equal``), the location of the value
(``("rating", "assist_fraction")``) and the one bound it broke. The message names the field
and gives the whole range it accepts, read from the JSON Schema the field is published with
(the OpenAPI document for a route, the model's own schema elsewhere), so a message never
says more or less than the contract. Units come from the field's name (``_kg``, ``_deg``);
fractions (``assist_fraction``, ``leg_share``, ``gear_efficiency``) say they are not per cent.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Mapping, Sequence
from functools import cache
from typing import Any, Final

from pydantic import BaseModel

from app.i18n import N_, _

#: Units of a field, by the end of its name; longer endings first.
UNITS: Final = (
    ("_kg_m2", "kg·m²"),
    ("_per_hour", N_("per hour")),
    ("_deg", N_("degrees")),
    ("_rpm", "rpm"),
    ("_hz", "Hz"),
    ("_nm", "N·m"),
    ("_kg", "kg"),
    ("_m", "m"),
    ("_s", "s"),
    ("_w", "W"),
)
#: Fields that are a share of a whole, 0 to 1, and easily mistaken for per cent.
FRACTION_ENDINGS: Final = ("_fraction", "_share", "_efficiency")
#: How a fraction is written, said after every refused fraction.
FRACTION_EXAMPLE: Final = N_("90 % is 0.9")
KEY: Final = "[key]"


def plain_number(value: float, places: int = 6) -> str:
    """Return ``value`` rounded to ``places`` decimals, as people write it: no exponent, no trailing zeros."""
    text = f"{value:.{places}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


@cache
def model_schema(model: type[BaseModel]) -> Mapping[str, Any]:
    """Return ``model``'s JSON Schema (its definitions under ``$defs``), computed once."""
    return model.model_json_schema()


def _resolve(root: Mapping[str, Any], node: Mapping[str, Any]) -> Mapping[str, Any]:
    """Return ``node`` with its local ``$ref`` followed (``#/$defs/Patient``, ``#/components/...``)."""
    while isinstance(node.get("$ref"), str):
        target: Any = root
        for part in node["$ref"].removeprefix("#/").split("/"):
            target = target.get(part, {}) if isinstance(target, Mapping) else {}
        node = target
    return node


def _alternatives(root: Mapping[str, Any], node: Mapping[str, Any]) -> Iterator[Mapping[str, Any]]:
    """Yield ``node`` and, recursively, what its anyOf, oneOf and allOf allow."""
    node = _resolve(root, node)
    yield node
    for keyword in ("anyOf", "oneOf", "allOf"):
        for sub in node.get(keyword, ()):
            yield from _alternatives(root, sub)


def _step(root: Mapping[str, Any], node: Mapping[str, Any], part: int | str) -> Mapping[str, Any] | None:
    """Return the schema one location part down: a list's item, an object's property or value."""
    for alt in _alternatives(root, node):
        if isinstance(part, int):
            found = alt.get("items")
        else:
            found = alt.get("properties", {}).get(part, alt.get("additionalProperties"))
        if isinstance(found, Mapping):
            return found
    return None


def field_schema(schema: Mapping[str, Any], loc: Sequence[int | str]) -> Mapping[str, Any]:
    """Return the schema of the value at ``loc`` under ``schema`` (its root), {} where unknown."""
    node: Mapping[str, Any] | None = schema
    for part in loc:
        node = _step(schema, node, part) if node is not None else None
    return {} if node is None else node


def _keyword(schema: Mapping[str, Any], node: Mapping[str, Any], name: str) -> Any:
    """Return the first value of keyword ``name`` among ``node``'s alternatives, or None."""
    return next((alt[name] for alt in _alternatives(schema, node) if name in alt), None)


def unit_of(name: str) -> str:
    """Return the unit a field's name carries (``body_mass_kg``: "kg"), "" for none.

    SI symbols stay as they are in every language; the words among them are translated.
    """
    unit = next((unit for ending, unit in UNITS if name.endswith(ending)), "")
    return _(unit) if unit else ""


def allowed_range(
    schema: Mapping[str, Any], node: Mapping[str, Any], name: str, scale: float = 1.0, unit: str | None = None
) -> str:
    """Return the range a number field takes, in words and its unit ("from 10 to 350 kg"), or "".

    A page that shows the field in another unit passes it, and ``scale``, the contract unit
    per page unit (0.01 for per cent of a fraction, or cm of m).
    """

    def shown(bound: Any) -> Any:
        return None if bound is None else bound / scale

    low, high = shown(_keyword(schema, node, "minimum")), shown(_keyword(schema, node, "maximum"))
    above = shown(_keyword(schema, node, "exclusiveMinimum"))
    below = shown(_keyword(schema, node, "exclusiveMaximum"))
    unit = unit_of(name) if unit is None else unit
    suffix = f" {unit}" if unit else ""
    lower = _("above {value}").format(value=plain_number(above)) if above is not None else None
    lower = lower or (_("at least {value}").format(value=plain_number(low)) if low is not None else None)
    upper = _("below {value}").format(value=plain_number(below)) if below is not None else None
    upper = upper or (_("at most {value}").format(value=plain_number(high)) if high is not None else None)
    if low is not None and high is not None:
        return _("from {low} to {high}").format(low=plain_number(low), high=plain_number(high)) + suffix
    if lower and upper:
        return _("{lower} and {upper}").format(lower=lower, upper=upper) + suffix
    bound = lower or upper
    return f"{bound}{suffix}" if bound else ""


def _bounds_from_error(ctx: Mapping[str, Any], name: str) -> str:
    """Return the one bound pydantic reports, in words, when the schema is not at hand."""
    words = {"gt": N_("above {value}"), "ge": N_("at least {value}"), "lt": N_("below {value}")}
    words["le"] = N_("at most {value}")
    unit = f" {unit_of(name)}" if unit_of(name) else ""
    return next(
        (_(words[k]).format(value=plain_number(float(v))) + unit for k, v in ctx.items() if k in words), ""
    )


def _leaf(loc: Sequence[int | str], fallback: str) -> str:
    """Return the name of the field at ``loc``: its last name, not a list index."""
    names = [str(part) for part in loc if isinstance(part, str) and part != KEY]
    return names[-1] if names else fallback


def _is_fraction(name: str, schema: Mapping[str, Any], node: Mapping[str, Any]) -> bool:
    return name.endswith(FRACTION_ENDINGS) and _keyword(schema, node, "maximum") == 1


def page_message(
    err: Mapping[str, Any], schema: Mapping[str, Any], noun: str, scale: float = 1.0, unit: str | None = None
) -> str:
    """Return what a page says beside a field the contract refused: "Enter the peak torque from ...".

    The field is named by ``noun`` as the page labels it, and its range is given in the
    page's unit (``scale`` and ``unit`` as for :func:`allowed_range`); other errors keep the
    product's words of :func:`message`.
    """
    kind = str(err.get("type", ""))
    loc: Sequence[int | str] = tuple(err.get("loc", ()))
    if kind in BOUNDS or kind in NUMBERS:
        span = allowed_range(schema, field_schema(schema, loc), _leaf(loc, ""), scale, unit)
        if span:
            return _("Enter {noun} {span}.").format(noun=noun, span=span)
        return _("Enter {noun} as a number.").format(noun=noun)
    text = message(err, schema)
    return text[:1].upper() + text[1:] + "."


def message(err: Mapping[str, Any], schema: Mapping[str, Any], fallback: str = "the body") -> str:
    """Return the product's words for one pydantic error, the field named and its range given.

    ``err`` is a dict of ``ValidationError.errors()``, its ``loc`` relative to ``schema``;
    ``fallback`` names the value when the location is empty (the whole body or part).
    """
    text = _words(err, schema, fallback)
    opens = text.startswith(fallback) and not _leaf(tuple(err.get("loc", ())), "")
    return text[:1].upper() + text[1:] if opens else text  # "The body must be ...", not a field


#: Words for the error types that need no more than the field's name and pydantic's context.
TEMPLATES: Final[Mapping[str, str]] = {
    "missing": N_("{name} is required"),
    "literal_error": N_("{name} must be one of {expected}"),
    "enum": N_("{name} must be one of {expected}"),
    "bool_type": N_("{name} must be true or false"),
    "bool_parsing": N_("{name} must be true or false"),
    "string_type": N_("{name} must be text"),
    "string_too_long": N_("{name} must be at most {max_length} characters long"),
    "too_long": N_("{name} must hold at most {max_length}"),
    "list_type": N_("{name} must be a list [...]"),
    "model_type": N_("{name} must be a JSON object {{...}}"),
    "model_attributes_type": N_("{name} must be a JSON object {{...}}"),
    "dict_type": N_("{name} must be a JSON object {{...}}"),
}
BOUNDS: Final = ("greater_than", "greater_than_equal", "less_than", "less_than_equal")
NUMBERS: Final = ("float_type", "float_parsing", "finite_number", "int_type", "int_parsing", "int_from_float")


def _words(err: Mapping[str, Any], schema: Mapping[str, Any], fallback: str) -> str:
    kind = str(err.get("type", ""))
    loc: Sequence[int | str] = tuple(err.get("loc", ()))
    ctx: Mapping[str, Any] = err.get("ctx") or {}
    name = _leaf(loc, fallback)
    node = field_schema(schema, loc)
    if KEY in loc:  # a dict's key refused for its name: coverage.knee2.[key]
        return _("{name} takes the keys {expected}, not {key}").format(
            name=_leaf(loc[:-2], fallback), expected=ctx.get("expected"), key=repr(str(loc[-2]))
        )
    if kind in BOUNDS or kind in NUMBERS:
        span = allowed_range(schema, node, name) or _bounds_from_error(ctx, name)
        if kind in BOUNDS and _is_fraction(name, schema, node):
            return _("{name} is a fraction {span} ({example})").format(
                name=name, span=span, example=_(FRACTION_EXAMPLE)
            )
        if kind in BOUNDS:
            hint = _centimetres(name, err.get("input"), schema, node)
            return _("{name} must be {span}").format(name=name, span=span) + hint
        whole = kind.startswith("int")
        if span:
            what = _("a whole number {span}") if whole else _("a number {span}")
        else:
            what = _("a whole number") if whole else _("a number")
        fraction = ""
        if _is_fraction(name, schema, node):
            fraction = _(", a fraction ({example})").format(example=_(FRACTION_EXAMPLE))
        refused = _(" (NaN and infinities are refused)") if kind == "finite_number" else ""
        return _("{name} must be {what}").format(name=name, what=what.format(span=span)) + fraction + refused
    if kind == "extra_forbidden":
        parent = field_schema(schema, loc[:-1])
        known = [p for alt in _alternatives(schema, parent) for p in alt.get("properties", {})]
        where = _leaf(loc[:-1], _("this request"))
        if known:
            return _(
                "{name} is not a field of {where}; check the spelling against its fields: {known}"
            ).format(name=name, where=where, known=", ".join(known))
        return _("{name} is not a field of {where}; check the spelling against its fields").format(
            name=name, where=where
        )
    if kind in ("too_short", "string_too_short"):
        n = int(ctx.get("min_length", 1))
        if n == 1 and kind == "too_short":
            return _("{name} must not be empty: give at least one").format(name=name)
        if n == 1:
            return _("{name} must not be empty").format(name=name)
        if kind == "string_too_short":
            return _("{name} needs at least {n} characters").format(name=name, n=n)
        return _("{name} needs at least {n}").format(name=name, n=n)
    if kind in TEMPLATES:
        return _(TEMPLATES[kind]).format(name=name, **ctx)
    if kind in ("value_error", "assertion_error") and "error" in ctx:
        own = str(ctx["error"])  # our validators' words; a range's validator names its ends only
        return f"{name}: {own}" if loc and isinstance(loc[-1], str) and name not in own else own
    described = _keyword(schema, node, "description")
    if described:
        return _("{name} is not valid here ({described})").format(name=name, described=described)
    return _("{name} is not valid here").format(name=name)


#: Said after a height in metres that reads as centimetres (issue 29).
HEIGHT_IN_CENTIMETRES: Final = N_("{typed} m is not a height; in metres {metres} — did you send centimetres?")


def _centimetres(name: str, value: Any, schema: Mapping[str, Any], node: Mapping[str, Any]) -> str:
    """Return the hint for a height in metres sent in centimetres ("; 175 m is not ..."), else ""."""
    low, high = _keyword(schema, node, "minimum"), _keyword(schema, node, "maximum")
    if name != "height_m" or not isinstance(value, int | float) or low is None or high is None:
        return ""
    if not (value > high and low <= value / 100 <= high):
        return ""
    return "; " + _(HEIGHT_IN_CENTIMETRES).format(typed=plain_number(value), metres=plain_number(value / 100))


def not_json(exc: json.JSONDecodeError, what: str | None = None) -> str:
    """Return what is wrong with text that is not JSON (``what``: "The body"), with its line and column."""
    what = _("The body") if what is None else what
    return _("{what} is not valid JSON: line {line}, column {column}: {reason}").format(
        what=what, line=exc.lineno, column=exc.colno, reason=exc.msg
    )
