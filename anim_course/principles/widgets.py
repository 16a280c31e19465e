"""Figures, animations and panels for notebook 00_introduction."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Ellipse

from .. import ui
from .easing import EASINGS, ease, spacing
from .motion import bouncing_ball, held_value, overlapping_chain, squash_stretch

__all__ = ["frame_rate_animation", "FrameRateExplorer", "EasingExplorer", "SquashExplorer",
           "bouncing_ball_animation", "chain_points", "chain_animation", "depth_scene",
           "DepthOfFieldExplorer"]

FPS_LIST = (6, 12, 24, 60)


def _motion(t):
    """The demo motion: one sweep across and back per second, with a bob."""
    x = 0.5 - 0.45 * np.cos(2 * np.pi * t)
    y = 0.5 + 0.25 * np.sin(4 * np.pi * t)
    return x, y


def frame_rate_animation(fps_list=FPS_LIST, duration: float = 1.0, max_frames: int = 60):
    """The same motion shown at several frame rates, as a kernel-free animation.

    The animation runs at 60 pictures per second; each row only changes its picture when
    its own frame rate would, so 6 fps visibly jerks and 24–60 fps look continuous.
    """
    fig = Figure(figsize=(5, 1.1 * len(fps_list)), layout="constrained")
    axes = fig.subplots(len(fps_list), 1)
    dots = []
    for ax, fps in zip(np.atleast_1d(axes), fps_list):
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_ylabel(f"{fps} fps", rotation=0, labelpad=25, va="center")
        (d,) = ax.plot([], [], "o", ms=14, color="#d95f02")
        dots.append((d, fps))
    n = int(round(60 * duration))

    def draw(i):
        t = i / 60.0
        for d, fps in dots:
            x, y = _motion(float(held_value(lambda s: s, t, fps)))
            d.set_data([x], [y])

    return ui.animation_html(fig, draw, n, interval=1000 / 60, max_frames=max_frames,
                             artists=[d for d, _ in dots])


class FrameRateExplorer(ui.Explorer):
    """Scrub time t: each row shows the picture its frame rate would show, with the last
    few pictures fading behind it (what persistence of vision blends together)."""

    def __init__(self, fps_list=FPS_LIST):
        panel, axes = ui.figure_panel(len(fps_list), 1, figsize=(6, 1.05 * len(fps_list)), dpi=80)
        self.rows = []
        for ax, fps in zip(axes, fps_list):
            ax.set_xlim(0, 1)
            ax.set_ylim(0, 1)
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_ylabel(f"{fps} fps", rotation=0, labelpad=25, va="center")
            ghosts = [ax.plot([], [], "o", ms=14, color="#d95f02", alpha=a)[0] for a in (0.12, 0.25, 0.45)]
            (dot,) = ax.plot([], [], "o", ms=14, color="#d95f02")
            self.rows.append((fps, ghosts, dot))
            panel.set_animated(*ghosts, dot)
        super().__init__(self._update, {"t": ui.slider("t (s)", 0.0, 1.0, 0.005, 0.3)}, panel)

    def _update(self, t):
        out = {}
        for fps, ghosts, dot in self.rows:
            k = int(np.floor(t * fps + 1e-9))
            for j, g in enumerate(ghosts):
                tk = (k - (len(ghosts) - j)) / fps
                g.set_data(*[[c] for c in _motion(tk)]) if tk >= 0 else g.set_data([], [])
            dot.set_data(*[[c] for c in _motion(k / fps)])
            out[f"frame @ {fps} fps"] = k
        return out


class EasingExplorer(ui.Explorer):
    """Choose an easing and its strength; see the curve s(u), the speed, and the spacing chart."""

    def __init__(self, kind="ease in-out", strength=2.0, n_frames=13):
        panel, (ax_c, ax_s) = ui.figure_panel(1, 2, figsize=(9, 3.4), dpi=80,
                                              gridspec_kw={"width_ratios": [1, 1.4]})
        u = np.linspace(0, 1, 201)
        ax_c.plot(u, u, color="0.7", ls="--", lw=1)
        ax_c.set_xlim(0, 1)
        ax_c.set_ylim(-0.25, 1.15)
        ax_c.set_xlabel("time u")
        ax_c.set_ylabel("progress s(u)")
        (self.curve,) = ax_c.plot([], [], color="#1b9e77", lw=2)
        (self.frames,) = ax_c.plot([], [], "o", color="#d95f02", ms=4)
        ax_s.set_xlim(-0.3, 1.1)
        ax_s.set_ylim(-0.6, 0.6)
        ax_s.set_yticks([])
        ax_s.set_xlabel("position along the move (one dot per frame)")
        ax_s.axhline(0, color="0.6", lw=1)
        (self.ticks,) = ax_s.plot([], [], "|", color="k", ms=25, mew=1.5)
        (self.balls,) = ax_s.plot([], [], "o", color="#d95f02", alpha=0.35, ms=12)
        self.u = u
        panel.set_animated(self.curve, self.frames, self.ticks, self.balls)
        controls = {
            "kind": ui.dropdown("easing", list(EASINGS), kind),
            "strength": ui.slider("strength p", 1.0, 5.0, 0.1, strength),
            "n_frames": ui.int_slider("frames", 3, 40, n_frames),
        }
        super().__init__(self._update, controls, panel)

    def _update(self, kind, strength, n_frames):
        s = ease(self.u, kind, strength)
        self.curve.set_data(self.u, s)
        uf = np.linspace(0, 1, n_frames)
        x = spacing(n_frames, kind, strength)
        self.frames.set_data(uf, x)
        self.ticks.set_data(x, np.zeros_like(x))
        self.balls.set_data(x, np.zeros_like(x))
        gaps = np.diff(x)
        return {"first gap": float(gaps[0]), "middle gap": float(gaps[len(gaps) // 2]),
                "last gap": float(gaps[-1])}


class SquashExplorer(ui.Explorer):
    """Stretch a ball along its motion; the width follows so the area stays the same."""

    def __init__(self, stretch=1.5):
        panel, ax = ui.figure_panel(figsize=(4.5, 3.6), dpi=80)
        ax.set_xlim(-2, 2)
        ax.set_ylim(-1.6, 1.6)
        ax.set_aspect("equal")
        ax.add_patch(Circle((0, 0), 0.5, fill=False, ls="--", color="0.6"))
        self.ell = Ellipse((0, 0), 1.0, 1.0, color="#d95f02", alpha=0.8)
        ax.add_patch(self.ell)
        panel.set_animated(self.ell)
        super().__init__(self._update, {"stretch": ui.slider("stretch", 0.4, 2.5, 0.05, stretch)}, panel)

    def _update(self, stretch):
        sy, sx = squash_stretch(stretch)  # stretch along the (vertical) motion
        self.ell.set_width(1.0 * sx)
        self.ell.set_height(1.0 * sy)
        return {"height × width": sx * sy, "area / rest area": (sx * sy)}


def bouncing_ball_animation(duration=2.5, fps=24, squash=True, max_frames=60):
    """A bouncing ball with (or without) squash and stretch, as a kernel-free animation."""
    run = bouncing_ball(duration=duration, fps=fps, h0=1.0, radius=0.1)
    fig = Figure(figsize=(3.2, 3.2), layout="constrained")
    ax = fig.subplots()
    ax.set_xlim(-0.6, 0.6)
    ax.set_ylim(-0.05, 1.2)
    ax.set_aspect("equal")
    ax.axhline(0, color="k", lw=1)
    ax.set_xticks([])
    ell = Ellipse((0, 0.1), 0.2, 0.2, color="#d95f02")
    ax.add_patch(ell)
    title = ax.set_title("")

    def draw(i):
        s = run.stretch[i] if squash else 1.0
        h = 0.2 * s
        ell.set_height(h)
        ell.set_width(0.2 / s)
        ell.set_center((0, run.y[i] + (h / 2 if run.y[i] < 0.1 else 0.1)))
        title.set_text(f"t = {run.t[i]:.2f} s, stretch {s:.2f}")

    return ui.animation_html(fig, draw, len(run.t), interval=1000 / fps, max_frames=max_frames,
                             artists=[ell, title])


def chain_points(angles, link=1.0):
    """Joint positions of a chain from its absolute angles (rows: frames)."""
    angles = np.atleast_2d(angles)
    steps = link * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    return np.concatenate([np.zeros((angles.shape[0], 1, 2)), np.cumsum(steps, axis=1)], axis=1)


def chain_animation(base, dt, n_links=4, max_frames=60):
    """A tail whose base swings then stops, links lagging: overlapping action, kernel-free."""
    ang = overlapping_chain(base, dt, n_links=n_links)
    pts = chain_points(ang)
    fig = Figure(figsize=(3.6, 3.2), layout="constrained")
    ax = fig.subplots()
    r = n_links + 1.2
    ax.set_xlim(-0.5, r)
    ax.set_ylim(-r / 1.4, r / 1.4)
    ax.set_aspect("equal")
    (line,) = ax.plot([], [], "-o", color="#7570b3", lw=3)
    title = ax.set_title("")

    def draw(i):
        line.set_data(pts[i, :, 0], pts[i, :, 1])
        title.set_text(f"t = {i * dt:.2f} s")

    return ui.animation_html(fig, draw, len(base), interval=1000 * dt, max_frames=max_frames,
                             artists=[line, title])


def depth_scene(shape=(160, 240), seed=0):
    """A generated scene: discs at different depths, as (colour image, depth map)."""
    rng = np.random.default_rng(seed)
    H, W = shape
    yy, xx = np.mgrid[0:H, 0:W]
    img = np.ones((H, W, 3)) * np.array([0.85, 0.9, 1.0])
    depth = np.full((H, W), 10.0)
    discs = sorted([(rng.uniform(1, 9), rng.uniform(0, W), rng.uniform(0, H)) for _ in range(14)],
                   reverse=True)
    for z, cx, cy in discs:  # far first, near last (painter's order)
        r = 36.0 / z + 6
        m = (xx - cx) ** 2 + (yy - cy) ** 2 < r * r
        img[m] = rng.uniform(0.1, 0.9, 3)
        depth[m] = z
    return img, depth


class DepthOfFieldExplorer(ui.Explorer):
    """Move the focus distance: what is far from it is blurred (depth of field, 景深)."""

    def __init__(self, shape=(160, 240)):
        from skimage.filters import gaussian

        self._gaussian = gaussian
        self.img, self.depth = depth_scene(shape)
        self.levels = np.unique(self.depth)
        panel, ax = ui.figure_panel(figsize=(5, 3.5), dpi=80)
        ax.set_axis_off()
        self.im = ax.imshow(self.img)
        panel.set_animated(self.im)
        controls = {"focus": ui.slider("focus distance", 1.0, 10.0, 0.25, 3.0, continuous=False),
                    "aperture": ui.slider("aperture", 0.0, 3.0, 0.25, 1.5, continuous=False)}
        super().__init__(self._update, controls, panel)

    def _update(self, focus, aperture):
        # blur each depth layer by its circle of confusion ∝ aperture·|z − focus|
        out = np.zeros_like(self.img)
        for z in self.levels:
            sigma = aperture * abs(z - focus)
            layer = self._gaussian(self.img, sigma=sigma, channel_axis=-1) if sigma > 0 else self.img
            m = self.depth == z
            out[m] = layer[m]
        self.im.set_data(np.clip(out, 0, 1))
        return {"sharp depth": f"{focus:.2f}"}
