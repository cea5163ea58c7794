"""The form's inputs as HTML for the templates: number, numbers, radios, described, error.

They read ``form`` (``values`` and ``errors``, see :class:`app.forms.Form`) from the page's
context and write the markup the stylesheet and the accessibility tests expect: a label,
the input, a hint, and an error message tied to the input by ``aria-describedby``. They are
Python rather than Jinja macros because a result page calls them some forty times and a
macro call costs more than its text (a sixth of the page's time before).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from functools import lru_cache
from typing import Any

from jinja2 import pass_context
from markupsafe import Markup, escape


@lru_cache(maxsize=512)
def _text(words: str) -> str:
    """Return the template's own words (names, labels, units, hints) escaped; cached.

    Never a value typed by a technician or computed for a patient: those are escaped each
    time and not kept.
    """
    return str(escape(words))


def _described(name: str, message: str | None) -> str:
    return f' aria-invalid="true" aria-describedby="{_text(name)}-error"' if message else ""


def _error(name: str, message: str | None) -> str:
    return f'<p class="error" id="{_text(name)}-error">{escape(message)}</p>' if message else ""


@pass_context
def described(context: Any, name: str) -> Markup:
    """Return the attributes that mark input ``name`` invalid and tie it to its error, if it has one."""
    return Markup(_described(name, context["form"].errors.get(name)))  # nosec B704: escaped in _described


@pass_context
def error(context: Any, name: str) -> Markup:
    """Return the error message of input ``name``, if it has one."""
    return Markup(_error(name, context["form"].errors.get(name)))  # nosec B704: escaped in _error


@pass_context
def number(
    context: Any, name: str, label: str, unit: str = "", hint: str = "", placeholder: str = ""
) -> Markup:
    """Return a labelled text input for a number, with its hint and any error."""
    form = context["form"]
    message, value = form.errors.get(name), form.values.get(name)
    n = _text(name)
    unit_html = f' <span class="unit">[{_text(unit)}]</span>' if unit else ""
    placeholder_html = f' placeholder="{escape(placeholder)}"' if placeholder else ""
    hint_html = f'<p class="hint">{_text(hint)}</p>' if hint else ""
    return Markup(  # nosec B704: every interpolated value is escaped above
        f'<div class="field{" invalid" if message else ""}">\n'
        f'    <label for="{n}">{_text(label)}{unit_html}</label>\n'
        f'    <input type="text" inputmode="decimal" id="{n}" name="{n}" '
        f'value="{escape(value) if value else ""}"{placeholder_html}{_described(name, message)}>'
        f"{hint_html}\n    {_error(name, message)}\n  </div>"
    )


@pass_context
def numbers(context: Any, fields: Iterable[Any], placeholders: Mapping[str, str] | None = None) -> Markup:
    """Return :func:`number` of each field (``name``, ``label``, ``unit``), one per line.

    A grid of them in one call: the template's loop of calls cost a call and an escape each.
    """
    shown = placeholders or {}
    lines = (number(context, f.name, f.label, f.unit, placeholder=shown.get(f.name, "")) for f in fields)
    return Markup("".join(f"\n      {line}" for line in lines))  # nosec B704: number() escapes every value


@pass_context
def radios(context: Any, name: str, legend: str, options: Iterable[tuple[str, str]]) -> Markup:
    """Return a fieldset of radio buttons, the chosen value checked, with any error."""
    form = context["form"]
    message, chosen, n = form.errors.get(name), form.values.get(name), _text(name)
    buttons = "".join(
        f'\n    <label class="option"><input type="radio" name="{n}" value="{_text(value)}"'
        f"{' checked' if chosen == value else ''}> {_text(text)}</label>"
        for value, text in options
    )
    return Markup(  # nosec B704: every interpolated value is escaped above
        f'<fieldset class="choice{" invalid" if message else ""}"{_described(name, message)}>\n'
        f"    <legend>{_text(legend)}</legend>{buttons}\n    {_error(name, message)}\n  </fieldset>"
    )
