"""The flagship comparison notebooks render as standalone Voilà pages (no code shown)."""

from __future__ import annotations

import pathlib
import re
import sys

import pytest

from .conftest import notebook_server, offline_page

ROOT = pathlib.Path(__file__).resolve().parents[2]
FLAGSHIPS = [n for n in ("07_cloth", "04_crowds") if (ROOT / "notebooks" / f"{n}.ipynb").exists()]
if not FLAGSHIPS:  # until those lectures exist, check the page machinery on 01_blending
    FLAGSHIPS = ["01_blending"]

# Voilà's stock "lab" template links Font Awesome from a CDN; offline the link is refused
# and the page must work without it. No other request may leave the machine.
VOILA_OWN_CDN = re.compile(r"^https://cdn\.jsdelivr\.net/npm/@fortawesome/fontawesome-free")

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def voila_server(browser):
    pytest.importorskip("voila", reason="voila is not installed; Voilà checks skipped")

    def argv(work, port):
        return [sys.executable, "-m", "voila", "--no-browser", f"--port={port}",
                "--Voila.ip=127.0.0.1", "--show_tracebacks=True", str(work / "notebooks")]

    with notebook_server("voila", argv) as url:
        yield url


VISIBLE_SLIDER = """() => [...document.querySelectorAll('.widget-slider')]
                           .some(e => e.offsetParent !== null)"""
ERROR_OUTPUTS = """() => [...document.querySelectorAll('.jp-OutputArea-output')]
                         .filter(e => /Traceback|Error:|There was an error/.test(e.textContent))
                         .map(e => e.textContent.slice(0, 400))"""


@pytest.mark.parametrize("name", FLAGSHIPS)
def test_voila_renders(browser, voila_server, screenshot_dir, name):
    page = offline_page(browser, viewport={"width": 1400, "height": 1000})

    def diagnosis(what):
        body = page.evaluate("() => document.body ? document.body.innerText.slice(0, 1500) : ''")
        return (f"{name}: {what}\n-- page text --\n{body}\n-- script errors --\n"
                f"{page.script_errors[:5]}\n-- refused outside requests --\n"
                f"{page.outside_requests[:5]}\n-- Voilà log --\n{voila_server.log_tail()}")

    try:
        # Voilà runs the whole notebook before the page finishes loading
        page.goto(f"{voila_server}/voila/render/{name}.ipynb", timeout=240_000)
        try:
            page.wait_for_function(VISIBLE_SLIDER, timeout=120_000)
        except Exception:
            raise AssertionError(diagnosis("no widget slider became visible within 120 s")) from None
        page.wait_for_timeout(1000)
        errors = page.evaluate(ERROR_OUTPUTS)
        assert not errors, diagnosis(f"error output in the Voilà page: {errors}")
        assert page.evaluate(
            "() => [...document.images].filter(i => i.naturalWidth > 0).length") > 0, \
            diagnosis("no figure rendered")
        foreign = [u for u in page.outside_requests if not VOILA_OWN_CDN.match(u)]
        assert not foreign, diagnosis(f"requests left the machine: {foreign[:5]}")
        page.screenshot(path=str(screenshot_dir / f"voila-{name}.png"))
    finally:
        page.close()
