"""Running a cloth over many steps, and the stability map (h against k) built from runs."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._checks import as_array, check_choice, check_int, check_positive
from .explicit import step_explicit
from .forces import _check_state, energy, strain
from .implicit import step_implicit
from .model import Cloth

__all__ = ["Simulation", "simulate", "stability_map"]


@dataclass
class Simulation:
    """The result of :func:`simulate`.

    Attributes
    ----------
    method : str
        ``"explicit"`` or ``"implicit"``.
    h : float
        Time step.
    frames : ndarray, shape (F, N, 3)
        Recorded positions; frame 0 is the initial state.
    times : ndarray, shape (F,)
        Time of each frame.
    max_strain, energy, cg_iterations, residual : ndarray, shape (S + 1,)
        Per step (entry 0: the initial state); S = steps actually made.
    stable : bool
        False if a step blew up.
    unstable_step : int or None
        The step (1-based) that blew up; the run stops there.
    message : str
        Why it stopped, or "".
    x, v : ndarray, shape (N, 3)
        The last good state.
    """

    method: str
    h: float
    frames: np.ndarray
    times: np.ndarray
    max_strain: np.ndarray
    energy: np.ndarray
    cg_iterations: np.ndarray
    residual: np.ndarray
    stable: bool
    unstable_step: int | None
    message: str
    x: np.ndarray
    v: np.ndarray
    infos: list = field(default_factory=list, repr=False)

    @property
    def steps(self) -> int:
        """Number of steps made."""
        return len(self.max_strain) - 1

    def summary(self) -> str:
        """One line: the method, steps, max strain, CG iterations, and stability."""
        s = (f"{self.method}: {self.steps} steps of h = {self.h:.3g} s, max strain "
             f"{np.max(self.max_strain):.3f}")
        if self.method == "implicit" and self.steps:
            s += f", CG iterations {np.mean(self.cg_iterations[1:]):.1f} per step"
        if not self.stable:
            s += f", unstable at step {self.unstable_step}"
        return s


def simulate(cloth: Cloth, method="implicit", h=1 / 30, steps=100, *, x0=None, v0=None,
             record_every=1, strain_limit=None, colliders=(), stop_on_blowup=True,
             **step_options):
    """Run ``steps`` steps of one integrator and record frames and diagnostics.

    Parameters
    ----------
    cloth : Cloth
    method : {"explicit", "implicit"}
        :func:`~anim_course.cloth.explicit.step_explicit` or
        :func:`~anim_course.cloth.implicit.step_implicit`.
    h : float
        Time step (> 0).
    steps : int
        Number of steps (>= 0).
    x0, v0 : array_like (N, 3), optional
        Initial state (default: the cloth's rest positions, at rest).
    record_every : int, optional
        Keep every k-th frame.
    strain_limit : float, optional
        τc of Provot's deformation limiting (None: off).
    colliders : sequence of Plane or Sphere, optional
    stop_on_blowup : bool, optional
        Stop at the first unstable step (default).
    **step_options
        Passed to the step function (``tol``, ``maxiter``, ``preconditioner``, …).

    Returns
    -------
    Simulation

    Raises
    ------
    ValueError
        If h <= 0, steps < 0, or the method is unknown.

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(6, 6, pinned="top corners", k_struct=1e4)
    >>> imp = simulate(c, "implicit", h=1 / 30, steps=20)
    >>> exp = simulate(c, "explicit", h=1 / 30, steps=20)
    >>> imp.stable, exp.stable, exp.unstable_step is not None
    (True, False, True)
    """
    check_choice(method, "method", ["explicit", "implicit"])
    h = check_positive(h, "h")
    steps = check_int(steps, "steps", low=0)
    record_every = check_int(record_every, "record_every", low=1)
    x = cloth.x0.copy() if x0 is None else _check_state(cloth, x0, "x0").copy()
    v = np.zeros_like(x) if v0 is None else _check_state(cloth, v0, "v0").copy()
    step = step_explicit if method == "explicit" else step_implicit
    frames = [x.copy()]
    times = [0.0]
    e0 = energy(cloth, x, v)["total"]
    max_strain = [float(strain(cloth, x).max()) if cloth.n_springs else 1.0]
    energies = [e0]
    cg = [0]
    res = [0.0]
    infos = []
    stable, bad_step, message = True, None, ""
    for s in range(1, steps + 1):                          # loop over time steps
        x_new, v_new, info = step(cloth, x, v, h, strain_limit=strain_limit,
                                  colliders=colliders, **step_options)
        infos.append(info)
        if not info.stable:
            stable, bad_step = False, s
            message = f"unstable at step {s} (t = {s * h:.3g} s): {info.message}"
            if stop_on_blowup:
                break
        x, v = x_new, v_new
        max_strain.append(info.max_strain)
        energies.append(info.energy)
        cg.append(info.cg_iterations)
        res.append(info.residual)
        if s % record_every == 0:
            frames.append(x.copy())
            times.append(s * h)
    return Simulation(method=method, h=h, frames=np.array(frames), times=np.array(times),
                      max_strain=np.array(max_strain), energy=np.array(energies),
                      cg_iterations=np.array(cg), residual=np.array(res), stable=stable,
                      unstable_step=bad_step, message=message, x=x, v=v, infos=infos)


def stability_map(cloth: Cloth, hs, ks, method="explicit", steps=60, *, strain_limit=None,
                  **step_options):
    """Run the cloth for every (k, h) pair and record whether the run stayed stable.

    The stiffness of every spring (structural, shear, bend) is set to each k in turn.

    Parameters
    ----------
    cloth : Cloth
    hs : array_like
        Time steps (> 0).
    ks : array_like
        Stiffnesses (>= 0).
    method : {"explicit", "implicit"}
    steps : int
        Steps per run.
    strain_limit : float, optional
        τc of Provot's limiter (None: off).

    Returns
    -------
    dict
        ``"stable"``: bool array (len(ks), len(hs)); ``"unstable_step"``: int array
        (−1 where stable); ``"max_strain"``: float array; ``"hs"``, ``"ks"``.

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(5, 5, pinned="top corners")
    >>> m = stability_map(c, [1e-3, 1 / 30], [1e4], "explicit", steps=15)
    >>> m["stable"].tolist()
    [[True, False]]
    """
    hs = as_array(hs, "hs", ndim=1, min_size=1)
    ks = as_array(ks, "ks", ndim=1, min_size=1)
    if np.any(hs <= 0):
        raise ValueError(f"`hs` must all be > 0, got a minimum of {hs.min():g}")
    if np.any(ks < 0):
        raise ValueError(f"`ks` must all be >= 0, got a minimum of {ks.min():g}")
    stable = np.zeros((ks.size, hs.size), dtype=bool)
    bad = np.full((ks.size, hs.size), -1, dtype=int)
    smax = np.zeros((ks.size, hs.size))
    for a, k in enumerate(ks):                             # loop over runs
        ck = cloth.with_stiffness(k, k, k)
        for b, h in enumerate(hs):
            run = simulate(ck, method, float(h), steps, strain_limit=strain_limit,
                           **step_options)
            stable[a, b] = run.stable
            bad[a, b] = -1 if run.stable else run.unstable_step
            smax[a, b] = float(np.max(run.max_strain))
    return {"stable": stable, "unstable_step": bad, "max_strain": smax, "hs": hs, "ks": ks}
