"""The patient of a sizing page: from the calculator's query, or typed on the page itself.

Opened from a result, the motor check and the recorded rise know the patient from the query
(every calculator field). Opened directly, they show the patient's own fields (body mass in
kg or lb, height in cm, m or ft + in, sex), read by the calculator's rules, so units, limits
and messages are the same.
"""

from __future__ import annotations

from collections.abc import Mapping

from app.contract.estimate import EstimateRequest
from app.web import forms

#: The fields a page shows when the query names no patient.
FIELDS = ("mass", "mass_unit", "height", "height_ft", "height_in", "height_unit", "sex")


def read(
    query: Mapping[str, str], posted: Mapping[str, str] | None
) -> tuple[forms.Form, EstimateRequest | None]:
    """Return the patient's form and request: from the query if it has one, else from ``posted``.

    With neither (a page opened directly), the form is blank and the request None with no
    error; posted without a patient, the form's errors name the fields to fill.
    """
    if "mass" in query:
        form = forms.read(query)
    elif posted is not None:
        form = forms.read({name: posted.get(name, "") for name in FIELDS})
    else:
        return forms.read({}), None
    return form, forms.to_request(form)
