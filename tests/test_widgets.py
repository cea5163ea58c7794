"""The form's inputs: cached markup carries each call's own value and error, and keeps neither."""

from __future__ import annotations

import gc

from app import widgets
from app.forms import Form


def _number(form: Form, placeholder: str = "") -> str:
    return str(widgets.number({"form": form}, "mass", "Body mass", "kg", "Required.", placeholder))


def _sex(form: Form) -> str:
    return str(widgets.radios({"form": form}, "sex", "Sex", [("female", "Female"), ("male", "Male")]))


def _cached_arguments() -> set[object]:
    """Every argument held by the widgets' caches (an lru_cache's dict is among its referents)."""
    found: set[object] = set()
    for cached in (widgets._text, widgets._field_words, widgets._valid_radios):
        for ref in gc.get_referents(cached):
            if isinstance(ref, dict):
                for key in ref:
                    stack = [key]
                    while stack:
                        item = stack.pop()
                        if isinstance(item, tuple):
                            stack.extend(item)
                        else:
                            found.add(item)
    return found


def test_each_call_shows_its_own_value_placeholder_and_error() -> None:
    first = _number(Form(values={"mass": "81.3"}), placeholder="10.37")
    second = _number(Form(values={"mass": "64.9"}))
    invalid = _number(Form(values={"mass": "abc"}, errors={"mass": "Enter a number."}))
    again = _number(Form(values={"mass": "81.3"}), placeholder="10.37")
    assert 'value="81.3" placeholder="10.37">' in first
    assert 'value="64.9">' in second
    assert "81.3" not in second
    assert "placeholder" not in second
    assert 'class="field invalid"' in invalid
    assert 'aria-invalid="true"' in invalid
    assert '<p class="error" id="mass-error">Enter a number.</p>' in invalid
    assert "invalid" not in again
    assert "error" not in again
    assert again == first
    assert _number(Form(values={"mass": '"><script>'})).count("<script>") == 0


def test_radios_check_the_chosen_option_or_none() -> None:
    assert _sex(Form(values={"sex": "male"})).count(" checked") == 1
    assert 'value="male" checked' in _sex(Form(values={"sex": "male"}))
    assert 'value="female" checked' in _sex(Form(values={"sex": "female"}))
    assert " checked" not in _sex(Form(values={"sex": "other"}))
    invalid = _sex(Form(values={"sex": "other"}, errors={"sex": "Choose female or male."}))
    assert 'aria-describedby="sex-error"' in invalid
    assert "Choose female or male." in invalid


def test_caches_keep_no_typed_value_and_no_placeholder() -> None:
    _number(Form(values={"mass": "97.31"}), placeholder="11.29")
    _number(Form(values={"mass": "97.31"}, errors={"mass": "Enter 97.31 or less."}))
    _sex(Form(values={"sex": "female"}))
    held = _cached_arguments()
    assert "Body mass" in held  # the check sees the caches' keys
    assert not {"97.31", "11.29", "Enter 97.31 or less."} & held
