"""The flagship comparison notebooks render as standalone Voilà pages (no code shown)."""

from __future__ import annotations

import os
import pathlib
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request

import pytest

from .conftest import free_port

ROOT = pathlib.Path(__file__).resolve().parents[2]
FLAGSHIPS = [n for n in ("07_cloth", "04_crowds") if (ROOT / "notebooks" / f"{n}.ipynb").exists()]
if not FLAGSHIPS:  # until those lectures exist, check the page machinery on 01_blending
    FLAGSHIPS = ["01_blending"]

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def voila_server(browser):
    pytest.importorskip("voila", reason="voila is not installed; Voilà checks skipped")
    work = pathlib.Path(tempfile.mkdtemp(prefix="anim-course-voila-"))
    shutil.copytree(ROOT / "notebooks", work / "notebooks")
    port = free_port()
    env = dict(os.environ, ANIM_COURSE_PYVISTA_BACKEND="static")
    env.pop("ANIM_COURSE_TESTING", None)
    log = open(work / "voila.log", "w")
    proc = subprocess.Popen(
        [sys.executable, "-m", "voila", "--no-browser", f"--port={port}", "--Voila.ip=127.0.0.1",
         "--VoilaConfiguration.file_whitelist=['.*']", str(work / "notebooks")],
        stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    url = f"http://127.0.0.1:{port}"
    for _ in range(120):
        try:
            urllib.request.urlopen(url, timeout=2)
            break
        except Exception:
            if proc.poll() is not None:
                raise RuntimeError((work / "voila.log").read_text()[-2000:])
            time.sleep(0.5)
    yield url
    os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
    log.close()
    shutil.rmtree(work, ignore_errors=True)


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
