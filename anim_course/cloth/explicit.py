"""Explicit Euler for the cloth (显式欧拉法) and Provot's deformation limiting (约束变形).

Lecture 14, in the notes' order:

    a^{t+h} = M⁻¹ f^t,     v^{t+h} = v^t + h a^{t+h},     x^{t+h} = x^t + h v^{t+h}.

Pros (优点): one step is cheap and every particle is updated independently (并行性好).
Cons: it is only stable for small h or small stiffness k; small h means many steps, small
k makes the cloth super-elastic (超弹性). Provot's fix: after each step, springs stretched
beyond (1 + τc) l⁰ are shortened back by moving their end points (only the free one if
the other is pinned), iterated because fixing one spring can stretch its neighbours;
velocities are then made consistent with the corrected positions.

Blow-up (an unstable step) is detected from the new state: non-finite values, a spring
stretched beyond ``blowup_strain`` rest lengths or a particle faster than
``blowup_speed``. It is reported in :class:`StepInfo` and the state before the step is
returned, so results never contain NaN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import check_int, check_positive, check_scalar
from .collision import collide
from .forces import _check_state, _lengths, total_force
from .model import Cloth

__all__ = ["StepInfo", "limit_strain", "step_explicit", "detect_blowup", "BLOWUP_STRAIN",
           "BLOWUP_SPEED"]

#: A step has blown up when a spring is longer than this many rest lengths …
BLOWUP_STRAIN = 50.0
#: … or a particle is faster than this (m/s), or any value is NaN/inf.
BLOWUP_SPEED = 500.0


@dataclass
class StepInfo:
    """What happened in one step.

    Attributes
    ----------
    stable : bool
        False when the step blew up (the returned state is then the state before it).
    status : str
        ``"ok"``, ``"unstable"`` or ``"cg not converged"``.
    message : str
        Human-readable explanation (empty when all is well).
    max_strain : float
        Largest |x_j − x_i| / l⁰ after the step (1 = rest length).
    energy : float
        Total energy after the step (kinetic + elastic + gravitational), J.
    cg_iterations : int
        Conjugate-gradient iterations (0 for explicit steps).
    residual : float
        Relative residual |b − AΔv| / |b| of the linear solve (0 for explicit steps).
    limit_iterations : int
        Sweeps of deformation limiting (0 when off).
    contacts : int
        Particle–obstacle contacts resolved.
    """

    stable: bool = True
    status: str = "ok"
    message: str = ""
    max_strain: float = 1.0
    energy: float = 0.0
    cg_iterations: int = 0
    residual: float = 0.0
    limit_iterations: int = 0
    contacts: int = 0


def _colors(cloth: Cloth) -> list:
    """Split the springs into matchings (no two springs of a group share a particle).

    Greedy maximal matchings: in each group, repeatedly take every remaining spring that
    has the smallest priority at both of its particles. Computed once per cloth.
    """
    groups = cloth._cache.get("colors")
    if groups is not None:
        return groups
    n, e = cloth.n_particles, cloth.n_springs
    i, j = cloth.springs[:, 0], cloth.springs[:, 1]
    prio = np.random.default_rng(0).permutation(e)       # fixed: same groups every time
    remaining = np.arange(e)
    groups = []
    while remaining.size:                                 # loop over groups (~2 × degree)
        cand = remaining
        taken = []
        used = np.zeros(n, dtype=bool)
        while cand.size:                                  # a few rounds per group
            best = np.full(n, e, dtype=np.int64)
            np.minimum.at(best, i[cand], prio[cand])
            np.minimum.at(best, j[cand], prio[cand])
            sel = (best[i[cand]] == prio[cand]) & (best[j[cand]] == prio[cand])
            chosen = cand[sel]
            taken.append(chosen)
            used[i[chosen]] = True
            used[j[chosen]] = True
            cand = cand[~sel]
            cand = cand[~(used[i[cand]] | used[j[cand]])]
        group = np.sort(np.concatenate(taken))
        groups.append(group)
        keep = np.ones(e, dtype=bool)
        keep[group] = False
        remaining = remaining[keep[remaining]]
    color_of = np.empty(e, dtype=np.int64)
    for c, g in enumerate(groups):
        color_of[g] = c
    cloth._cache["colors"] = groups
    cloth._cache["color_of"] = color_of
    return groups


def limit_strain(cloth: Cloth, x, tau_c=0.1, *, max_iter=200, tol=1e-9, omega=1.5,
                 margin=0.01, out=None):
    """Provot's deformation limiting: no spring longer than (1 + τc) l⁰.

    Each over-stretched spring is shortened back to (1 + τc) l⁰ (a little less, see
    ``omega`` and ``margin``) by moving its two end points towards each other (shares in proportion to inverse mass; a pinned end does
    not move). Springs are processed in groups that share no particle (so each group is
    one vectorised update), group after group (Gauss–Seidel), and the sweep is repeated
    until no spring exceeds the limit or ``max_iter`` sweeps have been made.

    Parameters
    ----------
    cloth : Cloth
    x : array_like, shape (N, 3)
        Positions after the integration step.
    tau_c : float, optional
        Critical deformation rate τc (default 0.1, Provot's 10 %).
    max_iter : int, optional
        Maximum number of sweeps.
    tol : float, optional
        Accepted relative excess over the limit.
    omega : float, optional
        Over-relaxation in [1, 2): an over-stretched spring is shortened by ``omega``
        times its excess, …
    margin : float, optional
        … plus ``margin`` times its limit, so it ends slightly inside the limit (allowed:
        the constraint is one-sided). Both make the sweeps converge many times faster on
        the long chains of springs that hang from a pin; ``omega=1, margin=0`` is the
        plain projection onto exactly (1 + τc) l⁰. A spring is never shortened below 95 %
        of its limit.
    out : ndarray, optional
        Write the result here (may be ``x`` itself).

    Returns
    -------
    x : ndarray, shape (N, 3)
        Corrected positions.
    sweeps : int
        Sweeps made (0 if nothing was over-stretched).
    converged : bool
        Whether every spring is now within the limit.

    References
    ----------
    X. Provot, "Deformation constraints in a mass-spring model to describe rigid cloth
    behavior", Graphics Interface 1995, 147–154.

    Examples
    --------
    >>> from anim_course.cloth import make_cloth
    >>> c = make_cloth([[0, 0, 0], [1, 0, 0]], [[0, 1]], pinned=[0])
    >>> xs, sweeps, ok = limit_strain(c, [[0, 0, 0], [2.0, 0, 0]], omega=1.0, margin=0.0)
    >>> xs[1].tolist(), ok
    ([1.1, 0.0, 0.0], True)
    """
    tau_c = check_scalar(tau_c, "tau_c", low=0.0)
    max_iter = check_int(max_iter, "max_iter", low=1)
    omega = check_scalar(omega, "omega", low=1.0, high=2.0, high_inclusive=False)
    x = _check_state(cloth, x)
    if out is None:
        out = x.copy()
    elif out is not x:
        out[...] = x
    x = out
    groups = _colors(cloth)
    color_of = cloth._cache["color_of"]
    i_all, j_all = cloth.springs[:, 0], cloth.springs[:, 1]
    w = 1.0 / cloth.mass                                  # inverse masses; pinned: 0
    w = w.copy()
    w[cloth.pinned] = 0.0
    lmax_all = (1.0 + tau_c) * cloth.rest_lengths
    sweeps = 0
    for sweeps in range(1, max_iter + 1):                 # loop over sweeps
        length = _lengths(cloth, x)
        viol = np.flatnonzero(length > lmax_all * (1.0 + tol))
        viol = viol[(w[i_all[viol]] + w[j_all[viol]]) > 0]   # both ends pinned: nothing to do
        if viol.size == 0:
            return x, sweeps - 1, True
        viol = viol[np.argsort(color_of[viol], kind="stable")]
        cols = color_of[viol]
        bounds = np.flatnonzero(np.diff(cols)) + 1
        for s in np.split(viol, bounds):                  # loop over groups (Gauss–Seidel)
            i, j = i_all[s], j_all[s]
            d = x[j] - x[i]
            ln = np.sqrt(np.einsum("ea,ea->e", d, d))
            excess = ln - lmax_all[s]
            over = excess > 0
            if not np.any(over):
                continue
            i, j, d, ln, excess = i[over], j[over], d[over], ln[over], excess[over]
            wi, wj = w[i], w[j]
            # shorten to the limit, and a little past it (never below 95 % of the limit)
            lim = lmax_all[s][over]
            shorten = np.minimum(omega * excess + margin * lim, excess + 0.05 * lim)
            corr = (shorten / (ln * (wi + wj)))[:, None] * d
            x[i] += wi[:, None] * corr                    # move i towards j
            x[j] -= wj[:, None] * corr                    # and j towards i
    length = _lengths(cloth, x)
    ok = bool(np.all((length <= lmax_all * (1.0 + tol)) |
                     ((w[i_all] + w[j_all]) == 0)))
    return x, sweeps, ok


def _blowup_reason(cloth, x, v, blowup_strain, blowup_speed):
    """(reason or "", spring lengths or None, squared speeds or None)."""
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v))):
        return "non-finite positions or velocities", None, None
    length = _lengths(cloth, x)
    smax = float(np.max(length / cloth.rest_lengths)) if cloth.n_springs else 1.0
    v2 = v[:, 0] ** 2 + v[:, 1] ** 2 + v[:, 2] ** 2
    if smax > blowup_strain:
        return (f"a spring is stretched to {smax:.3g} rest lengths (> {blowup_strain:g})",
                length, v2)
    vmax = float(np.sqrt(np.max(v2)))
    if vmax > blowup_speed:
        return f"a particle moves at {vmax:.3g} m/s (> {blowup_speed:g} m/s)", length, v2
    return "", length, v2


def detect_blowup(cloth: Cloth, x, v, *, blowup_strain=BLOWUP_STRAIN,
                  blowup_speed=BLOWUP_SPEED):
    """Why a state is unphysical (a blown-up step), or ``""`` if it is fine.

    A state has blown up when it holds NaN/inf, a spring is longer than
    ``blowup_strain`` rest lengths, or a particle is faster than ``blowup_speed`` m/s.

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(3, 3)
    >>> detect_blowup(c, c.x0, np.zeros_like(c.x0))
    ''
    >>> detect_blowup(c, 100 * c.x0, np.zeros_like(c.x0))
    'a spring is stretched to 100 rest lengths (> 50)'
    """
    x = _check_state(cloth, x)
    v = _check_state(cloth, v, "v") if np.all(np.isfinite(v)) else np.asarray(v, float)
    with np.errstate(all="ignore"):
        return _blowup_reason(cloth, x, v, blowup_strain, blowup_speed)[0]


def _finish(cloth, x_old, v_old, x, v, info, blowup_strain, blowup_speed):
    """Blow-up check and diagnostics shared by both integrators (one geometry pass)."""
    with np.errstate(all="ignore"):
        why, length, v2 = _blowup_reason(cloth, x, v, blowup_strain, blowup_speed)
    if why:
        info.stable = False
        info.status = "unstable"
        info.message = "step blew up: " + why + "; the state before the step is returned"
        x, v = x_old.copy(), v_old.copy()
        length = _lengths(cloth, x)
        v2 = np.einsum("na,na->n", v, v)
    info.max_strain = float(np.max(length / cloth.rest_lengths)) if cloth.n_springs else 1.0
    # E = ½ Σ m |v|² + ½ Σ k (l − l⁰)² − Σ m g·x
    info.energy = (0.5 * float(cloth.mass @ v2)
                   + 0.5 * float(cloth.k @ ((length - cloth.rest_lengths) ** 2))
                   - float(cloth.mass @ (x @ cloth.gravity)))
    return x, v, info


def step_explicit(cloth: Cloth, x, v, h, strain_limit=None, *, colliders=(),
                  limit_iter=200, blowup_strain=BLOWUP_STRAIN,
                  blowup_speed=BLOWUP_SPEED):
    """One explicit Euler step of the cloth in the notes' order, with optional limiting.

    a = M⁻¹ f(x, v);  v ← v + h a;  x ← x + h v;  then (optionally) Provot's deformation
    limiting, v ← (x_limited − x^t) / h, and collisions.

    Parameters
    ----------
    cloth : Cloth
    x, v : array_like, shape (N, 3)
        State at time t.
    h : float
        Time step (> 0), s.
    strain_limit : float, optional
        τc for Provot's deformation limiting (e.g. 0.1 for 10 %); None: off.
    colliders : sequence of Plane or Sphere, optional
        Obstacles (projection response).
    limit_iter : int, optional
        Maximum sweeps of the limiter.
    blowup_strain, blowup_speed : float, optional
        Bounds beyond which the step is reported unstable.

    Returns
    -------
    x, v : ndarray, shape (N, 3)
        State at time t + h (the state at t if the step blew up).
    info : StepInfo
        ``stable``, ``status``, ``max_strain``, ``energy``, ``limit_iterations``, ….

    Raises
    ------
    ValueError
        If h <= 0 or the arrays have the wrong shape.

    References
    ----------
    X. Provot, "Deformation constraints in a mass-spring model to describe rigid cloth
    behavior", Graphics Interface 1995, 147–154.

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(3, 3, pinned="top corners")
    >>> x, v, info = step_explicit(c, c.x0, np.zeros_like(c.x0), 1e-3)
    >>> info.stable, bool(np.allclose(x[c.pinned], c.x0[c.pinned]))
    (True, True)
    """
    h = check_positive(h, "h")
    x = _check_state(cloth, x)
    v = _check_state(cloth, v, "v")
    pinned = cloth.pinned
    # lecture 14, explicit Euler: a^{t+h} = M⁻¹ f^t
    a = total_force(cloth, x, v)
    a /= cloth.mass[:, None]
    a[pinned] = 0.0
    # v^{t+h} = v^t + h a^{t+h}
    a *= h
    v_new = a
    v_new += v
    v_new[pinned] = 0.0
    # x^{t+h} = x^t + h v^{t+h}
    x_new = x + h * v_new
    info = StepInfo()
    if strain_limit is not None:
        with np.errstate(all="ignore"):
            if np.all(np.isfinite(x_new)):
                x_lim, info.limit_iterations, ok = limit_strain(
                    cloth, x_new, strain_limit, max_iter=limit_iter, out=x_new)
                v_new = (x_lim - x) / h          # velocities consistent with the correction
                if not ok:
                    info.message = (f"deformation limiting did not converge in {limit_iter} "
                                    "sweeps")
    if colliders:
        info.contacts = collide(x_new, v_new, colliders, free=cloth.free)
    return _finish(cloth, x, v, x_new, v_new, info, blowup_strain, blowup_speed)
