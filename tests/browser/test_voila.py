"""The flagship comparison notebooks render as standalone Voilà pages (no code shown)."""

from __future__ import annotations

import pathlib
import sys

import pytest

from .conftest import notebook_server

ROOT = pathlib.Path(__file__).resolve().parents[2]
FLAGSHIPS = [n for n in ("07_cloth", "04_crowds") if (ROOT / "notebooks" / f"{n}.ipynb").exists()]
if not FLAGSHIPS:  # until those lectures exist, check the page machinery on 01_blending
    FLAGSHIPS = ["01_blending"]

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def voila_server(browser):
    pytest.importorskip("voila", reason="voila is not installed; Voilà checks skipped")

    def argv(work, port):
        return [sys.executable, "-m", "voila", "--no-browser", f"--port={port}",
                "--Voila.ip=127.0.0.1", str(work / "notebooks")]

    with notebook_server("voila", argv) as url:
        yield url


@pytest.mark.parametrize("name", FLAGSHIPS)
def test_voila_renders(browser, voila_server, screenshot_dir, name):
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    try:
        page.goto(f"{voila_server}/voila/render/{name}.ipynb", timeout=300_000)
        page.wait_for_selector(".widget-slider", timeout=300_000)
        page.wait_for_timeout(1000)
        text = page.inner_text("body")
        assert "Traceback" not in text, f"{name}: error in the Voilà page"
        assert page.locator(".widget-slider").count() > 0
        assert page.evaluate("() => [...document.images].filter(i => i.naturalWidth > 0).length") > 0
        page.screenshot(path=str(screenshot_dir / f"voila-{name}.png"))
    finally:
        page.close()
