"""Chart labels in Chromium: big enough on a phone and on paper, and clear of each other (issue 29, item 3).

A chart's SVG is scaled to its width, so a label's size on screen is its font size times the
drawn width over the viewBox's: measured here as Chromium lays the page out.
"""

from __future__ import annotations

from typing import Any

import pytest

from tests.app.web import chromium

pytestmark = pytest.mark.browser

RESULT = "/?mass=75&height=175&sex=male"
#: 8 pt in CSS px (1 pt = 4/3 px); an A4 page less the report's 12 mm side margins, in CSS px.
PRINT_MIN_PX, A4_CONTENT_PX = 8 * 4 / 3, 703
#: Each chart's smallest label as drawn, the boxes of its labels that intersect, and its labels
#: that reach past its edge (cut off).
MEASURE = """(selector) => [...document.querySelectorAll(selector)].map(svg => {
  const k = svg.getBoundingClientRect().width / svg.viewBox.baseVal.width;
  const texts = [...svg.querySelectorAll('text')];
  const boxes = texts.map(t => [t.textContent, t.getBoundingClientRect()]);
  const clash = [];
  for (let i = 0; i < boxes.length; i++) for (let j = i + 1; j < boxes.length; j++) {
    const [a, b] = [boxes[i][1], boxes[j][1]];
    if (a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom)
      clash.push(boxes[i][0] + ' / ' + boxes[j][0]);
  }
  const frame = svg.getBoundingClientRect();
  const out = (b) => b.left < frame.left - 0.5 || b.right > frame.right + 0.5
    || b.top < frame.top - 0.5 || b.bottom > frame.bottom + 0.5;
  const outside = boxes.filter(([, b]) => out(b));
  return {
    chart: svg.getAttribute('aria-labelledby'),
    smallest: Math.min(...texts.map(t => parseFloat(getComputedStyle(t).fontSize) * k)),
    clash: clash,
    outside: outside.map(([text]) => text),
  };
})"""
FIGURES = ".figures svg.chart"


def _measured(browser: Any, server: str, width: int, media: str = "screen") -> list[dict[str, Any]]:
    with chromium.opened(browser, width=width) as page:
        page.goto(f"{server}{RESULT}")
        page.emulate_media(media=media)
        charts: list[dict[str, Any]] = page.evaluate(MEASURE, FIGURES)
    assert len(charts) == 2  # the moments and the postures
    return charts


def test_a_results_chart_labels_are_11_px_at_least_on_a_390_px_screen(browser: Any, server: str) -> None:
    for chart in _measured(browser, server, 390):
        assert chart["smallest"] >= 11, chart


def test_a_results_chart_labels_are_8_pt_at_least_when_printed(browser: Any, server: str) -> None:
    for chart in _measured(browser, server, A4_CONTENT_PX, "print"):
        assert chart["smallest"] >= PRINT_MIN_PX, chart


@pytest.mark.parametrize(("width", "media"), [(390, "screen"), (1100, "screen"), (A4_CONTENT_PX, "print")])
def test_no_two_labels_of_a_results_chart_overlap(browser: Any, server: str, width: int, media: str) -> None:
    # Among them "heel" on the centre of pressure's scale and "Seated" under the first posture.
    for chart in _measured(browser, server, width, media):
        assert chart["clash"] == [], chart


#: The sizing pages' charts, each page with its patient: the sweep's two, the simulation's angles
#: and torque limits, a recording's angles (with the result's two figures) and the population's three maps.
SIZING = {
    "sweep": ("/sweep?mass=75&height=175&sex=male", 2),
    "simulate": ("/simulate?mass=75&height=175&sex=male", 2),
    "recorded": ("/recorded?mass=75&height=175&sex=male", 3),
    "population": (
        "/population?mass_min=40&mass_max=140&height_min=150&height_max=200&sex=male&pace=typical",
        3,
    ),
}


def _recording() -> bytes:
    """Return a CSV recording of the modelled rise (joint-space minimum jerk), unfiltered."""
    import numpy as np

    from estimator.estimate.compute import estimate
    from estimator.estimate.inputs import EstimateInput

    model = estimate(EstimateInput(75.0, 1.75, "male", trajectory="joint_minimum_jerk")).scenario
    t = np.arange(0.0, model.duration_s + 1e-9, 0.01)
    angles = np.degrees(model.motion_at(t).q)
    rows = [f"{a:.4f},{b:.6f},{c:.6f},{d:.6f}" for a, (b, c, d) in zip(t, angles, strict=True)]
    return "\n".join(["time_s,ankle_dorsiflexion_deg,knee_flexion_deg,hip_flexion_deg", *rows]).encode()


def _sizing_charts(browser: Any, server: str, name: str, width: int, media: str) -> list[dict[str, Any]]:
    """Return the measures of page ``name``'s charts (:data:`SIZING`) drawn ``width`` px wide."""
    url, count = SIZING[name]
    with chromium.opened(browser, width=width) as page:
        page.goto(f"{server}{url}")
        if name == "recorded":
            page.set_input_files(
                "#file", files=[{"name": "rise.csv", "mimeType": "text/csv", "buffer": _recording()}]
            )
            page.fill("#cutoff", "0")
            page.fill("#seat_off", "0.7")
            with page.expect_navigation():
                page.click("form#recorded button[type=submit]")
        page.emulate_media(media=media)
        charts: list[dict[str, Any]] = page.evaluate(MEASURE, "main svg.chart")
    assert len(charts) == count, charts
    return charts


PAGES = [pytest.param(name, marks=[pytest.mark.pinocchio] if name == "simulate" else []) for name in SIZING]


@pytest.mark.parametrize("name", PAGES)
def test_a_sizing_pages_chart_labels_are_11_px_on_a_phone_and_8_pt_printed(
    browser: Any, server: str, name: str
) -> None:
    for chart in _sizing_charts(browser, server, name, 390, "screen"):
        assert chart["smallest"] >= 11, chart
    for chart in _sizing_charts(browser, server, name, A4_CONTENT_PX, "print"):
        assert chart["smallest"] >= PRINT_MIN_PX, chart


@pytest.mark.parametrize("name", PAGES)
@pytest.mark.parametrize(("width", "media"), [(390, "screen"), (1100, "screen"), (A4_CONTENT_PX, "print")])
def test_no_two_labels_of_a_sizing_pages_chart_overlap(
    browser: Any, server: str, name: str, width: int, media: str
) -> None:
    # Among them the sweep's axis title on its top tick; none cut off at the chart's edge either.
    for chart in _sizing_charts(browser, server, name, width, media):
        assert chart["clash"] == [], chart
        assert chart["outside"] == [], chart
