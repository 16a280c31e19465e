"""Interactive panels of the crowds notebook (04_crowds): the only display code of the topic.

Every panel is built from :mod:`anim_course.ui` (``Explorer``, ``figure_panel``,
sliders) and has a kernel-free twin (a static figure or ``ui.animation_html``).
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.patches import Circle, Polygon, Rectangle

from .. import ui
from .boids import BoidParams, simulate_boids
from .simulate import neighbor_lists
from .steering import (arrival, evasion, flee, flow_field_following, leader_following,
                       obstacle_avoidance, path_following, predict_position, pursuit, seek,
                       wander)
from .vehicle import VehicleParams, simulate_vehicles
from .velocity_obstacles import reciprocal_velocity_obstacle, velocity_obstacle

__all__ = ["agent_collection", "draw_velocity_space", "vo_rvo_stepper", "vo_rvo_animation",
           "boids_explorer", "draw_flock", "STEERING_DEMOS", "steering_run",
           "steering_explorer", "draw_steering", "draw_room", "draw_corridor",
           "trajectory_figure"]

COLORS = {"vo": "#c0392b", "rvo": "#1f77b4", "orca": "#2ca02c", "social_force": "#9467bd"}


def agent_collection(ax, positions, radius, colors=None, **kw):
    """Discs of radius ``radius`` in data units, updatable with ``set_offsets``."""
    n = len(positions)
    d = 2 * np.broadcast_to(np.asarray(radius, float), (n,))
    coll = EllipseCollection(d, d, np.zeros(n), units="xy", offsets=positions,
                             offset_transform=ax.transData, facecolors=colors if colors is not None else "#9ecae1",
                             edgecolors="k", linewidths=0.5, **kw)
    ax.add_collection(coll)
    return coll


# ---------------------------------------------------------------------------------------
# Velocity obstacles: step through a run and watch the cones
# ---------------------------------------------------------------------------------------


def _cones(res, k, agent, kind):
    """VO or RVO cones of ``agent`` at frame k from all its neighbours (state of frame k,
    velocities of frame k: those are the v_A, v_B the next choice sees)."""
    x = res.trajectory[k]
    v = res.velocities[k]
    r = res.params["agent_radius"]
    nb = neighbor_lists(x, res.params["neighbor_dist"], res.params["max_neighbors"])[agent]
    nb = nb[nb < len(x)]
    out = []
    for j in nb:
        if kind == "vo":
            out.append(velocity_obstacle(x[agent], x[j], v[j], r, r))
        else:
            out.append(reciprocal_velocity_obstacle(x[agent], x[j], v[agent], v[j], r, r))
    return out


def draw_velocity_space(ax, res, k, agent, kind, *, length=None, artists=None):
    """Draw the cones of ``agent`` at frame ``k`` (kind "vo" or "rvo"), its current
    velocity, its next velocity (frame k+1) and its preferred velocity. Returns the
    artists (pass them back to update in place)."""
    vmax = res.params["max_speed"]
    L = length or 3 * vmax
    cones = _cones(res, k, agent, kind)
    if artists is None:
        ax.set_xlim(-1.6 * vmax, 1.6 * vmax)
        ax.set_ylim(-1.6 * vmax, 1.6 * vmax)
        ax.set_aspect("equal")
        ax.add_patch(Circle((0, 0), vmax, fill=False, ls="--", color="0.5"))
        ax.set_xlabel("$v_x$")
        ax.set_ylabel("$v_y$")
        artists = {"polys": [], "cur": ax.plot([], [], "ko", ms=6, label="$v_A$ now")[0],
                   "nxt": ax.plot([], [], "*", color="gold", mec="k", ms=13,
                                  label="$v_A'$ chosen")[0],
                   "apex": ax.plot([], [], "k+", ms=8, label="apex")[0],
                   "pref": ax.plot([], [], "gx", ms=9, mew=2, label="$v^{pref}$")[0]}
        ax.legend(loc="lower left", fontsize=7, ncol=2)
    for p in artists["polys"]:
        p.remove()
    artists["polys"] = []
    col = COLORS[kind]
    for c in cones:
        poly = Polygon(c.polygon(L), closed=True, alpha=0.25, color=col, lw=0)
        ax.add_patch(poly)
        artists["polys"].append(poly)
    v = res.velocities
    artists["cur"].set_data([v[k, agent, 0]], [v[k, agent, 1]])
    kn = min(k + 1, len(v) - 1)
    artists["nxt"].set_data([v[kn, agent, 0]], [v[kn, agent, 1]])
    ap = np.array([c.apex for c in cones]) if cones else np.empty((0, 2))
    artists["apex"].set_data(ap[:, 0], ap[:, 1])
    g = res.trajectory[-1, agent] if "goals" not in res.params else res.params["goals"][agent]
    e = g - res.trajectory[k, agent]
    d = np.linalg.norm(e)
    pref = e / d * min(vmax, d / res.params["dt"]) if d > 0 else np.zeros(2)
    artists["pref"].set_data([pref[0]], [pref[1]])
    inside = any(bool(c.contains(v[kn, agent])) for c in cones)
    return artists, inside


def vo_rvo_stepper(results: dict, goals, agent: int = 0, *, title_world="world"):
    """Side-by-side stepping of runs (e.g. ``{"vo": res_vo, "rvo": res_rvo}``): for each,
    the agents in the plane (top) and the selected agent's cones in velocity space
    (bottom). A step slider moves one time step at a time."""
    kinds = list(results)
    steps = min(r.steps for r in results.values())
    panels, state = [], {}
    for kind in kinds:
        res = results[kind]
        res.params["goals"] = np.asarray(goals, float)
        panel, (axw, axv) = ui.figure_panel(2, 1, figsize=(4.2, 7.4), dpi=80)
        X = res.trajectory
        lim = np.abs(X).max() * 1.1 + 1
        axw.set_xlim(-lim, lim)
        axw.set_ylim(-lim, lim)
        axw.set_aspect("equal")
        cols = np.where(np.arange(X.shape[1]) == agent, "#f39c12", "#9ecae1")
        coll = agent_collection(axw, X[0], res.params["agent_radius"], cols)
        trail, = axw.plot([], [], "-", color="#f39c12", lw=1)
        axw.set_title(f"{kind.upper()}: agents")
        axv.set_title(f"{kind.upper()} cones of agent {agent} (velocity space)")
        art, _ = draw_velocity_space(axv, res, 0, agent, kind)
        state[kind] = dict(res=res, coll=coll, trail=trail, art=art, axv=axv)
        panels.append(panel)

    def update(step, agent_id):
        diag = {}
        for kind in kinds:
            s = state[kind]
            res = s["res"]
            k = min(step, res.steps)
            s["coll"].set_offsets(res.trajectory[k])
            s["trail"].set_data(res.trajectory[: k + 1, agent_id, 0],
                                res.trajectory[: k + 1, agent_id, 1])
            cols = np.where(np.arange(res.trajectory.shape[1]) == agent_id, "#f39c12", "#9ecae1")
            s["coll"].set_facecolors(cols)
            s["axv"].set_title(f"{kind.upper()} cones of agent {agent_id}")
            s["art"], inside = draw_velocity_space(s["axv"], res, k, agent_id, kind,
                                                   artists=s["art"])
            diag[f"{kind} min dist"] = float(res.min_distance[: k + 1].min())
            diag[f"{kind} v_y"] = float(res.velocities[k, agent_id, 1])
        return diag

    controls = {"step": ui.int_slider("step", 0, steps, 0),
                "agent_id": ui.int_slider("agent", 0, results[kinds[0]].trajectory.shape[1] - 1,
                                          agent)}
    return ui.Explorer(update, controls, panels, titles=[k.upper() for k in kinds])


def vo_rvo_animation(results: dict, goals, agent: int = 0, n_frames: int = 40):
    """Kernel-free twin of :func:`vo_rvo_stepper`: a jshtml animation of the cones."""
    from matplotlib.figure import Figure
    kinds = list(results)
    fig = Figure(figsize=(3.3 * len(kinds), 3.3), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(kinds)))
    arts = {}
    for ax, kind in zip(axes, kinds):
        results[kind].params["goals"] = np.asarray(goals, float)
        arts[kind], _ = draw_velocity_space(ax, results[kind], 0, agent, kind)
        ax.set_title(f"{kind.upper()} cones, agent {agent}")
        ax.get_legend().remove()
    steps = min(r.steps for r in results.values())

    def frame(i):
        for ax, kind in zip(axes, kinds):
            arts[kind], _ = draw_velocity_space(ax, results[kind], i, agent, kind,
                                                artists=arts[kind])
            ax.set_title(f"{kind.upper()} cones, step {i}")
    return ui.animation_html(fig, frame, min(steps, n_frames) if steps < n_frames else steps,
                             max_frames=n_frames)


def trajectory_figure(results: dict, radius=None, titles=None):
    """Static figure: the paths of every agent, one panel per run, with min distance."""
    from matplotlib.figure import Figure
    fig = Figure(figsize=(3.4 * len(results), 3.4), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(results)))
    for ax, (name, res) in zip(axes, results.items()):
        X = res.trajectory
        segs = np.transpose(X, (1, 0, 2))
        lc = LineCollection(segs, cmap="hsv", lw=0.8)
        lc.set_array(np.arange(X.shape[1]))
        ax.add_collection(lc)
        agent_collection(ax, X[-1], res.params["agent_radius"])
        lim = np.abs(X).max() * 1.05 + 1
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_aspect("equal")
        t = (titles or {}).get(name, name)
        ax.set_title(f"{t}\nmin dist {res.min_distance.min():.3f}, "
                     f"last arrival step {res.all_arrived_step}", fontsize=9)
    return fig


# ---------------------------------------------------------------------------------------
# Boids
# ---------------------------------------------------------------------------------------


def draw_flock(ax, x, v, box, artists=None):
    """Arrows for boids (quiver), updated in place when ``artists`` is given."""
    if artists is None:
        ax.set_xlim(0, box)
        ax.set_ylim(0, box)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        q = ax.quiver(x[:, 0], x[:, 1], v[:, 0], v[:, 1], angles="xy", scale_units="xy",
                      scale=2.0, width=0.006, color="#34495e")
        return q
    artists.set_offsets(x)
    artists.set_UVC(v[:, 0], v[:, 1])
    return artists


def boids_explorer(n: int = 150, steps: int = 200, box: float = 15.0, seed: int = 0):
    """Flock explorer: weights and radii of the three rules, rules on/off, priority vs
    weighted sum; the flock at the last step and polarization / min distance over time."""
    panel, (ax, axp) = ui.figure_panel(1, 2, figsize=(8.4, 3.8), dpi=80)
    res0 = simulate_boids(n, steps, box=box, seed=seed)
    q = draw_flock(ax, res0.positions[-1], res0.velocities[-1], box)
    lp, = axp.plot(res0.polarization, label="polarization")
    axd = axp.twinx()
    ld, = axd.plot(res0.min_distance, color="#c0392b", lw=0.8, label="min distance")
    axp.set_ylim(0, 1.05)
    axp.set_xlabel("step")
    axp.set_ylabel("polarization |⟨v/|v|⟩|")
    axd.set_ylabel("min distance", color="#c0392b")
    ax.set_title("flock at the last step")

    def update(w_sep, w_ali, w_coh, radius, sep_radius, separation, alignment, cohesion,
               combine):
        p = BoidParams(radius=radius, separation_radius=sep_radius,
                       weights=(w_sep, w_ali, w_coh),
                       enabled=(separation, alignment, cohesion), combine=combine)
        res = simulate_boids(n, steps, box=box, seed=seed, params=p)
        draw_flock(ax, res.positions[-1], res.velocities[-1], box, q)
        lp.set_ydata(res.polarization)
        ld.set_ydata(res.min_distance)
        axd.set_ylim(0, max(1e-3, res.min_distance.max()) * 1.1)
        return {"polarization": res.polarization[-1],
                "min distance (last 50)": float(res.min_distance[-50:].min())}

    c = dict(
        w_sep=ui.slider("w separation", 0, 4, 0.1, 1.5, continuous=False),
        w_ali=ui.slider("w alignment", 0, 4, 0.1, 2.0, continuous=False),
        w_coh=ui.slider("w cohesion", 0, 4, 0.1, 1.0, continuous=False),
        radius=ui.slider("radius", 0.5, 5, 0.1, 2.0, continuous=False),
        sep_radius=ui.slider("separation radius", 0.1, 2, 0.05, 0.8, continuous=False),
        separation=ui.toggle("1 collision avoidance", True),
        alignment=ui.toggle("2 velocity matching", True),
        cohesion=ui.toggle("3 flock centering", True),
        combine=ui.dropdown("combine", ["priority", "weighted"], "priority"),
    )
    return ui.Explorer(update, c, panel)


# ---------------------------------------------------------------------------------------
# Steering behaviours: one scene per behaviour, geometry drawn
# ---------------------------------------------------------------------------------------

_P = VehicleParams(mass=1.0, max_force=3.0, max_speed=2.0)
_DT = 0.05
_PATH = np.array([[0.0, 0.0], [8.0, 0.0], [14.0, 6.0], [22.0, 6.0]])
_OBST = np.array([[6.0, 0.3], [12.0, -0.6], [17.0, 0.8]])
_OBST_R = np.array([1.2, 1.0, 1.3])


def _flow_field():
    yy, xx = np.mgrid[-6:7, -6:7].astype(float)
    F = np.stack([-yy, xx], axis=2)                       # a vortex
    F /= np.maximum(np.linalg.norm(F, axis=2, keepdims=True), 1e-9)
    return F * 1.5, (-6.0, -6.0), 1.0


STEERING_DEMOS = ("seek", "flee", "arrival", "pursuit", "evasion", "wander",
                  "obstacle avoidance", "path following", "flow field", "leader following")


def steering_run(behaviour: str, param: float, steps: int = 240, seed: int = 0):
    """Simulate one steering demo; returns (X, V, extra) with the target's track etc.

    ``param`` is the behaviour's main parameter: the prediction interval T (pursuit,
    evasion: ``T < 0`` means "use distance / speed"), the slowing distance (arrival),
    the look-ahead (obstacle avoidance), the path radius (path following), the
    prediction time (flow field), the distance behind (leader following), the jitter
    (wander)."""
    rng = np.random.default_rng(seed)
    extra = {}
    quarry0, vq = np.array([2.0, 6.0]), np.array([1.0, -0.2])
    T = None if param < 0 else param
    if behaviour in ("seek", "flee", "arrival"):
        x0, v0 = [[0.0, 0.0]], [[0.0, 1.5]]
        tgt = np.array([8.0, 4.0])
        extra["target"] = tgt
        fn = {"seek": lambda k, x, v: seek(x, v, tgt, _P.max_speed),
              "flee": lambda k, x, v: flee(x, v, tgt, _P.max_speed),
              "arrival": lambda k, x, v: arrival(x, v, tgt, _P.max_speed, max(param, 0.1))}[behaviour]
    elif behaviour in ("pursuit", "evasion"):
        x0, v0 = [[0.0, 0.0]], [[0.0, 0.0]]
        extra["quarry"] = quarry0 + vq * (np.arange(steps + 1) * _DT)[:, None]
        if behaviour == "pursuit":
            fn = lambda k, x, v: pursuit(x, v, quarry0 + vq * k * _DT, vq, _P.max_speed, T=T)
        else:
            x0 = [[6.0, 5.0]]
            fn = lambda k, x, v: evasion(x, v, quarry0 + vq * k * _DT, vq, _P.max_speed, T=T)
        extra["vq"] = vq
    elif behaviour == "wander":
        x0, v0 = [[0.0, 0.0]], [[1.0, 0.0]]
        ang = np.zeros(1)
        store = []

        def fn(k, x, v):
            nonlocal ang
            s, ang = wander(v, ang, rng, jitter=max(param, 0.0))
            store.append(s[0].copy())
            return s
        extra["wander"] = store
    elif behaviour == "obstacle avoidance":
        x0, v0 = [[0.0, 0.0]], [[2.0, 0.0]]
        extra.update(obstacles=_OBST, radii=_OBST_R)

        def fn(k, x, v):
            s, _ = obstacle_avoidance(x, v, _OBST, _OBST_R, 0.4, max(param, 0.1), _P.max_force)
            return s + 0.5 * seek(x, v, [24.0, 0.0], _P.max_speed)
    elif behaviour == "path following":
        x0, v0 = [[0.0, 3.0]], [[2.0, 0.0]]
        extra["path"] = _PATH

        def fn(k, x, v):
            s, _ = path_following(x, v, _PATH, max(param, 0.05), 0.5, _P.max_speed)
            return s + 0.3 * seek(x, v, _PATH[-1], _P.max_speed)
    elif behaviour == "flow field":
        F, o, h = _flow_field()
        extra["field"] = (F, o, h)
        x0, v0 = [[3.0, 0.0]], [[0.0, 0.0]]
        fn = lambda k, x, v: flow_field_following(x, v, F, o, h, max(param, 0.0))[0]
    elif behaviour == "leader following":
        lead = lambda k: np.array([-6.0 + 1.0 * k * _DT, 0.3 * np.sin(0.05 * k)])
        LV = np.array([1.0, 0.0])
        extra["leader"] = np.array([lead(k) for k in range(steps + 1)])
        x0 = [[-4.0, 0.4], [-8.0, 2.0], [-8.0, -2.0], [-10.0, 0.0]]
        v0 = np.zeros((4, 2))
        fn = lambda k, x, v: leader_following(x, v, lead(k), LV, _P.max_speed,
                                              behind=max(param, 0.1))[0]
    else:
        raise ValueError(f"`behaviour` must be one of {STEERING_DEMOS}; got {behaviour!r}")
    X, V = simulate_vehicles(x0, v0, fn, _DT, steps, _P)
    return X, V, extra


def draw_steering(ax, behaviour, param, X, V, extra, k):
    """Draw a steering demo at frame ``k`` with its geometry (cleared first)."""
    ax.clear()
    ax.set_aspect("equal")
    ax.plot(X[: k + 1, :, 0], X[: k + 1, :, 1], "-", color="#34495e", lw=1)
    x, v = X[k], V[k]
    ax.quiver(x[:, 0], x[:, 1], v[:, 0], v[:, 1], angles="xy", scale_units="xy", scale=1,
              color="#34495e", width=0.005)
    ax.plot(x[:, 0], x[:, 1], "o", color="#f39c12", mec="k")
    info = {}
    T = None if param < 0 else param
    if "target" in extra:
        t = extra["target"]
        ax.plot(*t, "r*", ms=14)
        if behaviour == "arrival":
            ax.add_patch(Circle(t, param, fill=False, ls="--", color="r"))
            info["distance to target"] = float(np.linalg.norm(x[0] - t))
    if "quarry" in extra:
        Q = extra["quarry"]
        ax.plot(Q[: k + 1, 0], Q[: k + 1, 1], "-", color="#c0392b", lw=1)
        ax.plot(*Q[k], "s", color="#c0392b", ms=8, label="quarry")
        p = predict_position(x, Q[k], extra["vq"], _P.max_speed, T=T)[0]
        ax.plot([Q[k, 0], p[0]], [Q[k, 1], p[1]], ":", color="#c0392b")
        ax.plot(*p, "x", color="#c0392b", ms=10, mew=2, label="predicted (T ahead)")
        ax.legend(fontsize=7, loc="upper right")
        info["distance"] = float(np.linalg.norm(x[0] - Q[k]))
    if behaviour == "wander" and extra.get("wander"):
        f = v[0] / max(np.linalg.norm(v[0]), 1e-9)
        ax.add_patch(Circle(x[0] + 2.0 * f, 1.0, fill=False, color="g"))
        w = extra["wander"][min(k, len(extra["wander"]) - 1)]
        ax.plot(*(x[0] + w), "g.", ms=10)
    if "obstacles" in extra:
        for c, r in zip(extra["obstacles"], extra["radii"]):
            ax.add_patch(Circle(c, r, color="0.6"))
        s, thr = obstacle_avoidance(x, v, extra["obstacles"], extra["radii"], 0.4,
                                    max(param, 0.1), _P.max_force)
        f = v[0] / max(np.linalg.norm(v[0]), 1e-9)
        side = np.array([-f[1], f[0]])
        corners = np.array([x[0] + 0.4 * side, x[0] + 0.4 * side + param * f,
                            x[0] - 0.4 * side + param * f, x[0] - 0.4 * side])
        ax.add_patch(Polygon(corners, closed=True, fill=False, ec="b", ls="--"))
        if thr[0] >= 0:
            ax.add_patch(Circle(extra["obstacles"][thr[0]], extra["radii"][thr[0]],
                                fill=False, ec="r", lw=2))
            ax.annotate("", x[0] + s[0], x[0], arrowprops=dict(arrowstyle="->", color="r"))
        info["threat"] = int(thr[0])
    if "path" in extra:
        P = extra["path"]
        ax.plot(P[:, 0], P[:, 1], "k-", lw=1)
        # the path "tube" of radius param
        for a, b in zip(P[:-1], P[1:]):
            d = (b - a) / np.linalg.norm(b - a)
            nrm = np.array([-d[1], d[0]]) * param
            ax.add_patch(Polygon([a + nrm, b + nrm, b - nrm, a - nrm], closed=True,
                                 alpha=0.15, color="g", lw=0))
        s, pi = path_following(x, v, P, max(param, 0.05), 0.5, _P.max_speed)
        ax.plot(*pi.predicted[0], "bx", ms=9, mew=2)
        ax.plot([pi.predicted[0, 0], pi.projected[0, 0]],
                [pi.predicted[0, 1], pi.projected[0, 1]], "b:")
        ax.plot(*pi.projected[0], "bo", ms=5)
        info["projection distance"] = float(pi.distance[0])
        info["correcting"] = bool(pi.correcting[0])
    if "field" in extra:
        F, o, h = extra["field"]
        ny, nx = F.shape[:2]
        gx, gy = np.meshgrid(o[0] + h * np.arange(nx), o[1] + h * np.arange(ny))
        ax.quiver(gx, gy, F[..., 0], F[..., 1], color="0.6", width=0.003)
        s, pred = flow_field_following(x, v, F, o, h, max(param, 0.0))
        ax.plot(*pred[0], "bx", ms=9, mew=2)
        ax.annotate("", x[0] + s[0], x[0], arrowprops=dict(arrowstyle="->", color="r"))
        info["|S| = |F − v|"] = float(np.linalg.norm(s[0]))
    if "leader" in extra:
        Lp = extra["leader"][k]
        LV = np.array([1.0, 0.0])
        ax.plot(*Lp, "D", color="#c0392b", ms=9)
        ax.add_patch(Rectangle((Lp[0], Lp[1] - 1.0), 3.0, 2.0, fill=False, ec="r", ls="--"))
        s, front, off = leader_following(x, v, Lp, LV, _P.max_speed, behind=max(param, 0.1))
        ax.plot(*off, "r+", ms=12, mew=2)
        info["followers in front"] = int(front.sum())
    ax.set_title(f"{behaviour}, step {k}", fontsize=10)
    ax.autoscale_view()
    return info


def steering_explorer(behaviour: str = "pursuit", steps: int = 240):
    """Explorer: choose a behaviour and its parameter, scrub the time step."""
    panel, ax = ui.figure_panel(figsize=(6.5, 4.2), dpi=80)
    cache = {}

    def update(behaviour, param, step):
        key = (behaviour, round(param, 3))
        if key not in cache:
            cache[key] = steering_run(behaviour, param, steps)
        X, V, extra = cache[key]
        return draw_steering(ax, behaviour, param, X, V, extra, min(step, steps))

    c = dict(behaviour=ui.dropdown("behaviour", list(STEERING_DEMOS), behaviour),
             param=ui.slider("T / radius / look-ahead", -1, 6, 0.1, 1.0, continuous=False),
             step=ui.int_slider("step", 0, steps, steps // 2))
    return ui.Explorer(update, c, panel)


# ---------------------------------------------------------------------------------------
# Social force scenes
# ---------------------------------------------------------------------------------------


def draw_room(ax, res, k, artists=None):
    """The evacuation room at stored frame ``k`` (people as discs)."""
    fr = res.frames[k]
    inside = np.isfinite(fr[:, 0])
    if artists is None:
        for w in res.walls:
            ax.plot(w[:, 0], w[:, 1], "k-", lw=2)
        L = res.params["size"]
        ax.set_xlim(-0.3, L + 1.5)
        ax.set_ylim(-0.3, L + 0.3)
        ax.set_aspect("equal")
        artists = agent_collection(ax, np.where(inside[:, None], fr, -100.0), res.radii)
    else:
        artists.set_offsets(np.where(inside[:, None], fr, -100.0))
    ax.set_title(f"v⁰ = {res.params['desired_speed']:g} m/s, t = {res.frame_times[k]:.1f} s, "
                 f"inside: {int(inside.sum())}", fontsize=9)
    return artists


def draw_corridor(ax, res, k, artists=None):
    """Counter-flow corridor at frame ``k``: red walks right, blue walks left."""
    cols = np.where(res.direction > 0, "#e74c3c", "#3498db")
    if artists is None:
        ax.set_xlim(0, res.length)
        ax.set_ylim(0, res.width)
        ax.set_aspect("equal")
        ax.axhline(0, color="k", lw=2)
        ax.axhline(res.width, color="k", lw=2)
        artists = agent_collection(ax, res.frames[k], res.radii, cols)
    else:
        artists.set_offsets(res.frames[k])
    ax.set_title(f"t = {res.frame_times[k]:.1f} s, lane order = {res.lane_order[k]:.2f}",
                 fontsize=9)
    return artists
