"""The shared display kit: one place that decides how things are shown.

Every notebook builds its interactive panels from the pieces here, so that all lectures
look and behave the same:

* :func:`environment_check` – the first cell of every notebook: versions, and plainly
  what is missing (widgets that will not render, no 3D backend, …).
* :class:`FigurePanel` – a matplotlib figure drawn into an image widget and redrawn in
  place when a parameter changes (works in JupyterLab, Notebook 7 and Voilà alike).
* :func:`slider`, :func:`toggle`, :func:`dropdown` – parameter controls with the
  course's conventions (``continuous_update=False`` for expensive work).
* :class:`Readout` – a live diagnostics line (energy, residual, closure error, …) that
  turns red on a warning.
* :class:`Explorer` – controls + panels + readout wired together; an error raised by an
  update is shown in the readout and the last good figure stays (a widget never leaves
  the notebook broken). ``run_button=True`` for simulations that must not rerun on
  every slider tick.
* :func:`player` – a Play button linked to a frame slider, for scrubbing precomputed
  frames.
* :func:`side_by_side` – panels next to each other with titles.
* :func:`animation_html` – the kernel-free fallback of every animation: a matplotlib
  animation as self-contained JavaScript HTML (``to_jshtml``) with a frame cap.
* :func:`pyvista_backend`, :class:`PyVistaPanel` – the 3D backend choice (``static`` in
  tests and static viewers, ``html`` for exported pages, ``trame`` on request in a live
  JupyterLab), with ``VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow`` set for headless
  runs so VTK never probes for an X display.

Static mode. When the environment variable ``ANIM_COURSE_STATIC=1`` is set (the course
website build sets it), :class:`Explorer` displays a plain PNG of its current state
instead of live widgets, so exported pages show the point without a kernel.
"""

from __future__ import annotations

import contextlib
import io
import importlib
import os
import sys
import threading
import time
from typing import Any, Callable, Mapping, Sequence

# Headless VTK: choose EGL before pyvista/vtk are imported anywhere, so VTK never probes
# for an X server (its timestamped warning would make notebook outputs differ).
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import ipywidgets as widgets
import matplotlib
from matplotlib.figure import Figure
from matplotlib.backends.backend_agg import FigureCanvasAgg

__all__ = [
    "environment_check",
    "is_static",
    "FigurePanel",
    "figure_panel",
    "slider",
    "int_slider",
    "toggle",
    "dropdown",
    "Readout",
    "Explorer",
    "player",
    "side_by_side",
    "animation_html",
    "pyvista_backend",
    "PyVistaPanel",
    "gl_context",
    "plotter_image",
    "plotter_png",
    "show",
]

#: Default style for every course figure (readable when projected in class).
STYLE = {
    "figure.dpi": 100,
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.grid": True,
    "grid.alpha": 0.3,
}


def is_static() -> bool:
    """True when pages are being exported without a kernel (``ANIM_COURSE_STATIC=1``)."""
    return os.environ.get("ANIM_COURSE_STATIC", "") not in ("", "0", "false", "False")


def _in_kernel() -> bool:
    ip = sys.modules.get("IPython")
    if ip is None:
        return False
    shell = ip.get_ipython() if hasattr(ip, "get_ipython") else None
    return shell is not None and getattr(shell, "kernel", None) is not None


# ---------------------------------------------------------------------------------------
# Environment check
# ---------------------------------------------------------------------------------------

_PACKAGES = [
    ("numpy", "numpy"),
    ("scipy", "scipy"),
    ("matplotlib", "matplotlib"),
    ("ipywidgets", "ipywidgets"),
    ("pyvista", "pyvista"),
    ("scikit-image", "skimage"),
    ("vtk", "vtk"),
    ("jupyterlab_widgets", "jupyterlab_widgets"),
]


class EnvironmentReport(dict):
    """The report of :func:`environment_check`: a dict with a one-line repr."""

    def __repr__(self) -> str:
        n = len(self.get("problems", []))
        return f"<environment check: {n} problem(s)>" if n else "<environment check: all good>"

    def _repr_pretty_(self, p, cycle) -> None:
        p.text(repr(self))


def environment_check(verbose: bool = True) -> dict:
    """Report the versions the course runs on and say plainly what is missing.

    Call it in the first cell of a notebook. It prints one line per package and a list
    of problems with what to do about each (for instance: widgets will not render
    because the JupyterLab widget extension is missing).

    Parameters
    ----------
    verbose : bool, optional
        Print the report (default). The report is returned in any case.

    Returns
    -------
    dict
        ``{"versions": {...}, "problems": [...], "pyvista_backend": str,
        "static": bool}``.

    Examples
    --------
    >>> report = environment_check(verbose=False)
    >>> "numpy" in report["versions"]
    True
    """
    versions: dict[str, str | None] = {}
    problems: list[str] = []
    for label, module in _PACKAGES:
        try:
            mod = importlib.import_module(module)
            versions[label] = getattr(mod, "__version__", "installed")
        except Exception:
            versions[label] = None
    for label in ("numpy", "scipy", "matplotlib", "ipywidgets", "pyvista", "scikit-image"):
        if versions.get(label) is None:
            problems.append(
                f"{label} is not installed: run `pip install -e .` in the course folder"
            )
    if versions.get("ipywidgets") and versions.get("jupyterlab_widgets") is None:
        problems.append(
            "the JupyterLab widget extension (jupyterlab_widgets) is missing: sliders will "
            "show as text. Run `pip install jupyterlab_widgets` and reload the page"
        )
    if versions.get("vtk") is None and versions.get("pyvista"):
        problems.append("vtk is missing: 3D scenes cannot render (pip install vtk)")
    if not os.environ.get("DISPLAY") and not os.environ.get("VTK_DEFAULT_OPENGL_WINDOW"):
        problems.append("no display and no VTK_DEFAULT_OPENGL_WINDOW: 3D may fail to render")
    report = EnvironmentReport({
        "python": sys.version.split()[0],
        "versions": versions,
        "problems": problems,
        "pyvista_backend": pyvista_backend(),
        "static": is_static(),
        "kernel": _in_kernel(),
    })
    if verbose:
        print(f"anim_course environment – Python {report['python']}")
        for label, v in versions.items():
            print(f"  {label:<20} {v if v else 'MISSING'}")
        print(f"  3D backend           {report['pyvista_backend']}")
        if report["static"]:
            print("  static export mode: widgets are drawn as still images")
        if problems:
            print("Problems:")
            for p in problems:
                print("  ✘ " + p)
        else:
            print("Everything the course needs is here. ✔")
        if _in_kernel() and not is_static():
            _widget_probe()
    return report


def _widget_probe() -> None:
    """Show a line that reads "widgets render here" only where widgets really render.

    The output carries a widget view and a plain-text fallback: a front end that can
    draw widgets shows the green widget, one that cannot shows the fallback, which says
    what to do.
    """
    from IPython.display import display

    probe = widgets.HTML("<span style='color:#1b7f3b'>✔ Interactive widgets render in this "
                         "front end: sliders and Play buttons will work.</span>")
    display({
        "application/vnd.jupyter.widget-view+json": {
            "model_id": probe.model_id, "version_major": 2, "version_minor": 0},
        "text/plain": ("✘ Interactive widgets do NOT render in this front end: sliders will be "
                       "missing. Open the notebook in JupyterLab or Notebook 7 from the course "
                       "environment (README, 'Troubleshooting'), or read the static website."),
    }, raw=True)


# ---------------------------------------------------------------------------------------
# Figures drawn into image widgets
# ---------------------------------------------------------------------------------------


def _png_bytes(fig: Figure, dpi: float | None = None) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi or fig.dpi)
    return buf.getvalue()


def _encode_rgba(rgba) -> bytes:
    from PIL import Image as PILImage

    buf = io.BytesIO()
    PILImage.fromarray(rgba).save(buf, format="png", compress_level=1)
    return buf.getvalue()


class FigurePanel:
    """A matplotlib figure rendered into an ``ipywidgets.Image`` and redrawn in place.

    Parameters
    ----------
    fig : matplotlib.figure.Figure, optional
        The figure; a new one of ``figsize`` is made when omitted. Make it with
        :func:`figure_panel` or ``matplotlib.figure.Figure`` (not ``pyplot``) so Jupyter
        does not display it a second time.
    figsize : tuple, optional
        Size in inches of a new figure.
    dpi : float, optional
        Resolution of the rendered image.

    Notes
    -----
    Update the artists (``line.set_data``, ``patch.set_xy``) and call :meth:`refresh`;
    rebuilding a figure on every slider tick is what makes panels feel slow. For the
    fastest updates declare the artists that change with :meth:`set_animated`: the rest
    of the figure (axes, ticks, labels, key shapes) is then drawn once and kept as a
    background, and a refresh only draws the changing artists over it (blitting). Call
    :meth:`invalidate` after changing anything else (axis limits, static artists).
    """

    def __init__(self, fig: Figure | None = None, *, figsize=(6, 4), dpi: float = 90):
        if fig is None:
            with matplotlib.rc_context(STYLE):
                fig = Figure(figsize=figsize, layout="constrained")
        FigureCanvasAgg(fig)
        self.fig = fig
        self.dpi = dpi
        self.widget = widgets.Image(format="png")
        self.render_ms = 0.0
        self._animated: list = []
        self._background = None

    def set_animated(self, *artists) -> None:
        """Declare the artists that change between refreshes (enables blitting)."""
        for a in artists:
            a.set_animated(True)
        self._animated.extend(artists)
        self._background = None

    def invalidate(self) -> None:
        """Forget the cached background (after changing limits or static artists)."""
        self._background = None

    def _render(self) -> bytes:
        import numpy as np

        if not self._animated:
            return _png_bytes(self.fig, self.dpi)
        canvas = self.fig.canvas
        if self._background is None:
            if self.fig.dpi != self.dpi:
                self.fig.set_dpi(self.dpi)
            canvas.draw()  # animated artists are left out of a normal draw
            if self.fig.get_layout_engine() is not None:
                self.fig.set_layout_engine("none")  # freeze the layout found by that draw
            self._background = canvas.copy_from_bbox(self.fig.bbox)
        else:
            canvas.restore_region(self._background)
        for a in self._animated:
            if a.get_visible():
                self.fig.draw_artist(a)
        return _encode_rgba(np.asarray(canvas.buffer_rgba()))

    def refresh(self) -> None:
        """Redraw the figure into the widget."""
        t0 = time.perf_counter()
        self.widget.value = self._render()
        self.render_ms = 1e3 * (time.perf_counter() - t0)

    def png(self) -> bytes:
        """The current picture as PNG bytes."""
        return self._render()

    def _repr_png_(self) -> bytes:
        return self.png()


def figure_panel(nrows: int = 1, ncols: int = 1, *, figsize=(6, 4), dpi: float = 90, **kw):
    """Make a :class:`FigurePanel` with a grid of axes.

    Returns
    -------
    panel : FigurePanel
    axes : matplotlib Axes or array of Axes (as ``Figure.subplots`` returns them)

    Examples
    --------
    >>> panel, ax = figure_panel(figsize=(3, 2))
    >>> _ = ax.plot([0, 1], [0, 1])
    >>> panel.png()[:4] == b"\\x89PNG"
    True
    """
    with matplotlib.rc_context(STYLE):
        fig = Figure(figsize=figsize, layout="constrained")
        axes = fig.subplots(nrows, ncols, **kw)
    return FigurePanel(fig, dpi=dpi), axes


# ---------------------------------------------------------------------------------------
# Controls
# ---------------------------------------------------------------------------------------

_DESC_STYLE = {"description_width": "initial"}


def slider(
    description: str,
    low: float,
    high: float,
    step: float,
    value: float | None = None,
    *,
    continuous: bool = True,
    readout_format: str = ".3g",
    log: bool = False,
    width: str = "320px",
) -> widgets.Widget:
    """A float slider for a lecture parameter (t, h, k, …).

    ``continuous=False`` updates only when the handle is released: use it for anything
    that reruns a simulation. ``log=True`` makes a logarithmic slider (``low`` and
    ``high`` are then the values, not exponents), handy for step sizes and stiffnesses.

    Examples
    --------
    >>> s = slider("t", 0, 1, 0.01, 0.5)
    >>> s.value
    0.5
    """
    import math

    if value is None:
        value = low
    if log:
        return widgets.FloatLogSlider(
            value=value, base=10, min=math.log10(low), max=math.log10(high), step=step,
            description=description, continuous_update=continuous,
            readout_format=readout_format, style=_DESC_STYLE, layout={"width": width},
        )
    return widgets.FloatSlider(
        value=value, min=low, max=high, step=step, description=description,
        continuous_update=continuous, readout_format=readout_format, style=_DESC_STYLE,
        layout={"width": width},
    )


def int_slider(
    description: str, low: int, high: int, value: int | None = None, *,
    step: int = 1, continuous: bool = True, width: str = "320px",
) -> widgets.IntSlider:
    """An integer slider (vertex counts, iterations, frame numbers)."""
    return widgets.IntSlider(
        value=low if value is None else value, min=low, max=high, step=step,
        description=description, continuous_update=continuous, style=_DESC_STYLE,
        layout={"width": width},
    )


def toggle(description: str, value: bool = True) -> widgets.Checkbox:
    """An on/off switch (for instance edge tweaking on/off)."""
    return widgets.Checkbox(value=value, description=description, indent=False,
                            style=_DESC_STYLE)


def dropdown(description: str, options: Sequence | Mapping, value: Any = None) -> widgets.Dropdown:
    """A choice between methods (``{"label": value}`` or a list)."""
    w = widgets.Dropdown(options=options, description=description, style=_DESC_STYLE)
    if value is not None:
        w.value = value
    return w


class Readout:
    """A one-line diagnostics display: ``name = value`` pairs, red on a warning.

    Examples
    --------
    >>> r = Readout()
    >>> r.update({"closure error": 1.2e-15, "area": 3.0})
    >>> "closure error" in r.widget.value
    True
    """

    def __init__(self) -> None:
        self.widget = widgets.HTML(value="")

    @staticmethod
    def _fmt(v: Any) -> str:
        if isinstance(v, float):
            return f"{v:.4g}"
        return str(v)

    def update(self, values: Mapping[str, Any] | None, warning: str | None = None) -> None:
        """Show ``values``; a ``warning`` (or a ``"warning"`` key) is shown in red."""
        values = dict(values or {})
        warning = warning or values.pop("warning", None)
        import html as _html

        parts = [
            f"<span style='margin-right:1.2em'><b>{_html.escape(str(k))}</b> = "
            f"<code>{_html.escape(self._fmt(v))}</code></span>"
            for k, v in values.items()
        ]
        if warning:
            parts.append(
                f"<span style='color:#b3261e;font-weight:bold'>⚠ {_html.escape(str(warning))}</span>"
            )
        self.widget.value = "<div style='font-size:13px'>" + "".join(parts) + "</div>"

    def error(self, message: str) -> None:
        """Show an error message (the panel keeps its last good picture)."""
        import html as _html

        self.widget.value = (
            "<div style='color:#b3261e;font-size:13px'><b>✘ This setting failed:</b> "
            f"{_html.escape(message)}<br><i>The figure shows the last setting that worked.</i></div>"
        )


class Explorer:
    """Controls, figure panels and a readout wired together.

    Parameters
    ----------
    update : callable
        ``update(**values)`` receives the current value of every control (by name),
        updates the artists of the panels and returns a dict of diagnostics for the
        readout (or None). A ``"warning"`` key is shown in red.
    controls : mapping of str to widget
        The controls, by the keyword name ``update`` expects.
    panels : FigurePanel or sequence of FigurePanel
        The figures ``update`` draws into; each is redrawn after an update.
    titles : sequence of str, optional
        Titles above the panels (side-by-side comparisons).
    run_button : bool, optional
        Only update when a Run button is pressed (for expensive simulations).
    extra : sequence of widgets, optional
        More widgets shown below the panels (for instance a :func:`player`).

    Notes
    -----
    An exception inside ``update`` is caught and shown in the readout; the panels keep
    the last picture that worked. ``last_update_ms`` holds the time of the last update
    (computation + redraw), which the benchmarks use.
    """

    def __init__(
        self,
        update: Callable[..., Mapping[str, Any] | None],
        controls: Mapping[str, widgets.Widget],
        panels: FigurePanel | Sequence[FigurePanel],
        *,
        titles: Sequence[str] | None = None,
        run_button: bool = False,
        extra: Sequence[widgets.Widget] = (),
    ) -> None:
        if not callable(update):
            raise TypeError("`update` must be callable")
        self.update_fn = update
        self.controls = dict(controls)
        self.panels = [panels] if isinstance(panels, (FigurePanel, PyVistaPanel)) else list(panels)
        self.readout = Readout()
        self.last_update_ms = 0.0
        self.last_error: str | None = None
        self.run_button = widgets.Button(description="Run", button_style="primary",
                                         icon="play") if run_button else None
        box_items = list(self.controls.values())
        if self.run_button is not None:
            self.run_button.on_click(lambda _b: self.refresh())
            box_items.append(self.run_button)
        else:
            for w in self.controls.values():
                w.observe(self._on_change, names="value")
        self.controls_box = widgets.HBox(box_items, layout={"flex_flow": "row wrap"})
        self.panels_box = side_by_side(*[p.widget for p in self.panels], titles=titles)
        self.widget = widgets.VBox(
            [self.controls_box, self.panels_box, self.readout.widget, *extra]
        )
        self.refresh()

    @property
    def values(self) -> dict[str, Any]:
        """The current value of every control, by name."""
        return {k: w.value for k, w in self.controls.items()}

    def _on_change(self, _change) -> None:
        self.refresh()

    def set(self, **values: Any) -> None:
        """Set controls programmatically (as a student moving sliders would)."""
        unknown = [k for k in values if k not in self.controls]
        if unknown:
            raise KeyError(f"no control named {unknown[0]!r}; controls are {list(self.controls)}")
        for k, v in values.items():  # set all values first, then update once
            w = self.controls[k]
            if self.run_button is None:
                w.unobserve(self._on_change, names="value")
            try:
                w.value = v
            finally:
                if self.run_button is None:
                    w.observe(self._on_change, names="value")
        self.refresh()

    def refresh(self) -> Mapping[str, Any] | None:
        """Call ``update`` with the current values and redraw; errors go to the readout."""
        t0 = time.perf_counter()
        try:
            with contextlib.ExitStack() as stack:
                for p in self.panels:  # 3D updates (clear, add_mesh) need their GL context
                    if isinstance(p, PyVistaPanel):
                        stack.enter_context(gl_context(p.plotter))
                diag = self.update_fn(**self.values)
        except Exception as exc:  # a widget must never break the notebook
            self.last_error = f"{type(exc).__name__}: {exc}"
            self.readout.error(self.last_error)
            return None
        self.last_error = None
        for p in self.panels:
            p.refresh()
        self.last_update_ms = 1e3 * (time.perf_counter() - t0)
        self.readout.update(diag)
        return diag

    def _ipython_display_(self) -> None:
        from IPython.display import HTML, Image, display

        if is_static():
            for p in self.panels:
                display(Image(data=p.png()))
            display(HTML(self.readout.widget.value))
        else:
            display(self.widget)


def player(
    n_frames: int, *, interval: int = 80, description: str = "frame", width: str = "420px"
) -> tuple[widgets.HBox, widgets.IntSlider]:
    """A Play button linked to a frame slider (scrub precomputed frames).

    Returns
    -------
    box : ipywidgets.HBox
        Play button and slider, to display.
    frame : ipywidgets.IntSlider
        The slider; observe its ``value`` (or pass it to :class:`Explorer` as a control).

    Examples
    --------
    >>> box, frame = player(10)
    >>> frame.max
    9
    """
    if int(n_frames) < 1:
        raise ValueError(f"`n_frames` must be >= 1, got {n_frames}")
    play = widgets.Play(value=0, min=0, max=int(n_frames) - 1, step=1, interval=interval,
                        description="play")
    frame = widgets.IntSlider(value=0, min=0, max=int(n_frames) - 1, description=description,
                              layout={"width": width}, style=_DESC_STYLE)
    widgets.jslink((play, "value"), (frame, "value"))
    return widgets.HBox([play, frame]), frame


def side_by_side(*items: widgets.Widget, titles: Sequence[str] | None = None) -> widgets.HBox:
    """Put widgets next to each other, each under an optional title."""
    if titles is not None and len(titles) != len(items):
        raise ValueError(f"`titles` has {len(titles)} entries for {len(items)} panels")
    cols = []
    for i, w in enumerate(items):
        if titles:
            head = widgets.HTML(f"<b>{titles[i]}</b>")
            cols.append(widgets.VBox([head, w]))
        else:
            cols.append(w)
    return widgets.HBox(cols, layout={"flex_flow": "row wrap"})


_PLAYER_JS = """
(function() {
  var root = document.getElementById("%(uid)s");
  var frames = %(frames)s;
  var img = root.querySelector("img"), slider = root.querySelector("input"),
      label = root.querySelector("span"), button = root.querySelector("button");
  var i = 0, timer = null, loop = %(loop)s;
  function show(k) { i = k; img.src = "data:image/png;base64," + frames[k]; slider.value = k;
                     label.textContent = (k + 1) + " / " + frames.length; }
  function stop() { if (timer) { clearInterval(timer); timer = null; } button.textContent = "\\u25B6"; }
  function play() {
    if (timer) { stop(); return; }
    button.textContent = "\\u275A\\u275A";
    timer = setInterval(function() {
      if (i + 1 < frames.length) { show(i + 1); }
      else if (loop) { show(0); } else { stop(); }
    }, %(interval)f);
  }
  button.onclick = play;
  slider.oninput = function() { stop(); show(parseInt(slider.value)); };
  show(0);
})();
"""


def animation_html(
    fig,
    update: Callable[[int], Any],
    n_frames: int,
    *,
    interval: float = 50,
    max_frames: int = 60,
    dpi: float | None = 72,
    default_mode: str = "loop",
    artists: Sequence | None = None,
):
    """A kernel-free animation: ``update(i)`` draws frame ``i``; returns embeddable HTML.

    At most ``max_frames`` frames are embedded (evenly spaced over ``n_frames``) to keep
    saved notebooks and exported pages small; the playback interval is stretched so the
    animation keeps its duration. The page gets a small self-contained player (play/pause,
    a frame slider, the frame number): no network, no kernel.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to animate (it is closed afterwards).
    update : callable
        ``update(i)`` changes the artists for frame ``i`` (0 ≤ i < n_frames).
    n_frames : int
        Frames of the full animation.
    interval : float, optional
        Milliseconds between frames of the full animation.
    max_frames : int, optional
        Frame cap.
    dpi : float, optional
        Resolution of the embedded frames.
    default_mode : {"loop", "once"}
        Whether playback loops.
    artists : sequence of Artist, optional
        The artists ``update`` changes. When given, the rest of the figure is drawn once
        and the frames are made by blitting, which is several times faster.

    Returns
    -------
    IPython.display.HTML
    """
    import base64
    import json
    import uuid

    import numpy as np
    from IPython.display import HTML

    n_frames = int(n_frames)
    if n_frames < 1:
        raise ValueError(f"`n_frames` must be >= 1, got {n_frames}")
    if default_mode not in ("loop", "once"):
        raise ValueError(f"`default_mode` must be 'loop' or 'once', got {default_mode!r}")
    frames = np.unique(np.linspace(0, n_frames - 1, min(n_frames, int(max_frames))).round().astype(int))
    interval = interval * n_frames / len(frames)
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    if dpi:
        fig.set_dpi(dpi)
    update(int(frames[0]))
    canvas = fig.canvas
    canvas.draw()
    if fig.get_layout_engine() is not None:  # solve the layout once, not once per frame
        fig.set_layout_engine("none")
    background = None
    if artists:
        for a in artists:
            a.set_animated(True)
        canvas.draw()
        background = canvas.copy_from_bbox(fig.bbox)
    encoded = []
    for i in frames:
        update(int(i))
        if background is not None:
            canvas.restore_region(background)
            for a in artists:
                fig.draw_artist(a)
        else:
            canvas.draw()
        encoded.append(base64.b64encode(_encode_rgba(np.asarray(canvas.buffer_rgba()))).decode())
    w, h = canvas.get_width_height()
    uid = "anim-" + uuid.uuid4().hex[:12]
    script = _PLAYER_JS % {"uid": uid, "frames": json.dumps(encoded), "interval": interval,
                           "loop": "true" if default_mode == "loop" else "false"}
    html = (
        f"<div id='{uid}' style='display:inline-block;text-align:center'>"
        f"<img width='{w}' height='{h}' style='max-width:100%;height:auto' "
        f"src='data:image/png;base64,{encoded[0]}'/><div>"
        "<button style='width:3em'>&#9654;</button> "
        f"<input type='range' min='0' max='{len(encoded) - 1}' value='0' style='width:{max(120, w - 130)}px;vertical-align:middle'/> "
        "<span style='font:12px monospace;white-space:nowrap'></span></div>"
        f"<script>{script}</script></div>"
    )
    import matplotlib.pyplot as plt

    plt.close(fig)
    return HTML(html)


# ---------------------------------------------------------------------------------------
# PyVista
# ---------------------------------------------------------------------------------------


def pyvista_backend() -> str:
    """The PyVista notebook backend for this run.

    ``ANIM_COURSE_PYVISTA_BACKEND`` wins when set. By default it is ``static`` (a PNG,
    the same from run to run, and nothing fetched from the network). In static export
    mode (the course website) it is ``html``: :func:`show` then embeds the whole scene
    as a self-contained vtk.js page, rotatable in the browser with no kernel. For free
    rotation in a live JupyterLab set ``ANIM_COURSE_PYVISTA_BACKEND=trame`` (served
    from the running kernel); PyVista's own live ``html`` widget is avoided because it
    downloads a viewer from the network.

    Examples
    --------
    >>> pyvista_backend() in {"static", "html", "trame", "client", "server"}
    True
    """
    choice = os.environ.get("ANIM_COURSE_PYVISTA_BACKEND")
    if choice:
        return choice
    if is_static():
        return "html"
    return "static"


_RENDER_LOCK = threading.RLock()


@contextlib.contextmanager
def gl_context(plotter):
    """Make ``plotter``'s OpenGL context current for the duration of the block.

    Several off-screen plotters live in one kernel (every 3D picture of a notebook);
    VTK may believe another one's context is still current. Anything that touches GL
    resources of a plotter (render, screenshot, ``clear``, ``add_mesh``,
    ``remove_actor``) must run with its own context current, under one lock.
    """
    with _RENDER_LOCK:
        rw = plotter.ren_win
        rw.MakeCurrent()
        try:
            yield plotter
        finally:
            rw.ReleaseCurrent()


def plotter_image(plotter):
    """Render an off-screen PyVista plotter and return its picture as an RGB(A) array.

    Safe from any thread: rendering happens under a lock, with the plotter's GL context
    made current before and released after (JupyterLab 4 runs widget callbacks on a
    kernel subshell thread).
    """
    with gl_context(plotter):
        plotter.render()
        return plotter.screenshot(return_img=True)


def plotter_png(plotter) -> bytes:
    """:func:`plotter_image` encoded as PNG bytes."""
    return _encode_rgba(plotter_image(plotter))


class PyVistaPanel:
    """An off-screen PyVista plotter rendered into an image widget.

    Use it where sliders drive a 3D scene (t of a morph, frame of a cloth run): update
    the meshes' points in place and call :meth:`refresh`. The picture is the same in
    JupyterLab, Voilà and tests. For free rotation, show ``panel.plotter`` with
    :func:`show`.

    Parameters
    ----------
    window_size : tuple of int, optional
        Pixel size of the rendering.
    multi_samples : int, optional
        Anti-aliasing samples; 0 (the default) is several times faster on the software
        renderer of a server without a GPU.

    Notes
    -----
    JupyterLab 4 may deliver widget messages on another thread than the one that made
    the OpenGL context. Every picture is therefore rendered under a lock with the
    context made current first and released after, so any thread can draw.
    """

    def __init__(self, window_size=(480, 360), multi_samples: int = 0, **plotter_kw) -> None:
        import pyvista as pv

        self.plotter = pv.Plotter(off_screen=True, window_size=list(window_size), **plotter_kw)
        self.plotter.ren_win.SetMultiSamples(int(multi_samples))
        self.widget = widgets.Image(format="png")
        self.render_ms = 0.0

    def png(self) -> bytes:
        """Render and return the current picture as PNG bytes."""
        return plotter_png(self.plotter)

    def refresh(self) -> None:
        t0 = time.perf_counter()
        self.widget.value = self.png()
        self.render_ms = 1e3 * (time.perf_counter() - t0)

    def _repr_png_(self) -> bytes:
        return self.png()


def show(obj: Any, **kw) -> Any:
    """Show a PyVista plotter/mesh with the course's backend choice, or anything else.

    A ``pyvista.Plotter`` is shown with :func:`pyvista_backend`; other objects are passed
    to IPython's ``display``.
    """
    from IPython.display import display

    try:
        import pyvista as pv
    except Exception:  # pragma: no cover - pyvista missing is reported by environment_check
        pv = None
    if pv is not None and isinstance(obj, pv.Plotter):
        backend = kw.pop("jupyter_backend", pyvista_backend())
        if backend == "html" and is_static():
            # exported page: embed the whole scene (vtk.js viewer and data) in an iframe,
            # rotatable in the browser with no kernel and no network
            import warnings

            from IPython.display import HTML

            page = obj.trame.export_html(None).getvalue()
            src = page.replace("&", "&amp;").replace('"', "&quot;")
            w, h = obj.window_size
            with warnings.catch_warnings():  # IPython suggests IFrame, which needs a URL
                warnings.filterwarnings("ignore", message="Consider using IPython.display.IFrame")
                display(HTML(f'<iframe srcdoc="{src}" style="width:{w}px;max-width:100%;'
                             f'height:{h}px;border:1px solid #ddd"></iframe>'))
            obj.close()
            return None
        return obj.show(jupyter_backend=backend, **kw)
    if pv is not None and isinstance(obj, pv.DataSet):
        return obj.plot(jupyter_backend=kw.pop("jupyter_backend", pyvista_backend()), **kw)
    display(obj)
    return None
