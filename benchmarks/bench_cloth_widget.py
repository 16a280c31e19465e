"""07_cloth's side-by-side panel: the time of one frame (the frame slider moved by one).

The panel of :func:`anim_course.cloth.widgets.compare_methods` at its defaults (the
cotton sheet, 32 × 32 cells, h = 1/30 s): the runs are computed once per (h, k, k_d), so a
frame is drawing only: update the two meshes, render, encode, hand the bytes to the image
widget. Cases, all in this run:

* *baseline*: the layout measured before (one PyVista window 820 × 340 with both views,
  PNG, both views rendered every frame), rebuilt here with the same meshes;
* *a new frame*: the panel as shipped (one 410 × 330 picture per method, JPEG; the
  explicit sheet, blown up, keeps its picture, so only the implicit one renders);
* *a frame seen before*: its pictures are kept by (h, k, k_d, frame): nothing renders;
* the pieces of one picture: render, PNG encode, JPEG encode;
* the matplotlib fallback (no PyVista): one frame.

What the browser adds (messages, decode, paint) is measured by
benchmarks/browser_cloth_frame.py (against the wiring before, in the same run) and printed by
tests/browser/test_cloth.py.
Run: ``python benchmarks/run.py cloth_widget``.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import itertools  # noqa: E402
import pathlib  # noqa: E402
import sys  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from harness import Case, main  # noqa: E402
from anim_course import ui  # noqa: E402
from anim_course.cloth import widgets as cw  # noqa: E402

TARGET_MS = 100.0

panel = cw.compare_methods()                          # PyVista, the notebook's defaults
runs = panel.result
n_frames = len(runs.implicit.frames)
blown = runs.explicit.blowup_frame
first_blown = int(np.ceil(runs.explicit.unstable_step / runs.every))

# --- the layout before: one window with both views, PNG, both rendered each frame --------
old = ui.PyVistaPanel(window_size=(820, 340), shape=(1, 2), border=False)
lims = (runs.cloth.x0.min(axis=0) - np.array([0.3, 0.5, 1.1]),
        runs.cloth.x0.max(axis=0) + np.array([0.3, 0.3, 0.2]))
old_art = []
for a in range(2):
    old.plotter.subplot(0, a)
    old_art.append(cw._PvCloth(old.plotter, runs.cloth, runs.cloth.x0, lims))
old_frames = itertools.cycle(range(first_blown, n_frames))


def old_frame():
    g = next(old_frames)
    old_art[0].update(blown)
    old_art[1].update(runs.implicit.frames[g])
    old.refresh()


# --- the panel as shipped: a frame not seen before, then one seen before -----------------
new_frames = iter(range(first_blown, n_frames))


def new_frame():
    panel.set(frame=next(new_frames))


seen = itertools.cycle(range(first_blown, first_blown + 5))


def seen_frame():
    panel.set(frame=next(seen))


# --- one picture's pieces ----------------------------------------------------------------
implicit_panel = panel.panels[1]
image = ui.plotter_image(implicit_panel.plotter)

# --- matplotlib fallback -----------------------------------------------------------------
mpl = cw.compare_methods(backend="matplotlib")
mpl_frames = itertools.cycle(range(first_blown, n_frames))

CASES = [
    Case("frame, one window both views PNG (before), 32x32", old_frame, repeat=9,
         note="baseline: both views rendered and PNG-encoded every frame"),
    Case("frame, new frame (implicit renders, JPEG), 32x32", new_frame, repeat=9,
         baseline="frame, one window both views PNG (before), 32x32", target_ms=TARGET_MS,
         note=f"the explicit sheet blew up at step {runs.explicit.unstable_step}: its "
              "picture is unchanged"),
    Case("frame, seen before (kept pictures), 32x32", seen_frame, repeat=9,
         baseline="frame, one window both views PNG (before), 32x32", target_ms=TARGET_MS),
    Case("render one 410x330 picture", lambda: ui.plotter_image(implicit_panel.plotter),
         repeat=9),
    Case("encode it as PNG", lambda: ui.encode_png(image), repeat=9),
    Case("encode it as JPEG", lambda: ui.pyvista.encode_jpeg(image), repeat=9,
         baseline="encode it as PNG"),
    Case("frame, matplotlib fallback, 32x32", lambda: mpl.set(frame=next(mpl_frames)),
         repeat=5, baseline="frame, one window both views PNG (before), 32x32"),
]

if __name__ == "__main__":
    main(CASES, "cloth_widget")
