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
    import base64, io, re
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
    assert rep["versions"]["numpy"] == np.__version__
    assert isinstance(rep["problems"], list)
