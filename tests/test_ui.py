import numpy as np
import pytest

from anim_course import ui


def test_explorer_updates_and_survives_errors():
    panel, ax = ui.figure_panel(figsize=(3, 2))
    (line,) = ax.plot([], [])
    calls = []

    def update(a, fail):
        if fail:
            raise ValueError("a must be positive")
        x = np.linspace(0, 1, 20)
        line.set_data(x, a * x)
        calls.append(a)
        return {"slope": a}

    ex = ui.Explorer(update, {"a": ui.slider("a", 0, 2, 0.1, 1.0), "fail": ui.toggle("fail", False)}, panel)
    assert calls == [1.0] and "slope" in ex.readout.widget.value
    good = panel.widget.value
    assert good[:4] == b"\x89PNG"
    ex.controls["a"].value = 2.0           # a slider move triggers an update
    assert calls[-1] == 2.0
    ex.set(fail=True)                      # an error is reported, the picture is kept
    assert ex.last_error.startswith("ValueError") and "failed" in ex.readout.widget.value
    assert panel.widget.value  # last good picture still there
    ex.set(fail=False, a=0.5)
    assert ex.last_error is None and calls[-1] == 0.5


def test_run_button_defers_updates():
    panel, ax = ui.figure_panel(figsize=(2, 2))
    calls = []
    ex = ui.Explorer(lambda h: calls.append(h), {"h": ui.slider("h", 0.01, 1, 0.01, 0.1)},
                     panel, run_button=True)
    ex.controls["h"].value = 0.5
    assert calls == [0.1]
    ex.run_button.click()
    assert calls == [0.1, 0.5]


def test_player_and_side_by_side():
    box, frame = ui.player(5)
    assert frame.max == 4
    with pytest.raises(ValueError):
        ui.player(0)
    with pytest.raises(ValueError, match="titles"):
        ui.side_by_side(frame, titles=["a", "b"])


def test_animation_html_caps_frames():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(2, 2))
    (pt,) = ax.plot([0], [0], "o")
    seen = []

    def draw(i):
        seen.append(i)
        pt.set_data([i], [i])

    html = ui.animation_html(fig, draw, 200, max_frames=10)
    assert "<script" in html.data and "http" not in html.data  # self-contained, offline
    assert html.data.count("iVBORw0KGgo") == 11  # 10 PNG frames + the first one shown
    assert set(seen) >= set(np.linspace(0, 199, 10).round().astype(int)) and max(seen) == 199


def test_animation_html_blitting_matches_full_redraw():
    import base64
    import io
    import re

    from matplotlib.figure import Figure
    from PIL import Image

    def make():
        fig = Figure(figsize=(2, 2))
        ax = fig.subplots()
        ax.set_xlim(0, 5)
        ax.set_ylim(0, 5)
        (pt,) = ax.plot([0], [0], "o")
        return fig, pt

    frames = []
    for blit in (False, True):
        fig, pt = make()
        html = ui.animation_html(fig, lambda i: pt.set_data([i], [i]), 5,
                                 artists=[pt] if blit else None).data
        b64 = re.findall(r'"(iVBORw0KGgo[^"]+)"', html)
        frames.append([np.asarray(Image.open(io.BytesIO(base64.b64decode(x)))) for x in b64])
    assert len(frames[0]) == len(frames[1]) == 5
    for a, b in zip(*frames):
        assert np.abs(a.astype(int) - b.astype(int)).mean() < 2.0
    with pytest.raises(ValueError, match="default_mode"):
        ui.animation_html(make()[0], lambda i: None, 3, default_mode="bounce")


def test_pyvista_backend_static_under_tests(monkeypatch):
    monkeypatch.delenv("ANIM_COURSE_PYVISTA_BACKEND", raising=False)
    monkeypatch.setenv("ANIM_COURSE_TESTING", "1")
    assert ui.pyvista_backend() == "static"
    monkeypatch.setenv("ANIM_COURSE_PYVISTA_BACKEND", "trame")
    assert ui.pyvista_backend() == "trame"


def test_pyvista_panel_renders_offscreen():
    import pyvista as pv

    panel = ui.PyVistaPanel(window_size=(120, 90))
    panel.plotter.add_mesh(pv.Sphere())
    panel.refresh()
    assert panel.widget.value[:4] == b"\x89PNG"


def test_environment_check_reports():
    rep = ui.environment_check(verbose=False)
    assert rep.versions["numpy"] == np.__version__
    assert isinstance(rep.problems, list)


# --- ui.figure and ui.polydata ------------------------------------------------------------

def test_figure_is_a_styled_figure_outside_pyplot():
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    before = plt.get_fignums()
    fig = ui.figure(2, 3, figsize=(6, 4), sharex=True)
    assert isinstance(fig, Figure) and len(fig.axes) == 6
    assert plt.get_fignums() == before          # pyplot does not know it: shown once
    assert fig.get_layout_engine() is not None  # constrained layout keeps labels inside
    assert tuple(fig.get_size_inches()) == (6, 4)
    assert fig.axes[0].xaxis.get_gridlines()[0].get_visible()  # the course style's grid
    empty = ui.figure(0, 0)
    assert empty.axes == []
    with pytest.raises(ValueError, match="nrows"):
        ui.figure(-1, 2)


def test_polydata_matches_the_mesh_and_copies_it():
    import pyvista as pv

    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    F = np.array([[0, 1, 2], [0, 2, 3]])
    mesh = ui.polydata(V, F)
    assert isinstance(mesh, pv.PolyData) and mesh.n_points == 4 and mesh.n_cells == 2
    assert np.array_equal(mesh.regular_faces, F)
    assert mesh.area == pytest.approx(1.0)      # two triangles of the unit square
    mesh.points[0] = (5, 5, 5)
    assert V[0, 0] == 0                          # the caller's array did not move
    flat = ui.polydata(V[:, :2], F)              # 2D points lie in z = 0
    assert np.array_equal(flat.points, V)
    assert ui.polydata(np.zeros((0, 3)), np.zeros((0, 3), int)).n_points == 0
    assert ui.polydata(V, None).n_cells == 4     # a point cloud: one vertex cell per point
    with pytest.raises(ValueError, match="refers to vertex 7"):
        ui.polydata(V, [[0, 1, 7]])
    with pytest.raises(ValueError, match="shape"):
        ui.polydata(np.zeros((4, 4)), F)


# --- sliders show what the kernel holds ---------------------------------------------------

from anim_course.ui.controls import _grid_point  # noqa: E402  (the browser's arithmetic)


def _browser_would_send(w):
    """What ipywidgets' slider view does on render: send its grid point if it differs."""
    if isinstance(w, __import__("ipywidgets").FloatLogSlider):
        return False  # log sliders update on release only: nothing is sent on render
    return _grid_point(w.value, w.min, w.max, w.step) != w.value


def test_slider_shows_the_value_given():
    import math

    for j, v in enumerate([0.5, 0.6, 0.4]):   # the FK sliders of issue 21
        s = ui.slider(f"θ{j + 1}", -np.pi, np.pi, 0.01, v)
        shown = format(s.value, ".3f")
        assert s.readout_format == ".2f" and shown == format(v, ".3f"), (v, shown)  # not 0.498
        assert not _browser_would_send(s)
        assert -np.pi <= s.min and s.max <= np.pi and s.min == -3.14
    # a value off the multiples of the step moves the grid onto it
    s = ui.slider("x", 0.0, 1.0, 0.1, 0.25)
    assert format(s.value, s.readout_format) == "0.25" and not _browser_would_send(s)
    log = ui.slider("h", 1e-3, 1 / 20, 0.1, 1 / 30, log=True)
    assert log.value == pytest.approx(1 / 30, rel=1e-12) and not log.continuous_update
    assert 1e-3 <= 10 ** log.min and 10 ** log.max <= 1 / 20
    assert math.isclose(10 ** (round((math.log10(log.value) - log.min) / log.step) * log.step
                               + log.min), log.value, rel_tol=1e-12)  # on its own grid
    for bad in [dict(value=2.0), dict(step=0.0), dict(high=-1.0)]:
        args = dict(description="a", low=0.0, high=1.0, step=0.1, value=0.5) | bad
        with pytest.raises(ValueError):
            ui.slider(**args)
    with pytest.raises(ValueError, match="release"):
        ui.slider("h", 1e-3, 1.0, 0.1, 0.01, log=True, continuous=True)


def test_every_value_set_is_on_the_browser_grid():
    rng = np.random.default_rng(0)
    s = ui.slider("x", -3, 3, 0.05, 1.2)
    for v in np.r_[rng.uniform(-3, 3, 200), np.round(np.arange(-3, 3.001, 0.05), 2)]:
        s.value = float(v)
        assert not _browser_would_send(s)                   # the browser agrees exactly
        assert abs(s.value - v) <= 0.025 + 1e-12             # the nearest grid point
        assert _grid_point(s.value, s.min, s.max, s.step) == s.value  # idempotent
    s.value = -1.5
    assert s.value == -1.5
    assert ui.snap_value(s, 0.1) == _grid_point(0.1, -3, 3, 0.05)
    with pytest.raises(ValueError, match="outside"):
        ui.snap_value(s, 3.5)


def test_set_leaves_every_control_showing_what_the_kernel_holds():
    """Issue 21: after ``set(x=-1.5, y=0.8, method=...)`` every control holds and shows it."""
    panel, ax = ui.figure_panel(figsize=(2, 2))
    seen = []

    def draw(x, y, method):
        seen.append((x, y, method))

    ex = ui.Explorer(draw, {"x": ui.slider("target x", -3, 3, 0.05, 1.2),
                           "y": ui.slider("target y", -3, 3, 0.05, 1.3),
                           "method": ui.dropdown("method", ["dls", "pinv", "transpose"], "dls")},
                     panel)
    assert seen == [(1.2, 1.3, "dls")]
    ex.set(x=-1.5, y=0.8, method="transpose")
    assert seen[-1] == (-1.5, 0.8, "transpose") and len(seen) == 2   # one update for all three
    assert ex.values == {"x": -1.5, "y": 0.8, "method": "transpose"}
    for name in ("x", "y"):
        w = ex.controls[name]
        assert not _browser_would_send(w)        # nothing for the browser to correct
        assert format(w.value, w.readout_format) == format(ex.values[name], ".2f")
    with pytest.raises(ValueError, match="'x'.*outside"):
        ex.set(x=4.0)
    with pytest.raises(ValueError, match="'method'"):
        ex.set(y=0.0, method="newton")
    assert ex.values == {"x": -1.5, "y": 0.8, "method": "transpose"}  # nothing half-set
    with pytest.raises(KeyError, match="no control named 'z'"):
        ex.set(z=1)


# --- playback owned by the Explorer -------------------------------------------------------

def _pendulum_explorer(**kw):
    import ipywidgets as widgets

    panel, ax = ui.figure_panel(figsize=(2, 2))
    (bob,) = ax.plot([], [], "o")
    ax.set(xlim=(-1, 1), ylim=(-2.1, 0.1))
    runs, draws = [], []

    def compute(L, damping):
        runs.append((L, damping))
        t = np.linspace(0, 4, 40)
        theta = 0.5 * np.exp(-damping * t) * np.cos(np.sqrt(9.81 / L) * t)
        return np.c_[L * np.sin(theta), -L * np.cos(theta)]

    def draw(path, frame, L, damping):
        draws.append((frame, L))
        bob.set_data(path[frame, :1], path[frame, 1:])
        return {"x": float(path[frame, 0])}

    controls = {"L": ui.slider("L", 0.5, 2, 0.1, 1.0),
                "damping": ui.slider("damping", 0, 1, 0.1, 0.0),
                "frame": ui.int_slider("frame", 0, 39, 5)}
    ex = ui.Explorer(draw, controls, panel, compute=compute, play="frame", **kw)
    assert isinstance(ex.play, widgets.Play)
    return ex, runs, draws, panel


def test_play_draws_cached_frames_without_recomputing():
    import ipywidgets as widgets

    ex, runs, draws, panel = _pendulum_explorer()
    assert runs == [(1.0, 0.0)] and draws == [(5, 1.0)]
    # the Play button sits with the frame slider, linked in the kernel (not in the browser:
    # a jslink made every move of the slider two round trips, the Play button's first)
    row = ex.widget.children[1]
    assert ex.play in row.children and ex.controls["frame"] in row.children
    assert ex.controls["frame"] not in ex.controls_box.children
    from ipywidgets.widgets.widget import _instances

    assert not [w for w in _instances.values() if isinstance(w, widgets.widgets.widget_link.Link)
                and ex.play in (w.source[0], w.target[0])]
    ex.play.value = 7                          # the Play button ticks: the frame follows
    assert ex.controls["frame"].value == 7 and draws[-1] == (7, 1.0)
    # the slider moved (by the student): the picture is redrawn before the Play button's
    # value changes, so the new picture is the first message to leave the kernel
    seen = []
    ex.play.observe(lambda ch: seen.append((ch["new"], draws[-1][0])), names="value")
    ex.controls["frame"].value = 9
    assert seen == [(9, 9)] and ex.play.value == 9
    ex.set(frame=5)                            # from code, as the student would
    assert ex.play.value == 5 and draws[-1] == (5, 1.0)
    pictures = set()
    for k in range(0, 40, 8):                  # playing: draws only
        ex.controls["frame"].value = k
        pictures.add(bytes(panel.widget.value))
    assert runs == [(1.0, 0.0)] and len(pictures) == 5
    ex.set(L=2.0)
    ex.set(L=1.0)                              # back to a setting already computed
    assert runs == [(1.0, 0.0), (2.0, 0.0)] and ex.compute_count == 2
    path = ex.result
    assert ex.readout.widget.value.count(f"{path[32, 0]:.4g}") == 1   # frame 32 is shown
    # the cache keeps only the most recent settings
    for d in np.arange(0.1, 1.0, 0.1):
        ex.set(damping=round(float(d), 1))
    assert len(ex._cache) == ex.CACHE_SIZE


def test_play_with_run_button_draws_the_last_run():
    ex, runs, draws, _ = _pendulum_explorer(run_button=True)
    ex.controls["L"].value = 2.0              # not applied until Run
    ex.controls["frame"].value = 7            # the last run, at frame 7
    assert runs == [(1.0, 0.0)] and draws[-1] == (7, 1.0)
    ex.run_button.click()
    assert runs[-1] == (2.0, 0.0) and draws[-1] == (7, 2.0)


def test_frames_follow_the_result_and_warnings_reach_the_readout():
    import warnings

    panel, ax = ui.figure_panel(figsize=(2, 2))

    def compute(n):
        if n > 30:
            warnings.warn(f"unstable at step {n - 30}", RuntimeWarning)
        return np.arange(n)

    ex = ui.Explorer(lambda r, frame, n: {"value": int(r[frame])},
                     {"n": ui.int_slider("steps", 10, 40, 20),
                      "frame": ui.int_slider("frame", 0, 99, 0)},
                     panel, compute=compute, play="frame", frames=len)
    assert ex.controls["frame"].max == 19 and ex.play.max == 19
    ex.set(frame=19)
    ex.set(n=35)
    assert ex.controls["frame"].max == 34 and ex.values["frame"] == 19
    assert "unstable at step 5" in ex.readout.widget.value
    ex.set(frame=30)                           # the warning stays with that result
    assert "unstable at step 5" in ex.readout.widget.value
    ex.set(n=12)                               # fewer frames: the frame is clamped
    assert ex.values["frame"] == 11 and "unstable" not in ex.readout.widget.value


def test_compute_errors_keep_the_last_picture():
    panel, ax = ui.figure_panel(figsize=(2, 2))
    (line,) = ax.plot([0, 1], [0, 1])

    def compute(k):
        if k < 0:
            raise ValueError("`k` must be non-negative")
        return k

    ex = ui.Explorer(lambda r, k: line.set_ydata([0, r]),
                     {"k": ui.slider("k", -1, 1, 0.5, 1.0)}, panel, compute=compute)
    good = panel.widget.value
    ex.set(k=-1.0)
    assert ex.last_error.startswith("ValueError") and panel.widget.value == good
    ex.set(k=0.5)
    assert ex.last_error is None and panel.widget.value != good


def test_play_over_a_float_control_steps_its_grid():
    panel, _ = ui.figure_panel(figsize=(2, 2))
    seen = []
    ex = ui.Explorer(lambda t: seen.append(t), {"t": ui.slider("t", 0, 1, 0.05, 0.5)}, panel,
                     play="t")
    assert ex.play.max == 20 and ex.play.value == 10
    ex.play.value = 3                         # what the Play button does in the browser
    assert seen[-1] == 0.15 and ex.values["t"] == 0.15
    ex.set(t=0.8)
    assert ex.play.value == 16


def test_explorer_rejects_bad_arguments():
    panel, _ = ui.figure_panel(figsize=(2, 2))
    c = {"a": ui.slider("a", 0, 1, 0.1, 0.5), "m": ui.dropdown("m", ["x", "y"], "x")}
    with pytest.raises(TypeError, match="draw"):
        ui.Explorer(None, c, panel)
    with pytest.raises(ValueError, match="`play` must name a control"):
        ui.Explorer(lambda a, m: None, c, panel, play="frame")
    with pytest.raises(ValueError, match="slider"):
        ui.Explorer(lambda a, m: None, c, panel, play="m")
    with pytest.raises(ValueError, match="frames"):
        ui.Explorer(lambda a, m: None, c, panel, frames=len)


def test_readout_keeps_pairs_together_and_one_line_per_panel():
    r = ui.Readout()
    r.update({"explicit": {"t": "0.13 s", "warning": "unstable at step 4"},
              "implicit": {"CG iterations": 12}})
    html = r.widget.value
    assert html.count("white-space:nowrap") == 3     # two pairs and the warning
    assert "<b>CG iterations</b> = <code>12</code>" in html
    assert html.index("explicit") < html.index("unstable") < html.index("implicit")


# --- pointer events and dragging (issue 20) -----------------------------------------------

def _msg(panel, kind, px, py, *, shown=1.0, buttons=1, shift=False, key=None):
    """A message as ipyevents sends it for the picture displayed at ``shown`` × its size."""
    W, H = panel.image_size()
    m = {"type": kind, "relativeX": round(px * shown), "relativeY": round(py * shown),
         "boundingRectWidth": W * shown, "boundingRectHeight": H * shown,
         "dataX": round(px), "dataY": round(py), "button": 0, "buttons": buttons,
         "shiftKey": shift}
    if key is not None:
        m = {"type": "keydown", "key": key, "shiftKey": shift}
    return m


def _send(panel, *messages):
    ev = panel._pointer
    for m in messages:  # through ipyevents' own entry point, as from the browser
        target = ev.moves if m["type"] == "mousemove" else ev.buttons
        target._handle_mouse_msg(None, m, [])


def _drag_demo(blit=False, **points_kw):
    panel, ax = ui.figure_panel(figsize=(4, 3), dpi=90)
    ax.set(xlim=(0, 4), ylim=(0, 3))
    (line,) = ax.plot([], [], "-", color="k")
    if blit:
        panel.set_animated(line)
    seen = []

    def draw(poly, k):
        seen.append(poly.copy())
        line.set_data(poly[:, 0], poly[:, 1] * k)
        return {"first x": float(poly[0, 0])}

    P = np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 1.0]])
    ex = ui.Explorer(draw, {"k": ui.slider("k", 0.5, 1.5, 0.1, 1.0)}, panel,
                     draggable={"poly": ui.Points(P, ax=ax, **points_kw)})
    return ex, panel, ax, seen


def test_pixels_map_to_data_as_drawn():
    from PIL import Image
    import io

    panel, ax = ui.figure_panel(figsize=(4, 3), dpi=90)
    ax.set(xlim=(-2, 6), ylim=(10, 20))
    ax.plot([1.5], [13.0], "s", color="red", ms=6)
    png = np.asarray(Image.open(io.BytesIO(panel.png())).convert("RGB")).astype(int)
    red = (png[..., 0] > 200) & (png[..., 1] < 60) & (png[..., 2] < 60)
    rows, cols = np.nonzero(red)
    centre = np.array([cols.mean() + 0.5, rows.mean() + 0.5])   # pixel centres
    assert png.shape[:2] == panel.image_size()[::-1]
    assert np.allclose(panel.data_to_pixel(ax, (1.5, 13.0)), centre, atol=1.0)
    hit, xy = panel.pixel_to_data(*centre)
    assert hit is ax and np.allclose(xy, (1.5, 13.0), atol=8 / 300 * 2)   # within ~a pixel
    # the independent formula from the axes' position in the figure
    x0, y0, w, h = ax.get_position().bounds
    W, H = panel.image_size()
    px = (x0 + w * (1.5 + 2) / 8) * W
    py = H - (y0 + h * (13 - 10) / 10) * H
    assert np.allclose(panel.data_to_pixel(ax, (1.5, 13.0)), (px, py), atol=1e-6)
    assert panel.pixel_to_data(1, 1) == (None, None)   # the corner is outside the axes


@pytest.mark.parametrize("shown", [1.0, 0.5, 1.25])
def test_drag_moves_the_point_in_data_coordinates(shown):
    ex, panel, ax, seen = _drag_demo()
    start = panel.data_to_pixel(ax, (2.0, 2.0))
    end = panel.data_to_pixel(ax, (2.6, 1.4))
    before = bytes(panel.widget.value)
    path = [start + t * (end - start) for t in np.linspace(0, 1, 6)[1:]]
    _send(panel, _msg(panel, "mousedown", *start, shown=shown),
          *[_msg(panel, "mousemove", *p, shown=shown) for p in path],
          _msg(panel, "mouseup", *end, shown=shown))
    one_px = 4 / ax.bbox.width / shown   # data units per pixel of the page
    moved = ex.values["poly"][1]
    assert np.allclose(moved, (2.6, 1.4), atol=1.5 * one_px), moved
    assert np.array_equal(ex.values["poly"][[0, 2]], [[1, 1], [3, 1]])   # only that point
    assert len(seen) >= 6 and np.allclose(seen[-1][1], moved)   # draw saw every step
    assert bytes(panel.widget.value) != before
    assert "poly[1]</b> at" in ex.dragging.pointer.value
    assert f"{moved[0]:.3f}" in ex.dragging.pointer.value or f"{moved[0]:.2f}" in ex.dragging.pointer.value


def test_press_away_from_points_moves_nothing_and_hover_reports_coordinates():
    ex, panel, ax, seen = _drag_demo()
    n = len(seen)
    far = panel.data_to_pixel(ax, (2.0, 0.5))
    _send(panel, _msg(panel, "mousedown", *far), _msg(panel, "mousemove", *(far + 30)),
          _msg(panel, "mouseup", *(far + 30)))
    assert len(seen) == n and np.array_equal(ex.values["poly"], ex.draggable["poly"].initial)
    _send(panel, _msg(panel, "mousemove", *far, buttons=0))
    import re

    x, y = map(float, re.search(r"x = ([-\d.]+), y = ([-\d.]+)", ex.dragging.pointer.value).groups())
    one_px = 4 / ax.bbox.width
    assert abs(x - 2.0) <= one_px and abs(y - 0.5) <= one_px
    # a press a few pixels off the point still grabs it
    near = panel.data_to_pixel(ax, (3.0, 1.0)) + (4, -3)
    _send(panel, _msg(panel, "mousedown", *near), _msg(panel, "mousemove", *(near + (20, 0))),
          _msg(panel, "mouseup", *(near + (20, 0))))
    assert ex.values["poly"][2, 0] > 3.1


def test_undo_reset_keyboard_and_set():
    ex, panel, ax, seen = _drag_demo()
    d = ex.dragging
    a = panel.data_to_pixel(ax, (1.0, 1.0))
    _send(panel, _msg(panel, "mousedown", *a), _msg(panel, "mousemove", *(a + (40, -40))),
          _msg(panel, "mouseleave", *(a + (60, -40))))         # leaving ends the drag
    dragged = ex.values["poly"][0].copy()
    assert dragged[0] > 1.3 and d.grab is None
    # keyboard: the dragged point is the chosen one; arrows move it by about a pixel
    step = d.step("poly")
    _send(panel, _msg(panel, "keydown", 0, 0, key="ArrowRight"))
    _send(panel, _msg(panel, "keydown", 0, 0, key="ArrowUp", shift=True))
    assert np.allclose(ex.values["poly"][0], dragged + (step, 10 * step))
    # typing in the x box moves the chosen point too
    d.chooser.value = ("poly", 2)
    d.x_box.value = 3.5
    assert ex.values["poly"][2, 0] == 3.5 and seen[-1][2, 0] == 3.5
    d.undo()
    assert ex.values["poly"][2, 0] == 3.0
    d.undo(); d.undo()
    assert np.allclose(ex.values["poly"][0], dragged)
    d.reset()
    assert np.array_equal(ex.values["poly"], ex.draggable["poly"].initial)
    d.undo()                                                   # Reset itself is undoable
    assert np.allclose(ex.values["poly"][0], dragged)
    ex.set(poly=[[0.5, 0.5], [1, 1], [1.5, 0.5]], k=1.2)       # as a cell would
    assert seen[-1][0, 0] == 0.5 and ex.values["k"] == 1.2
    with pytest.raises(ValueError, match="poly"):
        ex.set(poly=np.zeros((2, 2)))
    # points stay inside the axes
    ex.set(poly=[[9, 9], [1, 1], [1.5, 0.5]])
    assert np.array_equal(ex.values["poly"][0], [4, 3])


def test_dragging_a_rigid_set_and_pickable_points():
    ex, panel, ax, _ = _drag_demo(move="set", pickable=[0, 2])
    b = panel.data_to_pixel(ax, (2.0, 2.0))       # not pickable: nothing happens
    _send(panel, _msg(panel, "mousedown", *b), _msg(panel, "mousemove", *(b + 30)),
          _msg(panel, "mouseup", *(b + 30)))
    assert np.array_equal(ex.values["poly"], ex.draggable["poly"].initial)
    a = panel.data_to_pixel(ax, (1.0, 1.0))
    _send(panel, _msg(panel, "mousedown", *a), _msg(panel, "mousemove", *(a + (45, 0))),
          _msg(panel, "mouseup", *(a + (45, 0))))
    shift = ex.values["poly"] - ex.draggable["poly"].initial
    assert shift[0, 0] > 0.3 and np.allclose(shift, shift[0])   # the whole set moved together
    with pytest.raises(ValueError, match="pickable"):
        ui.Points([[0, 0]], ax=ax, pickable=[])


def test_blitted_drag_matches_a_full_redraw():
    from PIL import Image
    import io

    pics = []
    for blit in (False, True):
        ex, panel, ax, _ = _drag_demo(blit=blit)
        if blit:
            assert ex.draggable["poly"].handles in panel._animated
        a = panel.data_to_pixel(ax, (3.0, 1.0))
        _send(panel, _msg(panel, "mousedown", *a), _msg(panel, "mousemove", *(a + (-30, -50))),
              _msg(panel, "mouseup", *(a + (-30, -50))))
        pics.append(np.asarray(Image.open(io.BytesIO(bytes(panel.widget.value))).convert("RGB"),
                               dtype=int))
    assert pics[0].shape == pics[1].shape
    assert np.abs(pics[0] - pics[1]).mean() < 1.0


def test_draggable_must_belong_to_a_panel():
    panel, ax = ui.figure_panel(figsize=(2, 2))
    other = ui.figure(1, 1).axes[0]
    with pytest.raises(ValueError, match="not in a FigurePanel"):
        ui.Explorer(lambda p: None, {}, panel, draggable={"p": ui.Points([[0, 0]], ax=other)})
    with pytest.raises(ValueError, match="name of a control"):
        ui.Explorer(lambda a: None, {"a": ui.toggle("a", True)}, panel,
                    draggable={"a": ui.Points([[0, 0]], ax=ax)})


def test_figure_panel_sends_jpeg_for_photographs_and_keeps_png_for_export():
    import numpy as np
    import pytest

    from anim_course import ui

    panel, ax = ui.figure_panel(figsize=(3, 2), dpi=60, image_format="jpeg")
    y, x = np.mgrid[0:1:40j, 0:1:60j]  # a smooth picture, as a photograph is
    img = ax.imshow(np.dstack([x, y, 0.5 + 0.5 * np.sin(6 * x * y)]))
    panel.set_animated(img)
    panel.refresh()
    assert panel.widget.format == "jpeg" and panel.widget.value[:2] == b"\xff\xd8"
    assert panel.png()[:4] == b"\x89PNG"  # what the static page and tests compare
    # the same picture: the JPEG decodes close to the PNG
    from io import BytesIO

    from PIL import Image

    a = np.asarray(Image.open(BytesIO(panel.widget.value)).convert("RGB"), float)
    b = np.asarray(Image.open(BytesIO(panel.png())).convert("RGB"), float)
    assert a.shape == b.shape == (120, 180, 3)
    assert np.abs(a - b).mean() < 4
    plain, _ = ui.figure_panel(figsize=(3, 2), dpi=60, image_format="jpeg")
    plain.refresh()
    assert plain.widget.value[:2] == b"\xff\xd8"
    with pytest.raises(ValueError, match="image_format"):
        ui.FigurePanel(image_format="gif")
    with pytest.raises(ValueError, match="quality"):
        ui.FigurePanel(image_format="jpeg", quality=0)
