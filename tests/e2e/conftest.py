"""End-to-end fixtures: Debian's chromium driven by Playwright against the real backend.

The backend is the ``live_server`` of tests/conftest.py (uvicorn on a free port), serving the
built dashboard (``make test`` builds ``frontend/dist`` and installs ``/usr/bin/chromium``
first). Screenshots are kept in tests/artifacts/.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest
from playwright.sync_api import Browser, ConsoleMessage, Page, Playwright, sync_playwright

REPO = Path(__file__).resolve().parents[2]
ARTIFACTS = REPO / "tests" / "artifacts"
CHROMIUM = os.environ.get("ORBITWRIGHT_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run",
    # WebGL for the viser view, in software
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
]
VIEWPORT = {"width": 1280, "height": 800}


@pytest.fixture(scope="session")
def dashboard(live_server: str) -> str:
    """Base URL of the backend, which serves the built dashboard at /."""
    if not (REPO / "frontend" / "dist" / "index.html").is_file():
        pytest.fail("frontend/dist is missing: build it with `make frontend` (make test does)")
    return live_server


@pytest.fixture(scope="session")
def playwright() -> Iterator[Playwright]:
    with sync_playwright() as p:
        yield p


@pytest.fixture(scope="session")
def browser(playwright: Playwright) -> Iterator[Browser]:
    if not Path(CHROMIUM).is_file():
        pytest.fail(f"{CHROMIUM} is missing: `make test` installs Debian's chromium")
    b = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
    yield b
    b.close()


class PageErrors(list[str]):
    """Uncaught errors and console errors of a page."""


@pytest.fixture()
def page(browser: Browser) -> Iterator[Page]:
    """A fresh tab at 1280×800; the test fails on an uncaught error in the page."""
    context = browser.new_context(viewport=VIEWPORT, accept_downloads=True)
    p = context.new_page()
    errors = PageErrors()

    def console(m: ConsoleMessage) -> None:
        if m.type == "error" and "Failed to load resource" not in m.text:
            errors.append(m.text)

    p.on("pageerror", lambda e: errors.append(str(e)))
    p.on("console", console)
    yield p
    context.close()
    assert not errors, f"errors in the page: {errors}"


def open_dashboard(page: Page, url: str, query: str = "") -> None:
    """Open the dashboard and wait for its first analysis."""
    page.goto(f"{url}/{query}")
    page.wait_for_function(
        """document.body.dataset.analysisSeq !== undefined &&
           document.getElementById('map-plot').dataset.analysisSeq ===
           document.body.dataset.analysisSeq""", timeout=30_000)


def wait_for_new_analysis(page: Page, seq: str) -> str:
    """Wait for the analysis after ``seq`` to be drawn, map included; returns its number."""
    page.wait_for_function(
        f"""document.body.dataset.analysisSeq !== '{seq}' &&
           document.getElementById('map-plot').dataset.analysisSeq ===
           document.body.dataset.analysisSeq""", timeout=30_000)
    return str(page.evaluate("document.body.dataset.analysisSeq"))


def artifact(name: str) -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS / name
