"""Chart labels in Chromium: big enough on a phone and on paper, and clear of each other (issue 29, item 3).

A chart's SVG is scaled to its width, so a label's size on screen is its font size times the
drawn width over the viewBox's: measured here as Chromium lays the page out.
"""

from __future__ import annotations

from typing import Any

import pytest

from tests.app.web import chromium

RESULT = "/?mass=75&height=175&sex=male"
#: 8 pt in CSS px (1 pt = 4/3 px); an A4 page less the report's 12 mm side margins, in CSS px.
PRINT_MIN_PX, A4_CONTENT_PX = 8 * 4 / 3, 703
#: Each chart's smallest label as drawn, and the boxes of its labels that intersect.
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
  return {
    chart: svg.getAttribute('aria-labelledby'),
    smallest: Math.min(...texts.map(t => parseFloat(getComputedStyle(t).fontSize) * k)),
    clash: clash,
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
