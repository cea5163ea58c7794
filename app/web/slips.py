"""Values typed in another unit than the page asks: the question a page asks before computing.

An assist of 0.3 on a field in per cent is 0.3 %, though 30 % was almost surely meant; a
height of 17 m or of 1.75 cm is a height typed in the other unit (issue 29). Nothing is
computed until the technician answers: the page offers the value it suggests, and, where the
value as typed is one the contract takes, a link to keep it (``sure_<field>`` set to the value
confirmed, so the same value is not asked about again).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from app.i18n import _
from app.web import words

#: The lowest and highest height the contract takes, which a suggestion must be within. [m]
Limits = tuple[float, float]


class Question(str):
    """A field's question, read as its message: the page shows it in place of a refusal.

    It travels wherever the form's messages go (a page's own errors, the error summary); the
    templates find the answers on it.
    """

    #: The form field asked about.
    name: str
    #: The value suggested, as the form takes it ("30").
    suggested: str
    #: The answer that takes the suggestion ("Yes, 30 %").
    yes: str
    #: The answer that keeps the value as typed, "" when the contract would refuse it.
    no: str
    #: The value as typed, for the ``sure_<field>`` flag of the "no" answer.
    typed: str

    def __new__(cls, message: str, name: str, suggested: str, yes: str, no: str, typed: str) -> Question:
        question = super().__new__(cls, message)
        question.name, question.suggested, question.yes, question.no, question.typed = (
            name,
            suggested,
            yes,
            no,
            typed,
        )
        return question


def sure(name: str) -> str:
    """Return the form parameter that confirms field ``name`` as typed."""
    return f"sure_{name}"


def shown(x: float) -> str:
    """Return ``x`` as a form would show it: at most three decimals, no trailing zeros."""
    text = f"{x:.3f}".rstrip("0").rstrip(".")
    return text or "0"


def percent(
    name: str, noun: str, value: float, values: Mapping[str, str], takes: Callable[[float], bool]
) -> Question | None:
    """Return the question for a per-cent field typed as a fraction (0 < value <= 1), else None.

    ``noun`` names the field ("the assist level"); ``takes`` says whether the contract takes
    the value as typed, in per cent, so "no" is offered only where keeping it is possible.
    """
    typed = values.get(name, "").strip()
    if not 0.0 < value <= 1.0 or values.get(sure(name)) == typed:
        return None
    suggested = shown(100.0 * value)
    named = noun[:1].upper() + noun[1:]
    message = _(words.PERCENT_QUESTION).format(suggested=suggested, noun=named, typed_percent=f"{typed} %")
    no = _(words.NO).format(value=typed, unit="%") if takes(value) else ""
    return Question(message, name, suggested, _(words.YES).format(value=suggested, unit="%"), no, typed)


def height(name: str, value: float, unit: str, typed: str, limits: Limits) -> Question | None:
    """Return the question for a height in ``unit`` ("m" or "cm") typed in the other, else None.

    Over 3 m is centimetres (175) or a point left out (17); under 3 cm is metres. The
    suggestion must be a height the contract takes; the value as typed never is one.
    """
    if unit == "m" and value > 3.0:
        candidates: tuple[float, ...] = (value / 100.0, value / 10.0, value / 1000.0)
    elif unit == "cm" and value < 3.0:
        candidates = (value,)
    else:
        return None
    metres = next((m for m in candidates if limits[0] <= m <= limits[1]), None)
    if metres is None:
        return None
    suggested = f"{metres:.2f}" if unit == "m" else shown(100.0 * metres)
    message = _(words.HEIGHT_QUESTION).format(
        metres=f"{metres:.2f}", centimetres=shown(100.0 * metres), typed=typed, unit=unit
    )
    return Question(message, name, suggested, _(words.YES).format(value=suggested, unit=unit), "", typed)
