"""What the device profile page tests share: a knee-hip exoskeleton as typed, and a browser's submit.

A form is sent as a browser sends it: every field the page's form holds (hidden ones, the CSRF
token and the version among them), with the test's changes on top, so a test never builds a
request the page could not have made.
"""

from __future__ import annotations

import base64
import json
import re
from typing import Any, Final

from bs4 import BeautifulSoup, Tag
from fastapi.testclient import TestClient
from httpx2 import Response

from app.contract.profiles import DeviceProfileIn
from app.web.editing import SESSION_COOKIE

#: A knee-hip exoskeleton as a technician types it: 2 x (1.5 + 2) kg on the legs, 3 kg on the trunk.
TYPED: Final = {
    "name": "Knee-hip exo",
    "safety_factor": "1,5",
    "device": "exoskeleton",
    "device_legs": "both",
    "dev_shank_mass": "1,5",
    "dev_thigh_mass": "2",
    "dev_thigh_com": "0.20",
    "dev_hat_mass": "3",
    "knee_powered": "1",
    "knee_motor": "EC 45 + HD 100:1",
    "knee_cont": "0.5",
    "knee_peak": "1.5",
    "knee_speed": "6000",
    "knee_ratio": "100",
    "knee_eff": "90",
    "hip_powered": "1",
    "hip_motor": "EC 60 + HD 120:1",
    "hip_cont": "0.8",
    "hip_peak": "2.4",
    "hip_speed": "5000",
    "hip_ratio": "120",
    "hip_count": "2",
    "notes": "Left thigh strap replaced.",
}
#: The same profile as the API takes it.
JSON: Final[dict[str, Any]] = {
    "name": "Knee-hip exo",
    "device": {
        "kind": "exoskeleton",
        "legs": "both",
        "parts": [
            {"segment": "shank", "mass_kg": 1.5},
            {"segment": "thigh", "mass_kg": 2.0, "com_from_joint_m": 0.2},
            {"segment": "hat", "mass_kg": 3.0},
        ],
    },
    "actuators": {
        "knee": {
            "motor": {
                "name": "EC 45 + HD 100:1",
                "continuous_torque_nm": 0.5,
                "peak_torque_nm": 1.5,
                "max_speed_rpm": 6000,
                "gear_ratio": 100,
                "gear_efficiency": 0.9,
            },
            "actuators": 1,
        },
        "hip": {
            "motor": {
                "name": "EC 60 + HD 120:1",
                "continuous_torque_nm": 0.8,
                "peak_torque_nm": 2.4,
                "max_speed_rpm": 5000,
                "gear_ratio": 120,
                "gear_efficiency": 0.9,
            },
            "actuators": 2,
        },
    },
    "safety_factor": 1.5,
    "notes": "Left thigh strap replaced.",
}
DEVICES: Final = "/api/v1/devices"


def answered(profile: dict[str, Any]) -> dict[str, Any]:
    """Return ``profile`` (as the API takes it) as the API answers it: every default spelled out."""
    return DeviceProfileIn.model_validate(profile).model_dump(mode="json")


def soup(r: Response) -> BeautifulSoup:
    """Return a page's HTML, parsed; it must be HTML."""
    assert r.headers["content-type"].startswith("text/html"), (r.status_code, r.text[:300])
    return BeautifulSoup(r.text, "html.parser")


def fields_of(form: Tag) -> dict[str, str]:
    """Return what a browser sends of ``form`` untouched: inputs, checked boxes and radios, text areas."""
    out: dict[str, str] = {}
    for element in form.select("input, textarea, select"):
        name = element.get("name")
        if not isinstance(name, str):
            continue
        kind = element.get("type", "text")
        if kind in ("checkbox", "radio") and not element.has_attr("checked"):
            continue
        if kind == "file":
            continue
        if element.name == "textarea":
            out[name] = element.get_text()
        elif element.name == "select":
            chosen = element.select_one("option[selected]") or element.select_one("option")
            out[name] = str(chosen["value"]) if chosen else ""
        else:
            out[name] = str(element.get("value", ""))
    return out


def submit(
    client: TestClient, page: str, form_id: str, changes: dict[str, str] | None = None, **options: Any
) -> Response:
    """Return the answer to form ``form_id`` of ``page`` sent as a browser would, with ``changes`` typed.

    A checkbox or radio in ``changes`` with the value "" is unticked.
    """
    opened = client.get(page)
    assert opened.status_code == 200, opened.text[:500]
    form = soup(opened).select_one(f"form#{form_id}")
    assert isinstance(form, Tag), f"{page} has no form #{form_id}"
    data = fields_of(form)
    for name, value in (changes or {}).items():
        if value == "" and name.endswith("_powered"):
            data.pop(name, None)
        else:
            data[name] = value
    return client.post(str(form["action"]), data=data, follow_redirects=False, **options)


def created(client: TestClient, typed: dict[str, str] = TYPED) -> str:
    """Return the id of the profile made through the New device form with ``typed``."""
    r = submit(client, "/devices/new", "device-profile", typed)
    assert r.status_code == 303, r.text[:2000]
    listed = client.get(DEVICES).json()["profiles"]
    return str(next(p["id"] for p in listed if p["name"] == typed["name"]))


def errors_of(r: Response) -> dict[str, str]:
    """Return each refused field of a form page and the message beside it."""
    page = soup(r)
    return {str(p["id"]).removesuffix("-error"): p.get_text(" ", strip=True) for p in page.select("p.error")}


def csrf_of(client: TestClient, page: str = "/devices") -> str:
    """Return the CSRF token the session's pages carry."""
    match = re.search(r'name="csrf_token" value="([^"]+)"', client.get(page).text)
    assert match is not None
    return match.group(1)


def session_token(client: TestClient) -> str:
    """Return the CSRF token the session cookie holds, for a page that offers no form to read it from.

    The cookie is Starlette's: base64 JSON, a dot, the itsdangerous timestamp and signature.
    """
    client.get("/devices")
    kept = json.loads(base64.b64decode(client.cookies[SESSION_COOKIE].split(".")[0]))
    return str(kept["csrf"])


def one(page: Tag, selector: str) -> Tag:
    """Return the element ``selector`` finds on ``page``; there must be one."""
    found = page.select_one(selector)
    assert isinstance(found, Tag), f"nothing is {selector}"
    return found


def text(page: Tag, selector: str) -> str:
    """Return the text of the element ``selector`` finds, its spaces made single."""
    return one(page, selector).get_text(" ", strip=True)


def value(page: Tag, selector: str) -> str:
    """Return the value of the input ``selector`` finds."""
    return str(one(page, selector).get("value", ""))
