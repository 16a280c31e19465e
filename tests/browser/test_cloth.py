"""07_cloth, the flagship, in JupyterLab at its defaults: when the side-by-side panel first
appears the explicit sheet has visibly blown up next to the calm implicit one, and the panel
redraws a frame quickly (the time, key press to new picture on screen, is measured inside
the page and printed; benchmarks/browser_cloth_frame.py gives the figure against a baseline)."""

from __future__ import annotations

import io
import os
import time

import numpy as np
import pytest

from .conftest import frame_timer, offline_page, slider_readouts
from .test_jupyterlab import run_all

pytestmark = pytest.mark.browser


def picture(locator):
    """The rendered image of an element, as floats in [0, 1], shape (H, W, 3)."""
    from matplotlib import image

    return image.imread(io.BytesIO(locator.screenshot()), format="png")[..., :3]


def pictures_differ(a, b):
    """Mean absolute pixel difference between the explicit and the implicit pictures."""
    h, w = min(a.shape[0], b.shape[0]), min(a.shape[1], b.shape[1])
    return float(np.abs(a[:h, :w] - b[:h, :w]).mean())


def src(img):
    return img.evaluate("e => e.src")


def wait_for_new_src(img, before, limit_s=30.0):
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < limit_s:
        if src(img) != before:
            return time.perf_counter() - t0
        time.sleep(0.01)
    raise AssertionError(f"the panel did not redraw within {limit_s:g} s")


def test_cloth_comparison_shows_the_blow_up_at_first_sight(browser, lab_server, screenshot_dir):
    page = offline_page(browser, viewport={"width": 1400, "height": 1000})
    try:
        run_all(page, lab_server, "07_cloth.ipynb", timeout_s=400)
        out = page.locator(".jp-OutputArea-output").filter(
            has=page.locator("button:has-text('Run')")).first
        out.scroll_into_view_if_needed()
        page.wait_for_timeout(1500)                           # let the cell render in view
        exp_img, img = out.locator("img").nth(0), out.locator("img").nth(1)   # one per method
        img.scroll_into_view_if_needed()
        assert "blew up at step" in out.text_content()        # the readout names the step
        at_defaults = pictures_differ(picture(exp_img), picture(img))
        page.screenshot(path=str(screenshot_dir / "07_cloth-defaults.png"))
        # back to the flat start: both sheets are the same picture
        handle = out.locator(".widget-slider:has-text('frame') .noUi-handle").first
        handle.focus()
        before, before_exp = src(img), src(exp_img)
        handle.press("Home")
        wait_for_new_src(img, before)
        wait_for_new_src(exp_img, before_exp)
        at_start = pictures_differ(picture(exp_img), picture(img))
        assert at_defaults > 3 * at_start and at_defaults - at_start > 0.005, (
            f"explicit vs implicit pixel difference {at_defaults:.4f} at the defaults, "
            f"{at_start:.4f} at the flat start")
        # one frame forward, several times: from the key press to the new picture on
        # screen, timed inside the page (nothing polls the page while a frame is on its way)
        press = frame_timer(img)
        times = []
        for _ in range(7):
            times.append(press(handle, "ArrowRight"))
            page.wait_for_timeout(500)                        # the trailing messages settle
        ms = float(np.median([t for t, _ in times]))
        arrived = float(np.median([a for _, a in times]))
        load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
        print(f"\n07_cloth: implicit panel update per frame (32x32 cells) {ms:.0f} ms in the "
              f"browser, key to picture on screen (its message reached the page after "
              f"{arrived:.0f} ms; load average {load}; benchmarks/browser_cloth_frame.py "
              f"compares with the wiring before)")
        assert ms < 2000, f"a frame took {ms:.0f} ms to appear"
        # Play (linked to the frame slider in the kernel) moves the slider and the picture
        frame_at = int(slider_readouts(out)["frame"])
        before = src(img)
        play_pause = out.locator(".widget-play button").first   # one button: play, pause
        play_pause.click()
        page.wait_for_timeout(1500)
        play_pause.click()
        page.wait_for_timeout(800)
        played_to = int(slider_readouts(out)["frame"])
        assert played_to > frame_at and src(img) != before, (
            f"Play: the frame slider went from {frame_at} to {played_to}")
        assert not page.outside_requests, page.outside_requests[:5]
    finally:
        page.close()
