"""Every page, warning and refusal translated so far, rendered in Malay: no English sentence left.

How English is found: the page's visible text and the attributes a person reads or hears
(``aria-label``, ``title``, ``alt``, ``placeholder``, an ``<option>``'s text, a button's
value) are split into words, and a word of :data:`ENGLISH` is English left on the page.
:data:`ENGLISH` holds common English words that are not Malay words and are not units:
function words ("the", "and", "of", "with", "from") that any English sentence has, and the
pages' own words ("torque", "patient", "device", "knee") that a half-translated sentence would
keep. Words Malay shares with English ("unit", "motor", "gear", "model", "set") are left out,
as are units and symbols (N·m, rpm, kg, m, s, "in" for inches), numbers, the product's name,
names and citations (de Leva 1996, J Biomech) are not in it, and text marked ``lang="en"``
(the switch's "English") is English on purpose, as is code (the closed-form equation the API
gives, shown as it is in ``<code>``) and a file's column names (``knee_flexion_deg``)
and a literal quoted as it is typed (a CSV header such as "Peak torque (Nm)"). The list is a
heuristic, not a dictionary: it catches a sentence left in English, since a sentence has a
function word, and may miss a lone label; the catalogue test (tests/app/test_catalogue.py)
checks the rest is translated.

A page not translated yet is named in :data:`NOT_YET`: its test is expected to fail (strict),
so it fails loudly, as a reminder to take it off the list, once the page is translated.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import Any

import pytest
from bs4 import BeautifulSoup, Tag
from fastapi.testclient import TestClient

from app.main import create_app
from app.settings import Settings
from tests.app.fit_profile import KNEE_HIP
from tests.app.web.motor_form import MOTOR_FORM
from tests.app.web.test_sizing_pages import _recording_csv

LOOPBACK = ("127.0.0.1", 50000)
#: The fit's test profile, its names and notes (typed by whoever set it up) in Malay.
PROFILE = {
    **KNEE_HIP,
    "name": "Eksoskeleton lutut-pinggul 12 kg",
    "device": {**KNEE_HIP["device"], "name": "Eksoskeleton ujian"},
    "actuators": {
        j: {**a, "motor": {**a["motor"], "name": "pemacu"}} for j, a in KNEE_HIP["actuators"].items()
    },
    "notes": "Profil ujian padanan.",
}

_WORDS = """
    the and of to is are was were be been with for from this that these those each or not by as it
    its which what when where who how than then into over under has have can may must will would
    should could all any every more less only also here there about after before between without
    within your you we our they their an if else do does yes enter choose check send see show shows
    give gives given needs need use used leave make fit fits peak rise stand standing seated sitting
    chair seat knee ankle hip thigh shank foot feet trunk leg legs mass height body patient patients
    device devices torque speed power motion phase safety factor ratio efficiency assist continuous
    rating ratings result results table value values file download upload recorded simulation
    balance answer joint joints actuator actuators many optional required default none nothing skip
    content form change calculate stored worn wears left right both one two three cent percent
    duration pace typical brisk slow very explicit advanced measured segment segments posture
    postures share supplies bilateral carries half gives report name names which whole remains empty
    point centre inertia length heel toe tip ahead behind negative female male sex selects tools
    colophon numbers sizing aid prescription motor's
"""
ENGLISH = frozenset(_WORDS.split())
#: Texts that are names, shown as they are in every language.
NAMES = ("STS Torque", "de Leva", "Winter", "Dempster", "J Biomech", "OpenSim", "Pinocchio")
#: The attributes a person reads or hears.
READ_ATTRIBUTES = ("aria-label", "title", "alt", "placeholder")

QUERY = "mass=75&mass_unit=kg&height=175&height_unit=cm&sex=male"
#: The simulation page's motors as its form first shows them for the default man, the knee's at 40 %
#: of its peak and continuous torque (tests/app/web/test_simulate_page.py's weak knee): a rise
#: that fails, so the page says why.
_MOTOR = "cont={cont}&{j}_peak={peak}&{j}_speed={speed}&{j}_ratio=100&{j}_eff=90&{j}_inertia=0&{j}_power="
WEAK_KNEE = "&".join(
    f"{j}_" + _MOTOR.format(j=j, cont=cont, peak=peak, speed=speed)
    for j, cont, peak, speed in (
        ("ankle", 0.213859, 0.311555, 1586.8),
        ("knee", 0.28673, 0.510116, 7572.12),
        ("hip", 0.845822, 1.47561, 10524.8),
    )
)
#: Each page and state: its name, then the address it is asked at.
PAGES = {
    "calculator, empty": "/",
    "calculator, refusals and questions": "/?mass=7x&height=17&height_unit=m&sex=&assist=0.3&gear=0",
    "calculator, heights": "/?mass=75&height_unit=ftin&sex=male",
    "calculator, results": f"/?{QUERY}",
    "calculator, with a device": f"/?{QUERY}&device=exoskeleton&dev_thigh_mass=2&dev_hat_mass=3",
    "calculator, with a prosthesis": f"/?{QUERY}&device=prosthesis&side=left&replaces=foot&dev_foot_mass=1.2",
    "calculator, impossible foot": f"/?{QUERY}&foot_heel=0.3&foot_toe=0.2",
    "calculator, cautions": "/?mass=140&height=175&height_unit=cm&sex=female&table=winter_2009&t1=0.1",
    "motor check, empty": "/motors",
    "motor check, patient": f"/motors?{QUERY}",
    "recorded rise, empty": "/recorded",
    "simulate, empty": "/simulate",
    "simulate, patient": f"/simulate?{QUERY}",
    "simulate, refusals": "/simulate?mass=abc&height=175&height_unit=cm&sex=male",
    "simulate, a motor too small": f"/simulate?{QUERY}&run=1&{WEAK_KNEE}&bandwidth=4&damping=1&rate=1000",
    "devices": "/devices",
    "devices, retired too": "/devices?retired=1",
    "new device profile": "/devices/new",
    "device profile, edit": "/devices/{id}/edit",
    "device profile, history": "/devices/{id}/history",
    "device profile, version 1": "/devices/{id}/versions/1",
    "device profile, retire": "/devices/{id}/retire",
    "device profile, sign in": "/devices/sign-in",
    "calculator, with a stored device": f"/?{QUERY}&profile={{id}}",
    "fit": f"/devices/{{id}}/fit?{QUERY}",
    "fit, empty": "/devices/{id}/fit",
    "fit, settings sheet": f"/devices/{{id}}/fit/sheet?{QUERY}",
    "population": "/population",
    "population, results": "/population?mass_min=50&mass_max=90&sex=female&pace=typical&cap_knee=100",
    "population, refusals": "/population?mass_min=90&mass_max=50&assist=0.3",
    "sweep": f"/sweep?{QUERY}",
}
#: The pages and states not translated yet, each with what is left in English and where it comes from.
#: The pages a form posts, each with what it sends: the motor check and a recorded rise, answered
#: and refused (the recording here is the modelled rise of the default man, as the sizing tests').
POSTED = {
    "motor check, results": (f"/motors?{QUERY}", MOTOR_FORM, None),
    "motor check, no motor": (f"/motors?{QUERY}", {"rises": "20", "stand": "30"}, None),
    "recorded rise, results": (f"/recorded?{QUERY}", {"cutoff": "4"}, "."),
    "recorded rise, refused file": (f"/recorded?{QUERY}", {"cutoff": "4"}, ","),
    "recorded rise, cut-off too high": (f"/recorded?{QUERY}", {"cutoff": "200"}, "."),
    "recorded rise, part too short": (f"/recorded?{QUERY}", {"cutoff": "4", "start": "1", "end": "1.2"}, "."),
    "recorded rise, part ends first": (f"/recorded?{QUERY}", {"cutoff": "4", "start": "2", "end": "1"}, "."),
    "recorded rise, start outside": (f"/recorded?{QUERY}", {"cutoff": "4", "start": "99"}, "."),
}
NOT_YET: dict[str, str] = {}


def english_left(html: str) -> list[str]:
    """Return each text of ``html`` a person reads that holds a word of :data:`ENGLISH`."""
    soup = BeautifulSoup(html, "html.parser")
    for hidden in soup.select("script, style, code, [lang=en]"):
        hidden.decompose()
    texts = [
        str(s) for s in soup.find_all(string=True) if s.parent is not None and s.parent.name != "[document]"
    ]
    for tag in soup.find_all(True):
        assert isinstance(tag, Tag)
        texts += [str(tag[a]) for a in READ_ATTRIBUTES if tag.has_attr(a)]
        if tag.name in ("input", "button") and tag.get("type") in ("submit", "button"):
            texts.append(str(tag.get("value", "")))
    left = []
    for text in texts:
        for name in NAMES:
            text = text.replace(name, "")
        text = re.sub(r'"[^"]*"', "", text)  # a literal quoted as typed: a CSV header, an example
        words = re.findall(r"[A-Za-z][A-Za-z_]*(?:'[a-z]+)?", text)
        if any(word.lower() in ENGLISH for word in words if "_" not in word):  # not a file's column
            left.append(" ".join(text.split()))
    return left


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    """A browser in Malay on the server's own machine (so it may edit), one device profile stored."""
    url = f"sqlite:///{tmp_path_factory.mktemp('malay') / 'profiles.sqlite3'}"
    with TestClient(create_app(Settings(database_url=url)), client=LOOPBACK, cookies={"lang": "ms"}) as c:
        made = c.post("/api/v1/devices", json=PROFILE)
        assert made.status_code == 201, made.text
        c.profile_id = made.json()["id"]  # type: ignore[attr-defined]
        yield c


def _param(name: str) -> Any:
    if name in NOT_YET:
        return pytest.param(name, marks=pytest.mark.xfail(strict=True, reason=f"not yet: {NOT_YET[name]}"))
    return name


@pytest.mark.parametrize("name", [_param(name) for name in PAGES])
def test_the_page_in_malay_has_no_english_left(client: TestClient, name: str) -> None:
    r = client.get(PAGES[name].replace("{id}", client.profile_id))  # type: ignore[attr-defined]
    assert r.status_code in (200, 422), r.text[:300]
    assert 'lang="ms"' in r.text[:200]
    assert english_left(r.text) == []


@pytest.mark.parametrize("name", [_param(name) for name in POSTED])
def test_the_posted_page_in_malay_has_no_english_left(client: TestClient, name: str) -> None:
    path, data, decimal = POSTED[name]
    files = None if decimal is None else {"file": ("rise.csv", _recording_csv(",", decimal), "text/csv")}
    r = client.post(path, data=data, files=files)
    assert r.status_code in (200, 422), r.text[:300]
    assert english_left(r.text) == []


def test_the_heuristic_finds_an_english_sentence_and_passes_malay() -> None:
    assert english_left("<p>Enter the body mass.</p>") == ["Enter the body mass."]
    assert english_left('<p>Masukkan jisim badan.</p><a lang="en">English</a>') == []
    assert english_left('<input aria-label="Patient, motion and device">') == ["Patient, motion and device"]
    assert english_left("<p>150.2 N·m, 3000 rpm, 1.75 m, 5 ft 9 in, de Leva 1996</p>") == []


def test_the_simulation_that_fails_says_why_in_malay(client: TestClient) -> None:
    soup = BeautifulSoup(client.get(PAGES["simulate, a motor too small"]).text, "html.parser")
    reasons = [li.get_text() for li in soup.select("#reasons li")]
    assert reasons
    assert reasons[0].startswith("Motor lutut mencapai had torknya dahulu")
