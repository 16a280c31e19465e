"""07_cloth's side-by-side panel in a real browser: from a key on the frame slider to the new picture.

    python benchmarks/browser_cloth_frame.py [--frames 12] [--small]

JupyterLab on 127.0.0.1 (a temporary copy of notebooks/, its kernels importing this
checkout) and Debian's Chromium driven by Playwright, as in tests/browser/. The script
runs 07_cloth (``--small``: only the comparison cell, same sizes), focuses the frame
slider of the explicit-vs-implicit panel (32 × 32 cells, its defaults) and presses
ArrowRight / ArrowLeft; each frame is timed inside the page, from the key event to the
first rendering after the new implicit picture is decoded (``tests/browser/conftest.py``
``frame_timer``), and split at the moment the picture's message reaches the page.

Cases, measured alternately in the same page and the same kernel:

* *baseline*: the Play button linked to the frame slider in the browser (``jslink``), as
  the kit wired it before: each key sends the Play button's value and the slider's, two
  kernel round trips, the Play button's first;
* *as shipped*: the two linked in the kernel (``Explorer._link_player``): one message.

The machine's load is printed with the figures (two cores shared with other work: read
the ratio, measured in the same run, rather than the absolute times).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

TARGET_MS = 100.0

#: Appended to the notebook: a switch between the two wirings of the Play button.
SWITCH = """import ipywidgets as widgets
_wiring = {}
def _flip(change):
    ex = cmp
    if change["new"]:       # the wiring before: linked in the browser
        ex._play_link.unlink()
        _wiring["js"] = widgets.jslink((ex.play, "value"), (ex.controls["frame"], "value"))
    else:
        _wiring.pop("js").unlink()
        ex._play_link.link()
baseline_wiring = widgets.Checkbox(description="baseline wiring", value=False)
baseline_wiring.observe(_flip, names="value")
display(baseline_wiring)"""

COMPARISON = """from anim_course.cloth import widgets as cw
cmp = cw.compare_methods(h=1 / 30, k=1e4, k_d=0.05, density=0.2)
display(cmp)"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=12, help="frames timed per case")
    ap.add_argument("--small", action="store_true",
                    help="a notebook with only the comparison (not all of 07_cloth)")
    args = ap.parse_args(argv)

    import nbformat
    from playwright.sync_api import sync_playwright

    from tests.browser.conftest import (CHROMIUM_ARGS, chromium_path, frame_timer, lab_argv,
                                        lab_run_all, notebook_server, offline_page)

    exe = chromium_path()
    if exe is None:
        print("no Chromium found (apt-get install chromium)")
        return 2
    with notebook_server("bench-lab", lab_argv, probe="/api/status") as url, \
            sync_playwright() as p:
        if args.small:
            nb = nbformat.v4.new_notebook()
            nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                         "language": "python"}
            nb.cells = [nbformat.v4.new_code_cell(COMPARISON)]
        else:
            nb = nbformat.read(str(url.work / "notebooks" / "07_cloth.ipynb"), as_version=4)
        nb.cells.append(nbformat.v4.new_code_cell(SWITCH))
        nbformat.write(nb, str(url.work / "notebooks" / "bench_cloth.ipynb"))

        browser = p.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        page = offline_page(browser, viewport={"width": 1400, "height": 1000})
        t0 = time.time()
        lab_run_all(page, url, "notebooks/bench_cloth.ipynb", workspace="bench", timeout_s=600)
        print(f"notebook ran in {time.time() - t0:.0f} s")
        out = page.locator(".jp-OutputArea-output").filter(
            has=page.locator("button:has-text('Run')")).first
        img = out.locator("img").nth(1)                     # the implicit sheet
        img.scroll_into_view_if_needed()
        page.wait_for_timeout(1500)
        switch = page.locator(".widget-checkbox:has-text('baseline wiring') input")
        handle = out.locator(".widget-slider:has-text('frame') .noUi-handle").first
        press = frame_timer(img)
        handle.focus()
        handle.press("Home")
        page.wait_for_timeout(1500)

        results = {"baseline": [], "shipped": []}
        loads = []
        frame, step = 0, +1
        for r in range(2 * args.frames):
            case = "baseline" if r % 2 == 0 else "shipped"
            want = case == "baseline"
            if switch.is_checked() != want:
                switch.click()
                page.wait_for_timeout(500)
                handle.focus()
            if frame + step > 20 or frame + step < 1:       # frame 0 is the flat start;
                step = -step                                # the run has 31 frames
            total, arrived = press(handle, "ArrowRight" if step > 0 else "ArrowLeft")
            frame += step
            results[case].append((total, arrived))
            loads.append(os.getloadavg()[0])
            page.wait_for_timeout(600)                      # the trailing messages settle
        assert not page.outside_requests, page.outside_requests[:5]
        browser.close()

    print(f"load average during the frames: {min(loads):.2f} to {max(loads):.2f} "
          f"(1 min, {os.cpu_count()} cores)")
    base = statistics.median(t for t, _ in results["baseline"])
    print(f"{'case':<58} {'key→picture':>12} {'key→message':>12} {'message→shown':>14} "
          f"{'vs baseline':>12} {'target':>8}")
    for case, label in (("baseline", "frame key, Play linked in the browser (before)"),
                        ("shipped", "frame key, Play linked in the kernel (as shipped)")):
        tot = statistics.median(t for t, _ in results[case])
        arr = statistics.median(a for _, a in results[case])
        rest = statistics.median(t - a for t, a in results[case])
        ratio = "baseline" if case == "baseline" else f"{base / tot:.2f}x"
        verdict = "ok" if tot <= TARGET_MS else "SLOW"
        print(f"{label:<58} {tot:>9.1f} ms {arr:>9.1f} ms {rest:>11.1f} ms {ratio:>12} "
              f"{TARGET_MS:>5g} ms  {verdict}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
