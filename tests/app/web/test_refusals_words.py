"""Every refusal the domain can word, and every reason a simulated rise fails, read back and translated.

The domain (``estimator/``) words its refusals in English (:class:`estimator.errors.InputError`)
and stays free of the web's gettext; the pages read each back with its numbers
(:mod:`app.contract.refusals`). The first test reads estimator/'s source: every message an
``InputError(...)`` (or a ``_fail(...)`` that makes one) is raised with, its values as sample
text, must be one of :data:`~app.contract.refusals.REFUSALS` and translated in Malay; so a
refusal added to the domain without its read-back template fails here.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path
from types import SimpleNamespace
from typing import Any, cast

import pytest

from app.contract import refusals
from app.i18n import speaking
from app.web.cautions import translated as caution
from estimator.device import parts
from estimator.device.kinds import KINDS
from estimator.errors import InputError
from estimator.recorded.edges import cut_caution
from estimator.spreadsheet import too_many_cells

ESTIMATOR = Path(__file__).resolve().parents[3] / "estimator"
#: The functions that make an InputError from a message: the message's argument, by position.
MAKERS = {"InputError": 1, "_fail": 1}
#: The engine's own refusal: why the cross-check cannot run.
ENGINE_MAKERS = {"EngineUnavailableError": 0}
#: A value the domain computes, as the sentence shows it: a word with no English in it.
SAMPLE = "7"


def _variants(node: ast.expr) -> Iterator[str]:
    """Yield every sentence ``node`` can make, each computed value as :data:`SAMPLE`."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        yield node.value
    elif isinstance(node, ast.JoinedStr):
        yield "".join(str(v.value) if isinstance(v, ast.Constant) else SAMPLE for v in node.values)
    elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        for left in _variants(node.left):
            for right in _variants(node.right):
                yield left + right
    elif isinstance(node, ast.IfExp):
        yield from _variants(node.body)
        yield from _variants(node.orelse)
    else:  # a name, a join, a call: a value
        yield SAMPLE


def _messages(makers: dict[str, int] = MAKERS) -> list[tuple[str, str]]:
    """Return each refusal estimator/ raises, as (where, sentence) with sample values."""
    found = []
    for path in sorted(ESTIMATOR.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)):
                continue
            at = makers.get(node.func.id)
            if at is None or len(node.args) <= at:
                continue
            message = node.args[at]
            if isinstance(message, ast.Name) and message.id == "message":
                continue  # the maker itself, passing its argument on
            where = f"{path.relative_to(ESTIMATOR.parent)}:{node.lineno}"
            found += [(where, text) for text in _variants(message) if text != SAMPLE]
    return found


def test_every_refusal_estimator_raises_is_read_back_in_malay() -> None:
    found = _messages()
    assert len(found) >= 70
    with speaking("ms"):
        left = [(where, text) for where, text in found if refusals.translated(text) == text]
    assert left == []


def test_the_engine_says_why_it_is_unavailable_in_malay() -> None:
    found = _messages(ENGINE_MAKERS)
    assert len(found) >= 2
    with speaking("ms"):
        malay = [refusals.engine(text) for _, text in found]
    assert [m for m in malay if not m.startswith("enjin Pinocchio tidak dipasang")] == []
    with speaking("en"):
        assert [refusals.engine(text) for _, text in found] == [text for _, text in found]


def test_a_refusal_made_by_a_helper_is_read_back_too() -> None:
    with speaking("ms"):
        for delimiter in (",", ";"):
            text = too_many_cells(4, 3, delimiter)
            malay = refusals.translated(text)
            assert malay != text
            assert "4 sel" in malay


def test_in_english_every_refusal_is_as_the_domain_words_it() -> None:
    with speaking("en"):
        for _, text in _messages():
            assert refusals.translated(text) == text


def test_a_refusal_keeps_its_numbers_and_translates_its_parts() -> None:
    text = (
        "seat-off at 1.20 s leaves no trunk lean or no rise inside rise 2 (0.40-3.10 s, the file's own "
        "time); give seat_off_time_s, or say the rise has no chair"
    )
    with speaking("ms"):
        malay = refusals.translated(text)
    assert malay.startswith("saat punggung terangkat pada 1.20 s")
    assert "bangun 2 (0.40-3.10 s" in malay
    assert "seat_off_time_s" in malay
    assert "chair" not in malay


REASONS = (
    "the knee motor reached its torque limit first, at 0.84 s: use a larger knee motor or gearbox, or "
    "a slower rise; the knee ends 31.2 deg from standing (at most 2), at its torque limit for 1.10 s",
    "the hip motor reached its torque limit first, at 0.84 s: use a larger hip motor or gearbox, or a "
    "slower rise",
    "the knee left its range of motion at 1.52 s: the patient collapses; the simulation stopped there",
    "the ankle ends 3.1 deg from standing (at most 2)",
    "the hip trails the plan by up to 7.5 deg (at most 5), at its torque limit for 0.20 s",
    "the hip trails the plan by up to 7.5 deg (at most 5)",
    "the patient would fall without support: the floor would have to pull the feet down",
    "the patient would fall without support: the centre of pressure runs from -8.0 to 10.0 cm from the "
    "ankle, off the feet (-5.0 to 20.0 cm)",
)


def test_every_reason_a_simulated_rise_fails_is_read_back_in_malay() -> None:
    with speaking("ms"):
        malay = [refusals.reason(text) for text in REASONS]
    assert [m for m, text in zip(malay, REASONS, strict=True) if m == text] == []
    assert malay[0].startswith("motor lutut mencapai had torknya dahulu, pada 0.84 s")
    assert "kotak gear lutut" in malay[0]
    assert "; lutut berakhir 31.2 deg" in malay[0]
    assert "-8.0 hingga 10.0 cm" in malay[-1]
    with speaking("en"):
        assert [refusals.reason(text) for text in REASONS] == list(REASONS)


def test_the_file_cut_in_motion_names_its_joints_in_malay() -> None:
    motion = type("Motion", (), {"recorded_s": (0.0, 3.2)})()
    text = cut_caution("end", {"knee": 0.12, "hip": 0.05, "ankle": 0.31}, motion)
    with speaking("ms"):
        malay = caution(text)
    assert "lutut 12 %, pinggul 5 %, buku lali 31 %" in malay
    with speaking("en"):
        assert caution(text) == text


def test_a_device_refusal_translates_its_kinds_and_choices() -> None:
    prosthesis = next(kind for kind in KINDS.values() if kind.name == "prosthesis")
    device = cast(Any, SimpleNamespace(replaces=("hat",), residual_length_fraction=None))
    with pytest.raises(InputError) as refused:
        parts._check_replaces(device, prosthesis)
    with speaking("ms"):
        malay = refusals.translated(refused.value.message)
        legs = refusals.translated(
            "a exoskeleton is worn on both legs or one leg; legs 'three' is not possible"
        )
    assert malay.startswith("kaki palsu: tidak boleh menggantikan ['hat']; ia mesti menyatakan segmen kaki")
    assert "; atau ['shank', 'foot'] untuk kaki palsu lutut-buku lali-tapak kaki" in malay
    assert legs == "eksoskeleton dipakai pada kedua-dua kaki atau satu kaki; legs 'three' tidak mungkin"
