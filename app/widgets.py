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


@lru_cache(maxsize=256)
def _field_words(name: str, label: str, unit: str, hint: str) -> tuple[str, str, str]:
    """Return a field's label, its input up to the value, and its hint, as markup; cached.

    Only the template's own words: the value, the placeholder (a table value for this
    patient) and any error go in at each call and are not kept.
    """
    n = _text(name)
    unit_html = f' <span class="unit">[{_text(unit)}]</span>' if unit else ""
    return (
        f'<label for="{n}">{_text(label)}{unit_html}</label>',
        f'<input type="text" inputmode="decimal" id="{n}" name="{n}" value="',
        f'<p class="hint">{_text(hint)}</p>' if hint else "",
    )


def _number(form: Any, name: str, label: str, unit: str, hint: str, placeholder: str) -> str:
    message, value = form.errors.get(name), form.values.get(name)
    label_html, input_html, hint_html = _field_words(name, label, unit, hint)
    placeholder_html = f' placeholder="{escape(placeholder)}"' if placeholder else ""
    return (
        f'<div class="field{" invalid" if message else ""}">\n    {label_html}\n    {input_html}'
        f'{escape(value) if value else ""}"{placeholder_html}{_described(name, message)}>'
        f"{hint_html}\n    {_error(name, message)}\n  </div>"
    )


@pass_context
def number(
    context: Any, name: str, label: str, unit: str = "", hint: str = "", placeholder: str = ""
) -> Markup:
    """Return a labelled text input for a number, with its hint and any error."""
    return Markup(_number(context["form"], name, label, unit, hint, placeholder))  # nosec B704: escaped


@pass_context
def numbers(context: Any, fields: Iterable[Any], placeholders: Mapping[str, str] | None = None) -> Markup:
    """Return :func:`number` of each field (``name``, ``label``, ``unit``), one per line.

    A grid of them in one call: the template's loop of calls cost a call and an escape each.
    """
    form, shown = context["form"], placeholders or {}
    lines = (_number(form, f.name, f.label, f.unit, "", shown.get(f.name, "")) for f in fields)
    return Markup("".join(f"\n      {line}" for line in lines))  # nosec B704: _number() escapes every value


@pass_context
def radios(context: Any, name: str, legend: str, options: Iterable[tuple[str, str]]) -> Markup:
    """Return a fieldset of radio buttons, the chosen value checked, with any error."""
    form = context["form"]
    message, chosen, options = form.errors.get(name), form.values.get(name), tuple(options)
    checked = next((i for i, (value, _) in enumerate(options) if value == chosen), -1)
    if not message:
        return Markup(_valid_radios(name, legend, options, checked))  # nosec B704: escaped in _radios
    return Markup(_radios(name, legend, options, checked, message))  # nosec B704: escaped in _radios


def _radios(
    name: str, legend: str, options: tuple[tuple[str, str], ...], checked: int, message: str | None
) -> str:
    n = _text(name)
    buttons = "".join(
        f'\n    <label class="option"><input type="radio" name="{n}" value="{_text(value)}"'
        f"{' checked' if i == checked else ''}> {_text(text)}</label>"
        for i, (value, text) in enumerate(options)
    )
    return (
        f'<fieldset class="choice{" invalid" if message else ""}"{_described(name, message)}>\n'
        f"    <legend>{_text(legend)}</legend>{buttons}\n    {_error(name, message)}\n  </fieldset>"
    )


@lru_cache(maxsize=128)
def _valid_radios(name: str, legend: str, options: tuple[tuple[str, str], ...], checked: int) -> str:
    """Return :func:`_radios` without an error; cached: the template's words and which is checked."""
    return _radios(name, legend, options, checked, None)
