"""Helpers of the browser tests: the Chromium they drive, the API to compare with, what they check.

The fixtures (a live server, the browser, a page that records its requests) are in
tests/app/web/conftest.py.
"""

from __future__ import annotations

import json
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from pypdf import PdfReader

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"]
AXE_RULES = {"runOnly": {"type": "tag", "values": ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "wcag22aa"]}}


@contextmanager
def opened(browser: Any, width: int = 390, height: int = 844, **options: Any) -> Iterator[Any]:
    """Yield a page in a browser context of its own, ``width`` x ``height`` (a phone's by default)."""
    context = browser.new_context(viewport={"width": width, "height": height}, **options)
    try:
        yield context.new_page()
    finally:
        context.close()


def api(server: str, request: dict[str, Any]) -> dict[str, Any]:
    """Return the API's estimate of ``request`` from the live ``server``."""
    req = urllib.request.Request(
        f"{server}/api/v1/estimate",
        data=json.dumps(request).encode(),
        headers={"Content-Type": "application/json"},
    )
    with urllib.request.urlopen(req, timeout=10) as r:
        result: dict[str, Any] = json.load(r)
    return result


def rated(page: Any, joint: str) -> float:
    """Return the rated peak torque the page shows for ``joint``. [N*m]"""
    text = page.locator(f"#ratings tr[data-joint={joint}] td[data-field=rated_peak_torque_nm]").inner_text()
    return float(text.split()[0])


def asked_about_30_percent(page: Any) -> Any:
    """Send the calculator's form with its assist typed as 0.3; return the question it asks.

    Checked: the page asks "Did you mean 30 %?" and computes nothing until it is answered.
    """
    page.fill("#assist", "0.3")
    page.click("form#calculator button[type=submit]")
    question = page.locator("#assist-error")
    question.wait_for()
    assert question.inner_text().startswith("Did you mean 30 %?")
    assert page.locator("#results").count() == 0  # nothing computed until answered
    return question


def serious(page: Any) -> list[str]:
    """Return the page's serious and critical axe-core violations of WCAG 2.2 A/AA."""
    from axe_playwright_python.sync_playwright import Axe

    violations = Axe().run(page, options=AXE_RULES).response["violations"]
    return [f"{v['id']}: {v['help']}" for v in violations if v["impact"] in ("serious", "critical")]


def overflow(page: Any) -> list[str]:
    """Return the elements whose right edge lies beyond the viewport, and the page's width."""
    return list(
        page.evaluate(
            """() => {
              const out = [];
              if (document.documentElement.scrollWidth > innerWidth)
                out.push('scrollWidth ' + document.documentElement.scrollWidth);
              for (const e of document.body.querySelectorAll('*')) {
                const r = e.getBoundingClientRect();
                if (r.width > 0 && r.right > innerWidth + 0.5)
                  out.push(e.tagName + '#' + e.id + '.' + e.className + ' ' + Math.round(r.right));
              }
              return out;
            }"""
        )
    )


def printed(page: Any, tmp_path: Path) -> list[Any]:
    """Return the pages of the page printed to A4, as the print dialog would."""
    page.emulate_media(media="print")
    page.pdf(path=str(tmp_path / "report.pdf"), format="A4", print_background=True)
    return list(PdfReader(str(tmp_path / "report.pdf")).pages)
