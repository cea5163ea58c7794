"""An upload over the server's limits is refused on its page, in words, not as problem JSON (issue 29)."""

from __future__ import annotations

from bs4 import BeautifulSoup
from fastapi.testclient import TestClient

from app.main import create_app
from app.settings import Settings

QUERY = "mass=75&height=175&sex=male"
HEADER = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio\n"
#: A motor list of about 4.6 kB: over a 2 kB body limit, under the file limits.
MOTORS = {"file": ("m.csv", HEADER + "EC45,0.3,2.5,6000,100\n" * 200, "text/csv")}
LIMITS = Settings(max_body_bytes=2000, max_csv_bytes=100_000, max_upload_bytes=100_000, access_log=False)
small = TestClient(create_app(LIMITS))
WHOLE_FORM = "The upload is larger than this server takes in one form (0.002 MB): choose a shorter file."


def _file_error(html: str) -> str:
    element = BeautifulSoup(html, "html.parser").select_one("#file-error")
    assert element is not None
    return " ".join(element.get_text().split())


def test_a_motor_list_over_the_body_limit_gets_the_page_and_words() -> None:
    r = small.post(f"/motors?{QUERY}", data={"rises": "20", "stand": "30"}, files=MOTORS)
    assert r.status_code == 413
    assert r.headers["content-type"].startswith("text/html")
    assert _file_error(r.text) == WHOLE_FORM
    summary = BeautifulSoup(r.text, "html.parser").select(".error-summary li")
    assert [li.get_text() for li in summary] == [WHOLE_FORM]


def test_a_recording_over_the_body_limit_gets_the_page_and_words() -> None:
    r = small.post(f"/recorded?{QUERY}", data={"cutoff": "4"}, files=MOTORS)
    assert r.headers["content-type"].startswith("text/html")
    assert _file_error(r.text) == WHOLE_FORM


def test_the_api_still_answers_a_problem() -> None:
    r = small.post("/api/v1/motor-check/csv", data={"request": "{}"}, files=MOTORS)
    assert r.status_code == 413
    assert r.headers["content-type"] == "application/problem+json"
