"""Controls, panels and a readout wired together (:class:`Explorer`), and playback."""

from __future__ import annotations

import contextlib
import html as _html
import time
import warnings
from collections import OrderedDict
from typing import Any, Callable, Mapping, Sequence

import ipywidgets as widgets
import numpy as np
from traitlets import TraitError

from .controls import _DESC_STYLE, _shown, button, side_by_side, snap_value
from .env import is_static
from .panels import FigurePanel
from .pyvista import PyVistaPanel, gl_context

__all__ = ["Readout", "Explorer", "player"]


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _pairs(values: Mapping[str, Any]) -> str:
    # each "name = value" is one unbreakable unit: a narrow page wraps between pairs only
    return "".join(
        f"<span style='margin-right:1.2em;white-space:nowrap;display:inline-block'>"
        f"<b>{_html.escape(str(k))}</b> = <code>{_html.escape(_fmt(v))}</code></span>"
        for k, v in values.items())


def _warning(text: str) -> str:
    return (f"<span style='color:#b3261e;font-weight:bold;white-space:nowrap;"
            f"display:inline-block'>⚠ {_html.escape(str(text))}</span>")


class Readout:
    """A diagnostics display: ``name = value`` pairs, red on a warning.

    A value that is itself a mapping is shown as a line of its own under its name (one
    line per panel of a side-by-side comparison). Each ``name = value`` pair and each
    warning is kept on one line: a narrow page wraps between pairs, never inside one.

    Attributes
    ----------
    widget : ipywidgets.HTML
        The display.

    Examples
    --------
    >>> r = Readout()
    >>> r.update({"closure error": 1.2e-15, "area": 3.0})
    >>> "closure error" in r.widget.value
    True
    >>> r.update({"explicit": {"energy": 2.0, "warning": "unstable at step 4"},
    ...           "implicit": {"energy": 1.5}})
    >>> r.widget.value.count("<div")
    3
    """

    def __init__(self) -> None:
        self.widget = widgets.HTML(value="")

    def update(self, values: Mapping[str, Any] | None, warning: str | None = None) -> None:
        """Show ``values``; a ``warning`` (or a ``"warning"`` key) is shown in red.

        Parameters
        ----------
        values : mapping or None
            ``{name: value}``; a value that is a mapping is a labelled line of its own
            (it may carry its own ``"warning"``).
        warning : str, optional
            A warning shown after the values.
        """
        values = dict(values or {})
        warning = warning or values.pop("warning", None)
        flat = {k: v for k, v in values.items() if not isinstance(v, Mapping)}
        lines = [_pairs(flat) + (_warning(warning) if warning else "")] if flat or warning else []
        for k, sub in values.items():
            if isinstance(sub, Mapping):
                sub = dict(sub)
                w = sub.pop("warning", None)
                lines.append(f"<span style='margin-right:0.8em'><b>{_html.escape(str(k))}:"
                             f"</b></span>" + _pairs(sub) + (_warning(w) if w else ""))
        self.widget.value = ("<div style='font-size:13px;line-height:1.6'>"
                             + "".join(f"<div>{line}</div>" for line in lines) + "</div>")

    def error(self, message: str) -> None:
        """Show an error message (the panel keeps its last good picture).

        Parameters
        ----------
        message : str
            What went wrong.
        """
        self.widget.value = (
            "<div style='color:#b3261e;font-size:13px'><b>✘ This setting failed:</b> "
            f"{_html.escape(message)}<br><i>The figure shows the last setting that worked.</i></div>"
        )


def _key(values: Mapping[str, Any]) -> tuple:
    """A hashable key for control values (arrays by their bytes, lists by their repr)."""
    out = []
    for k, v in values.items():
        if hasattr(v, "tobytes") and hasattr(v, "shape"):
            out.append((k, (v.shape, str(v.dtype), v.tobytes())))
            continue
        try:
            hash(v)
            out.append((k, v))
        except TypeError:
            out.append((k, repr(v)))
    return tuple(out)


class Explorer:
    """Controls, figure panels, playback and a readout wired together.

    The student moves a control; the Explorer calls the topic's function with the value
    of every control (by name), redraws the panels and shows the diagnostics it returns.
    A simulation is split in two: ``compute`` (the expensive part, run when a parameter
    changes, its result cached) and ``draw`` (cheap: one frame of that result), so that
    scrubbing and playing only draw.

    Parameters
    ----------
    draw : callable
        Without ``compute``: ``draw(**values)`` receives the value of every control.
        With ``compute``: ``draw(result, **values)`` receives the computed result first.
        It updates the panels' artists and returns diagnostics for the readout: a
        mapping (a ``"warning"`` key is shown in red; a mapping value is a line of its
        own, e.g. one per panel) or None.
    controls : mapping of str to ipywidgets.Widget
        The controls (:func:`slider`, :func:`int_slider`, :func:`dropdown`, …), by the
        keyword names ``draw`` and ``compute`` expect.
    panels : FigurePanel, PyVistaPanel or sequence of them
        The pictures ``draw`` updates; each is redrawn after a call.
    compute : callable, optional
        ``compute(**values)`` with the values of every control except the ``play``
        control; its result is cached by those values (the last :attr:`CACHE_SIZE`
        results), so going back to an earlier setting, scrubbing and playing do not
        recompute. A ``RuntimeWarning`` it raises (the course's way of reporting an
        unstable step or an unreachable target) is shown in the readout each time that
        result is drawn.
    play : str, optional
        The name of an integer control (usually ``"frame"``) that gets a Play button
        over it; each tick of the button moves the slider (the two are linked in the
        kernel: one message per frame) and the frame is drawn by ``draw``. A float
        control may be played too (the button steps along its grid).
    frames : callable, optional
        ``frames(result)`` gives the number of frames of a computed result; the
        ``play`` control's range then follows each result (0 … frames − 1).
    interval : int, optional
        Milliseconds between frames when playing.
    run_button : bool, optional
        Changes of the controls (other than ``play``) take effect only when the Run
        button is pressed (for simulations that take a while).
    titles : sequence of str, optional
        Titles above the panels (side-by-side comparisons).
    draggable : mapping of str to Points, optional
        Point sets of the figures that the student drags with the mouse
        (``{"lattice": ui.Points(P, ax=ax)}``). Their current positions, ``(n, 2)``
        arrays, are passed to ``compute`` and ``draw`` under their names, like control
        values, after every drag step. Below the panels: Undo, Reset, the pointer's
        data coordinates, and a keyboard path (choose a point; type or step its x and y;
        arrow keys over the picture move it by a pixel, ten with Shift).
    extra : sequence of ipywidgets.Widget, optional
        More widgets shown below the readout.

    Attributes
    ----------
    widget : ipywidgets.VBox
        What is displayed (displaying the Explorer itself shows it).
    controls : dict
        The controls by name.
    result : object
        The result of the last ``compute`` (None without ``compute``).
    play : ipywidgets.Play or None
        The Play button.
    draggable : dict
        The draggable point sets by name (their ``positions`` are current).
    readout : Readout
        The diagnostics line.
    last_error : str or None
        The error of the last update, if it failed (shown in the readout; the panels
        keep the last picture that worked).
    last_update_ms : float
        Time of the last update (compute, draw and redraw), for benchmarks.

    Notes
    -----
    An exception inside ``compute`` or ``draw`` is caught and shown in the readout; the
    panels keep the last picture that worked. Under ``ANIM_COURSE_STATIC=1`` (the
    course website) the Explorer displays still images of its current state.

    Examples
    --------
    A pendulum whose whole motion is simulated once per length ``L``; the frame
    slider and its Play button only draw:

    >>> import numpy as np
    >>> from anim_course.ui import figure_panel, int_slider, slider
    >>> panel, ax = figure_panel(figsize=(3, 2))
    >>> (bob,) = ax.plot([], [], "o")
    >>> _ = ax.set(xlim=(-1, 1), ylim=(-2, 0.2))
    >>> def compute(L):                    # the expensive part: every frame at once
    ...     t = np.linspace(0, 4, 40)
    ...     theta = 0.5 * np.cos(np.sqrt(9.81 / L) * t)
    ...     return np.c_[L * np.sin(theta), -L * np.cos(theta)]
    >>> def draw(path, frame, L):          # cheap: one frame
    ...     bob.set_data(path[frame, :1], path[frame, 1:])
    ...     return {"x": path[frame, 0]}
    >>> ex = Explorer(draw, {"L": slider("L", 0.5, 2, 0.1, 1.0),
    ...                      "frame": int_slider("frame", 0, 39, 0)},
    ...               panel, compute=compute, play="frame")
    >>> ex.set(frame=10)                   # scrubbing: drawn from the cached motion
    >>> ex.compute_count, ex.values["frame"]
    (1, 10)
    >>> ex.set(L=2.0); ex.set(L=1.0)       # L = 1 again: its motion is still cached
    >>> ex.compute_count
    2
    """

    #: How many computed results are kept (the most recently used).
    CACHE_SIZE = 8

    def __init__(
        self,
        draw: Callable[..., Mapping[str, Any] | None],
        controls: Mapping[str, widgets.Widget],
        panels: FigurePanel | PyVistaPanel | Sequence[FigurePanel | PyVistaPanel],
        *,
        compute: Callable[..., Any] | None = None,
        play: str | None = None,
        frames: Callable[[Any], int] | None = None,
        interval: int = 80,
        run_button: bool = False,
        titles: Sequence[str] | None = None,
        draggable: Mapping[str, Any] | None = None,
        extra: Sequence[widgets.Widget] = (),
    ) -> None:
        if not callable(draw):
            raise TypeError(f"`draw` must be callable, got {type(draw).__name__}")
        if compute is not None and not callable(compute):
            raise TypeError(f"`compute` must be callable or None, got {type(compute).__name__}")
        if frames is not None and not callable(frames):
            raise TypeError(f"`frames` must be callable or None, got {type(frames).__name__}")
        if not isinstance(controls, Mapping):
            raise TypeError(f"`controls` must be a mapping name -> widget, got {type(controls).__name__}")
        self.controls = dict(controls)
        for name, w in self.controls.items():
            if not hasattr(w, "value"):
                raise TypeError(f"control {name!r} has no value: {type(w).__name__}")
        if play is not None:
            if play not in self.controls:
                raise ValueError(f"`play` must name a control, one of {list(self.controls)}; got {play!r}")
            if not isinstance(self.controls[play], (widgets.IntSlider, widgets.FloatSlider)):
                raise ValueError(f"`play` must name an integer or float slider; {play!r} is a "
                                 f"{type(self.controls[play]).__name__}")
        if frames is not None and play is None:
            raise ValueError("`frames` needs a `play` control whose range it sets")
        self.draw_fn = draw
        self.compute_fn = compute
        self.play_name = play
        self.frames_fn = frames
        self.panels = [panels] if isinstance(panels, (FigurePanel, PyVistaPanel)) else list(panels)
        self.readout = Readout()
        self.last_update_ms = 0.0
        self.last_error: str | None = None
        self.result: Any = None
        self.compute_count = 0
        self._cache: OrderedDict = OrderedDict()
        self._entry: tuple | None = None  # (key values, result, warnings) drawn now
        self._quiet = False

        self.run_button = button("Run", icon="play", style="primary") if run_button else None
        self.play = None
        play_row = []
        if play is not None:
            self.play, play_row = self._make_player(self.controls[play], interval)
        box_items = [w for k, w in self.controls.items() if k != play]
        if self.run_button is not None:
            self.run_button.on_click(lambda _b: self.refresh())
            box_items.append(self.run_button)
        for k, w in self.controls.items():
            if k == play:
                w.observe(self._on_frame, names="value")
            elif self.run_button is None:
                w.observe(self._on_change, names="value")
        if self.play is not None:  # after the frame observer: the picture leaves first
            self._link_player(self.controls[play])
        self.controls_box = widgets.HBox(box_items, layout={"flex_flow": "row wrap"})
        rows = [self.controls_box]
        if play_row:
            rows.append(widgets.HBox(play_row, layout={"flex_flow": "row wrap"}))
        self.panels_box = side_by_side(*[p.widget for p in self.panels], titles=titles)
        self.draggable = dict(draggable or {})
        self.dragging = None
        below = []
        if self.draggable:
            from .pointer import Points, _Dragging

            for name, pts in self.draggable.items():
                if name in self.controls:
                    raise ValueError(f"draggable {name!r} has the name of a control")
                if not isinstance(pts, Points):
                    raise TypeError(f"draggable {name!r} must be a ui.Points, got "
                                    f"{type(pts).__name__}")
            self.dragging = _Dragging(self, self.draggable)
            below.append(self.dragging.widget)
        self.widget = widgets.VBox([*rows, self.panels_box, *below, self.readout.widget, *extra])
        self.refresh()

    # --- playback --------------------------------------------------------------------

    def _make_player(self, ctrl, interval):
        if isinstance(ctrl, widgets.IntSlider):
            play = widgets.Play(value=ctrl.value, min=ctrl.min, max=ctrl.max, step=ctrl.step,
                                interval=int(interval), description="play")
        else:  # a float control: the button counts grid points, the kernel maps them to values
            n = int(round((ctrl.max - ctrl.min) / ctrl.step))
            play = widgets.Play(value=int(round((ctrl.value - ctrl.min) / ctrl.step)), min=0,
                                max=n, step=1, interval=int(interval), description="play")
        return play, [play, ctrl]

    def _link_player(self, ctrl) -> None:
        """Keep the Play button and its control together, in the kernel.

        A link in the browser (``jslink``) made every move of the slider send two
        messages, the Play button's and then the slider's, each a round trip through the
        kernel with its own busy/idle status, so the new picture waited behind the Play
        button's round trip (07_cloth's frame slider in JupyterLab, two cores at a load
        average of about 5: 189 ms from the key to the new picture on screen, 143 ms
        linked here; benchmarks/browser_cloth_frame.py measures both in one run).
        Linked here, a move of the slider is one message, and the Play button's new
        value leaves the kernel after the picture (this runs after the frame observer is
        registered). Playing is one message per frame too (the button's); the slider
        follows from the kernel with the picture.
        """
        play = self.play
        if isinstance(ctrl, widgets.IntSlider):
            self._play_link = widgets.link((play, "value"), (ctrl, "value"))
            return

        def to_value(change):
            v = snap_value(ctrl, min(ctrl.max, ctrl.min + change["new"] * ctrl.step))
            if v != ctrl.value:
                ctrl.value = v

        def to_index(change):
            k = int(round((change["new"] - ctrl.min) / ctrl.step))
            if k != play.value:
                play.value = k

        play.observe(to_value, names="value")
        ctrl.observe(to_index, names="value")

    def _set_frames(self, n: int) -> None:
        ctrl = self.controls[self.play_name]
        n = max(1, int(n))
        if isinstance(ctrl, widgets.IntSlider) and ctrl.max != ctrl.min + n - 1:
            self._quiet = True
            try:
                ctrl.max = ctrl.min + n - 1
                self.play.max = ctrl.max
            finally:
                self._quiet = False

    # --- updates ---------------------------------------------------------------------

    @property
    def values(self) -> dict[str, Any]:
        """The current value of every control, by name (what ``draw`` and ``compute`` get).

        A float slider's value is given as the slider shows it, to 12 significant
        digits: 0.1 rather than the 0.09999999999999999 its grid holds. Draggable point
        sets give their current positions.
        """
        out = {k: _shown(w.value) if isinstance(w, (widgets.FloatSlider, widgets.FloatLogSlider))
               else w.value for k, w in self.controls.items()}
        if self.dragging is not None:
            out.update(self.dragging.values())
        return out

    def _on_change(self, _change) -> None:
        if not self._quiet:
            self.refresh()

    def _on_frame(self, _change) -> None:
        if self._quiet:
            return
        if self.run_button is not None and self._entry is not None:
            self._redraw()  # the last Run's result, at the new frame
        else:
            self.refresh()

    def set(self, **values: Any) -> None:
        """Set controls from code, as a student moving them would, and update once.

        Every control ends up showing exactly the value it holds: a float slider's
        value is put on its grid (as the browser would put it) before it is set.

        Parameters
        ----------
        **values
            New values by control name; for a draggable point set, its new
            ``(n, 2)`` positions (undoable, like a drag).

        Raises
        ------
        KeyError
            If a name is not a control.
        ValueError
            If a value is outside a slider's range or not one of a dropdown's choices,
            or positions of a draggable set have the wrong shape.
        """
        points = {k: values.pop(k) for k in list(values) if k in self.draggable}
        unknown = [k for k in values if k not in self.controls]
        if unknown:
            raise KeyError(f"no control named {unknown[0]!r}; controls are "
                           f"{list(self.controls) + list(self.draggable)}")
        for k, P in points.items():
            shape = self.draggable[k].positions.shape
            if np.shape(P) != shape:
                raise ValueError(f"draggable {k!r} holds {shape} positions, got {np.shape(P)}")
        snapped = {}
        for k, v in values.items():  # check the sliders' ranges before changing anything
            try:
                snapped[k] = snap_value(self.controls[k], v)
            except ValueError as exc:
                raise ValueError(f"control {k!r}: {exc}") from None
        before = self.values
        self._quiet = True
        try:
            for k, v in snapped.items():
                try:
                    self.controls[k].value = v
                except TraitError as exc:  # e.g. not one of a dropdown's choices
                    for name, old in before.items():
                        self.controls[name].value = old
                    raise ValueError(f"control {k!r}: {exc}") from None
        finally:
            self._quiet = False
        if points:
            self.dragging._remember()
            for k, P in points.items():
                self.dragging.set_positions(k, P, record=False)
            self.dragging._sync_boxes()
        self.refresh()

    def _call(self, fn, *args, **kw):
        """Call ``fn`` with the 3D panels' GL contexts current; returns (value, warnings)."""
        with contextlib.ExitStack() as stack:
            for p in self.panels:  # 3D updates (clear, add_mesh) need their GL context
                if isinstance(p, PyVistaPanel):
                    stack.enter_context(gl_context(p.plotter))
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", RuntimeWarning)
                out = fn(*args, **kw)
        messages = []
        for w in caught:
            if issubclass(w.category, RuntimeWarning):
                messages.append(str(w.message))
            else:  # not ours to show: let it through as it came
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        return out, messages

    def _computed(self, values: Mapping[str, Any]):
        params = {k: v for k, v in values.items() if k != self.play_name}
        key = _key(params)
        if key in self._cache:
            self._cache.move_to_end(key)
            return self._cache[key]
        result, messages = self._call(self.compute_fn, **params)
        self.compute_count += 1
        entry = (params, result, messages)
        self._cache[key] = entry
        while len(self._cache) > self.CACHE_SIZE:
            self._cache.popitem(last=False)
        return entry

    def refresh(self) -> Mapping[str, Any] | None:
        """Compute (if the parameters are new) and draw the current values; redraw the panels.

        Returns
        -------
        mapping or None
            The diagnostics ``draw`` returned (None when the update failed).
        """
        t0 = time.perf_counter()
        values = self.values
        try:
            if self.compute_fn is not None:
                entry = self._computed(values)
                self._entry = entry
                self.result = entry[1]
                if self.frames_fn is not None:
                    self._set_frames(self.frames_fn(self.result))
                    values = self.values
        except Exception as exc:  # a widget must never break the notebook
            return self._fail(exc)
        return self._redraw(t0, values)

    def _redraw(self, t0: float | None = None, values: Mapping[str, Any] | None = None):
        t0 = time.perf_counter() if t0 is None else t0
        try:
            if self.compute_fn is None:
                diag, messages = self._call(self.draw_fn, **(values or self.values))
            else:
                params, result, computed = self._entry
                now = {**params}
                if self.play_name is not None:
                    now[self.play_name] = self.values[self.play_name]
                diag, messages = self._call(self.draw_fn, result, **now)
                messages = computed + messages
        except Exception as exc:
            return self._fail(exc)
        self.last_error = None
        for p in self.panels:
            p.refresh()
        self.last_update_ms = 1e3 * (time.perf_counter() - t0)
        diag = dict(diag or {})
        if messages and "warning" not in diag:
            diag["warning"] = messages[0]
        self.readout.update(diag)
        return diag

    def _fail(self, exc: Exception) -> None:
        self.last_error = f"{type(exc).__name__}: {exc}"
        self.readout.error(self.last_error)
        return None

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

    Prefer ``Explorer(..., play="frame")``, which adds the button, caches the computed
    frames and lays the row out; this is for a stand-alone scrubber.

    Parameters
    ----------
    n_frames : int
        Number of frames (the slider runs over 0 … n_frames − 1).
    interval : int, optional
        Milliseconds between frames when playing.
    description : str, optional
        The slider's label.
    width : str, optional
        CSS width of the slider.

    Returns
    -------
    box : ipywidgets.HBox
        Play button and slider, to display.
    frame : ipywidgets.IntSlider
        The slider; observe its ``value``.

    Raises
    ------
    ValueError
        If ``n_frames`` < 1.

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
