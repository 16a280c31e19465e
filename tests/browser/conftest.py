"""Fixtures for real-browser tests: JupyterLab on loopback driven by Debian's Chromium.

The tests are skipped (not failed), with the reason, only when no Chromium binary or no
Playwright package can be found. JupyterLab serves a temporary copy of the notebooks, so
running them in the browser never writes outputs into the repository.
"""

from __future__ import annotations

import contextlib
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run"]


def chromium_path() -> str | None:
    for name in (os.environ.get("ANIM_COURSE_CHROMIUM"), "chromium", "chromium-browser",
                 "/usr/bin/chromium"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="session")
def browser():
    exe = chromium_path()
    if exe is None:
        pytest.skip("no Chromium found (apt-get install chromium); browser tests skipped")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright is not installed (pip install playwright); browser tests skipped")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        yield b
        b.close()


LOOPBACK = ("http://127.0.0.1", "ws://127.0.0.1", "data:", "about:", "blob:")


def offline_page(browser, **kwargs):
    """A new page on which every request to another host is refused at once.

    The course runs offline. A network that drops packets (rather than refusing them)
    would otherwise leave a request to an outside host pending for minutes, and a
    stylesheet pending in a page's head holds back every script after it. Refusing such
    requests makes each page behave as on a machine with no network, and the refused
    addresses are kept in ``page.outside_requests`` for the test to check.
    """
    page = browser.new_page(**kwargs)
    page.outside_requests = []
    page.script_errors = []

    def refuse(route):
        page.outside_requests.append(route.request.url)
        route.abort("internetdisconnected")

    page.route(lambda url: not url.startswith(LOOPBACK), refuse)
    page.on("pageerror", lambda e: page.script_errors.append(str(e)))
    return page


@pytest.fixture(scope="session")
def screenshot_dir():
    d = pathlib.Path(tempfile.mkdtemp(prefix="anim-course-shots-"))
    print(f"\nbrowser screenshots: {d}")
    return d


class ServerURL(str):
    """The base URL of a test server, which also knows where the server writes its log."""

    log_path: pathlib.Path
    work: pathlib.Path  # the temporary folder served (it holds notebooks/)

    def log_tail(self, n_chars=3000):
        try:
            return self.log_path.read_text(errors="replace")[-n_chars:]
        except OSError as exc:
            return f"(no server log: {exc})"


@contextlib.contextmanager
def notebook_server(name, argv, probe="/", env=None):
    """Run a server over a temporary copy of notebooks/ on a free loopback port.

    ``argv(work, port)`` gives the command line. Yields the base URL; on exit the server
    (and its kernels) is stopped by its process group id and the copy is removed.
    """
    work = pathlib.Path(tempfile.mkdtemp(prefix=f"anim-course-{name}-"))
    shutil.copytree(ROOT / "notebooks", work / "notebooks")
    port = free_port()
    env = dict(os.environ if env is None else env, ANIM_COURSE_PYVISTA_BACKEND="static")
    env.pop("ANIM_COURSE_TESTING", None)
    # the kernels import the library of this checkout (a shared virtualenv's editable
    # install may point at another one: a worktree's browser tests would run main's code)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(ROOT)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    log_path = work / f"{name}.log"
    log = open(log_path, "w")
    proc = subprocess.Popen(argv(work, port), stdout=log, stderr=subprocess.STDOUT, env=env,
                            start_new_session=True)
    url = ServerURL(f"http://127.0.0.1:{port}")
    url.log_path = log_path
    url.work = work
    try:
        deadline = time.time() + 90
        while True:
            try:
                urllib.request.urlopen(url + probe, timeout=2)
                break
            except Exception:
                if proc.poll() is not None:
                    raise RuntimeError(f"{name} exited: {log_path.read_text()[-2000:]}")
                if time.time() > deadline:
                    raise RuntimeError(f"{name} did not start within 90 s")
                time.sleep(0.5)
        yield url
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
        log.close()
        shutil.rmtree(work, ignore_errors=True)


def lab_argv(work, port):
    """The command line of a JupyterLab on 127.0.0.1 with no token, serving ``work``."""
    return [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--ip", "127.0.0.1",
            "--port", str(port), "--ServerApp.token=", "--ServerApp.password=",
            "--ServerApp.disable_check_xsrf=True", "--allow-root", "--LabApp.news_url=",
            f"--ServerApp.root_dir={work}"]


@pytest.fixture(scope="session")
def lab_server():
    """JupyterLab on 127.0.0.1, no token, serving a copy of notebooks/."""
    with notebook_server("lab", lab_argv, probe="/api/status") as url:
        yield url


@pytest.fixture(scope="session")
def quick_lab_server():
    """JupyterLab as :func:`lab_server`, its kernels at the test suite's problem sizes.

    For Run All of every notebook (tests/browser/test_jupyterlab*.py): what is checked
    there (no error shown, widgets render, the main slider changes the panel) does not
    depend on the sizes, and the full ones cost CI minutes (04_crowds: 155 s instead of
    about 40). The tests of particular panels keep :func:`lab_server` (full sizes).
    """
    env = dict(os.environ, ANIM_COURSE_QUICK="1")
    with notebook_server("lab-quick", lab_argv, probe="/api/status", env=env) as url:
        yield url


# --- helpers for tests that drive widgets -------------------------------------------------

#: Installed on a picture (an ``<img>``) by :func:`frame_timer`: in the page's own clock,
#: when each key was pressed and when each new picture of the ``<img>`` was on screen.
_FRAME_TIMER_JS = """(img) => {
  const rec = window.__frameTimer = window.__frameTimer || {keys: [], shown: []};
  if (img.__frameTimer) return;
  img.__frameTimer = true;
  // the key event's own time stamp: when the key was pressed, not when the page got to it
  document.addEventListener('keydown', e => rec.keys.push(e.timeStamp), true);
  new MutationObserver(() => {
    const arrived = performance.now();      // the widget set the new picture's src
    const done = () => {                    // after the next frame's rendering steps
      requestAnimationFrame(() => {
        const ch = new MessageChannel();
        ch.port1.onmessage = () => rec.shown.push([arrived, performance.now()]);
        ch.port2.postMessage(0);
      });
    };
    img.decode().then(done, done);
  }).observe(img, {attributes: true, attributeFilter: ['src']});
}"""


def frame_timer(image):
    """Start timing key presses against new pictures of ``image`` (a Playwright locator).

    Measured inside the page, so nothing polls the page while a frame is on its way:
    from the key event's time stamp to the first rendering of the page after the new
    picture is decoded (what the student sees). Returns ``press(handle, key)``, which
    presses ``key`` on the locator ``handle``, waits for the new picture and returns
    ``(total_ms, arrived_ms)``: key to picture on screen, and key to the picture's
    message reaching the page.
    """
    page = image.page
    image.evaluate(_FRAME_TIMER_JS)

    def press(handle, key, timeout_s=30.0):
        n = page.evaluate("() => window.__frameTimer.shown.length")
        handle.press(key)
        page.evaluate("""([n, ms]) => new Promise((ok, fail) => {
            const t0 = performance.now();
            const look = () => window.__frameTimer.shown.length > n ? ok()
                : performance.now() - t0 > ms ? fail(new Error('no new picture'))
                : setTimeout(look, 50);
            look(); })""", [n, 1e3 * timeout_s])
        key_t, (arrived, shown) = page.evaluate(
            "n => [window.__frameTimer.keys.at(-1), window.__frameTimer.shown[n]]", n)
        return shown - key_t, arrived - key_t

    return press


def write_notebook(path, cells):
    """Write a notebook of code cells (each a string) for a test to open."""
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells = [nbformat.v4.new_code_cell(c) for c in cells]
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, str(path))
    return path


def lab_run_all(page, url, relpath, *, workspace="kit", timeout_s=180):
    """Open ``relpath`` (relative to the served folder) in JupyterLab, Run All, wait for idle."""
    page.goto(f"{url}/lab/workspaces/{workspace}/tree/{relpath}?reset")
    page.wait_for_selector("text=| Idle", timeout=90_000)
    page.click("li.lm-MenuBar-item:has-text('Run')")
    page.click("li.lm-Menu-item[data-command='runmenu:run-all']")
    page.wait_for_timeout(1000)
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        pending = page.evaluate(
            """() => [...document.querySelectorAll('.jp-Notebook .jp-CodeCell .jp-InputPrompt')]
                      .filter(e => { const t = e.textContent.trim();
                                     return t.includes('*') || t === '[ ]:' || t === ''; }).length""")
        if pending == 0 and page.locator("text=| Idle").count() > 0:
            return
        page.wait_for_timeout(500)
    raise AssertionError(f"{relpath}: cells still running after {timeout_s} s")


def rerun_cell(page, index, *, timeout_ms=30_000):
    """Run code cell ``index`` (0-based) again and wait for its new output."""
    cell = page.locator(".jp-Notebook .jp-CodeCell").nth(index)
    cell.locator(".jp-InputArea-editor").click()
    page.keyboard.press("Control+Enter")
    page.wait_for_timeout(300)
    page.wait_for_function(
        """(i) => { const c = document.querySelectorAll('.jp-Notebook .jp-CodeCell')[i];
                    return c && !c.querySelector('.jp-InputPrompt').textContent.includes('*'); }""",
        arg=index, timeout=timeout_ms)
    return cell.locator(".jp-OutputArea").inner_text()


def slider_readouts(locator):
    """The numbers the sliders inside ``locator`` show, by their labels."""
    return locator.evaluate(
        """(root) => Object.fromEntries([...root.querySelectorAll('.widget-slider')].map(s =>
             [s.querySelector('label').textContent.trim(),
              s.querySelector('.widget-readout').textContent.trim()]))""")


def picture_box(image):
    """Where a panel's picture is on the page, and its pixel size: (x, y, w, h, W, H)."""
    image.scroll_into_view_if_needed()
    box = image.bounding_box()
    W, H = image.evaluate("i => [i.naturalWidth, i.naturalHeight]")
    return box["x"], box["y"], box["width"], box["height"], W, H


def drag(page, image, start, end, *, steps=10, pause_ms=40):
    """Drag with the mouse on a panel's picture from ``start`` to ``end``.

    ``start`` and ``end`` are pixels of the picture (origin top left, as
    ``FigurePanel.data_to_pixel`` gives them in the kernel; print them from a cell to
    read them in the test). The picture may be displayed at another size than its
    pixel size: the positions are scaled to where it is shown. Returns the page
    positions used.
    """
    x, y, w, h, W, H = picture_box(image)

    def on_page(p):
        return x + (p[0] + 0.5) * w / W, y + (p[1] + 0.5) * h / H

    (x0, y0), (x1, y1) = on_page(start), on_page(end)
    page.mouse.move(x0, y0)
    page.wait_for_timeout(pause_ms)
    page.mouse.down()
    page.wait_for_timeout(pause_ms)
    for k in range(1, steps + 1):
        page.mouse.move(x0 + (x1 - x0) * k / steps, y0 + (y1 - y0) * k / steps)
        page.wait_for_timeout(pause_ms)  # let the throttled moves through
    page.mouse.up()
    return (x0, y0), (x1, y1)
