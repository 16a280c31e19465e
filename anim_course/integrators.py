"""Time integrators (时间积分方法) for second-order motion ``x'' = a(x, v)``.

Four methods, each as a single-step function and through :func:`simulate`:

``"explicit_euler"`` – forward Euler (显式欧拉, textbook form)
    Both updates use the values at time t:
    ``x(t+h) = x(t) + h v(t)``, ``v(t+h) = v(t) + h a(t)``. First order; for an
    oscillator its energy grows by the factor ``1 + h²ω²`` every step.

``"symplectic_euler"`` – semi-implicit / symplectic Euler (半隐式欧拉)
    The order the course notes give for the cloth model and call explicit Euler
    (显式欧拉法, lecture "Provot" section):

    .. math::

        a^{t+h} = M^{-1} f^t,\\quad v^{t+h} = v^t + h\\,a^{t+h},\\quad
        x^{t+h} = x^t + h\\,v^{t+h}

    The acceleration comes from the forces at t, the velocity is updated first and
    the position uses the *new* velocity. This small change of order makes the map
    symplectic (it preserves phase-space area), so energy stays bounded. Still first
    order.

``"velocity_verlet"`` – velocity Verlet (Velocity Verlet 积分方法)
    The notes' three stages:

    1. ``v(t + h/2) = v(t) + a(t) h/2``                      (half-step velocity)
    2. ``x(t + h) = x(t) + v(t + h/2) h``                    (= x + v h + a h²/2)
    3. ``a(t + h)`` from the forces at ``x(t + h)``, then
       ``v(t + h) = v(t + h/2) + a(t + h) h/2``              (= v + (a(t) + a(t+h)) h/2)

    One force evaluation per step: ``a(t + h)`` of stage 3 is ``a(t)`` of the next
    step. Second order and symplectic.

``"rk4"`` – classical fourth-order Runge–Kutta on the first-order system
    ``y = (x, v)``, ``y' = (v, a(x, v))``. Fourth order, four force evaluations per
    step, not symplectic (a slow energy drift).

Every single-step function has the signature ``step(x, v, accel, h, a=None)`` and
returns ``(x_new, v_new, a_new)``: ``a`` is the acceleration at ``(x, v)`` if the caller
already has it, and ``a_new`` is the acceleration at the new state when the method
computed it anyway (velocity Verlet), else ``None``. Pass ``a_new`` back in as ``a`` for
the next step and velocity Verlet costs one force evaluation per step.

``accel(x, v)`` must return an array of the shape of ``x``. For forces that depend on
the velocity (drag), velocity Verlet evaluates stage 3 at ``(x(t+h), v(t+h/2))``, the
usual choice; for position-only forces (springs, gravity) the method is exactly the
notes' one.

References
----------
.. [1] W. C. Swope, H. C. Andersen, P. H. Berens, K. R. Wilson, "A computer simulation
   method for the calculation of equilibrium constants for the formation of physical
   clusters of molecules", J. Chem. Phys. 76 (1982) 637–649 (velocity Verlet).
.. [2] E. Hairer, C. Lubich, G. Wanner, "Geometric numerical integration illustrated by
   the Störmer–Verlet method", Acta Numerica 12 (2003) 399–450.

Examples
--------
>>> import numpy as np
>>> traj = simulate("velocity_verlet", [1.0], [0.0], harmonic_accel(1.0), h=0.1, steps=10)
>>> traj.x.shape, traj.status
((11, 1), 'ok')
>>> round(float(traj.x[-1, 0]), 4), round(float(np.cos(1.0)), 4)
(0.54, 0.5403)
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from anim_course._checks import (
    as_array,
    check_callable,
    check_choice,
    check_int,
    check_positive,
    describe,
)

__all__ = [
    "METHODS",
    "ORDERS",
    "FORCE_EVALUATIONS",
    "Trajectory",
    "explicit_euler_step",
    "symplectic_euler_step",
    "velocity_verlet_step",
    "rk4_step",
    "step",
    "simulate",
    "harmonic_accel",
    "harmonic_exact",
    "harmonic_energy",
    "kepler_accel",
    "kepler_energy",
    "kepler_initial_state",
    "convergence_study",
]

Accel = Callable[[np.ndarray, np.ndarray], np.ndarray]

#: The method names accepted by :func:`simulate` and :func:`step`.
METHODS = ("explicit_euler", "symplectic_euler", "velocity_verlet", "rk4")
#: Theoretical global order of accuracy of each method.
ORDERS = {"explicit_euler": 1, "symplectic_euler": 1, "velocity_verlet": 2, "rk4": 4}
#: Force (acceleration) evaluations per step once the first step is done.
FORCE_EVALUATIONS = {"explicit_euler": 1, "symplectic_euler": 1, "velocity_verlet": 1, "rk4": 4}


def _eval(accel: Accel, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    a = np.asarray(accel(x, v), dtype=float)
    if a.shape != x.shape:
        raise ValueError(
            f"`accel(x, v)` must return an array of the shape of x {x.shape}, got {describe(a)}"
        )
    return a


def _state(x, v, h, accel):
    x = as_array(x, "x", ndim=None)
    v = as_array(v, "v", ndim=None)
    if x.shape != v.shape:
        raise ValueError(
            f"`x` and `v` must have the same shape, got x {x.shape} and v {v.shape}"
        )
    h = check_positive(h, "h")
    check_callable(accel, "accel")
    return x, v, h


def explicit_euler_step(x, v, accel: Accel, h: float, a=None, *, check: bool = True):
    """One step of forward (textbook explicit) Euler.

    ``x(t+h) = x(t) + h v(t)``, ``v(t+h) = v(t) + h a(t)``: both from the values at t.

    Parameters
    ----------
    x, v : array_like
        Positions and velocities at time t (same shape).
    accel : callable
        ``accel(x, v)`` → accelerations (shape of ``x``), i.e. ``M⁻¹ f``.
    h : float
        Time step, > 0.
    a : array_like, optional
        ``a(t)`` if already known (saves one evaluation).
    check : bool, optional
        Validate the arguments (default). Callers that pass arrays they have already
        checked (the particle system's inner loop) may skip it.

    Returns
    -------
    x_new, v_new : numpy.ndarray
        The state at ``t + h``.
    a_new : None
        This method does not evaluate the acceleration at the new state.

    Raises
    ------
    ValueError
        If ``h`` is not positive, ``x``/``v`` differ in shape or ``accel`` is not callable.

    References
    ----------
    .. [1] E. Hairer, C. Lubich, G. Wanner, Acta Numerica 12 (2003) 399–450.

    Examples
    --------
    >>> x, v, _ = explicit_euler_step([1.0], [0.0], harmonic_accel(1.0), 0.1)
    >>> float(x[0]), float(v[0])
    (1.0, -0.1)
    """
    x, v, h = _state(x, v, h, accel) if check else (x, v, h)
    a_t = _eval(accel, x, v) if a is None else as_array(a, "a", shape=x.shape)
    return x + h * v, v + h * a_t, None


def symplectic_euler_step(x, v, accel: Accel, h: float, a=None, *, check: bool = True):
    """One step of semi-implicit (symplectic) Euler, the notes' "explicit Euler" (显式欧拉法).

    In the notes' order: ``a^{t+h} = M⁻¹ f^t`` (forces at t), ``v^{t+h} = v^t + h a^{t+h}``,
    then ``x^{t+h} = x^t + h v^{t+h}`` with the new velocity.

    Parameters
    ----------
    x, v : array_like
        Positions and velocities at time t (same shape).
    accel : callable
        ``accel(x, v)`` → accelerations (shape of ``x``).
    h : float
        Time step, > 0.
    a : array_like, optional
        The acceleration from the forces at t, if already known.

    Returns
    -------
    x_new, v_new : numpy.ndarray
        The state at ``t + h``.
    a_new : None
        No evaluation at the new state.

    Raises
    ------
    ValueError
        On a bad ``h``, mismatched shapes or a non-callable ``accel``.

    References
    ----------
    .. [1] E. Hairer, C. Lubich, G. Wanner, Acta Numerica 12 (2003) 399–450.

    Examples
    --------
    >>> x, v, _ = symplectic_euler_step([1.0], [0.0], harmonic_accel(1.0), 0.1)
    >>> round(float(x[0]), 6), float(v[0])
    (0.99, -0.1)
    """
    x, v, h = _state(x, v, h, accel) if check else (x, v, h)
    # notes, explicit Euler (cloth): a^{t+h} = M^{-1} f^t
    a_next = _eval(accel, x, v) if a is None else as_array(a, "a", shape=x.shape)
    v_next = v + h * a_next  # v^{t+h} = v^t + h a^{t+h}
    x_next = x + h * v_next  # x^{t+h} = x^t + h v^{t+h}
    return x_next, v_next, None


def velocity_verlet_step(x, v, accel: Accel, h: float, a=None, *, check: bool = True):
    """One step of velocity Verlet in the notes' three stages.

    1. ``v(t + h/2) = v(t) + a(t) h/2``
    2. ``x(t + h) = x(t) + v(t + h/2) h``
    3. ``a(t + h)`` from the forces at ``x(t + h)``;
       ``v(t + h) = v(t + h/2) + a(t + h) h/2``, which equals
       ``v(t) + (a(t) + a(t + h)) h/2``.

    Parameters
    ----------
    x, v : array_like
        Positions and velocities at time t (same shape).
    accel : callable
        ``accel(x, v)`` → accelerations (shape of ``x``). Stage 3 calls it with
        ``(x(t+h), v(t+h/2))``.
    h : float
        Time step, > 0.
    a : array_like, optional
        ``a(t)``: the ``a_new`` of the previous step. Only the very first step needs
        an extra evaluation.

    Returns
    -------
    x_new, v_new : numpy.ndarray
        The state at ``t + h``.
    a_new : numpy.ndarray
        ``a(t + h)``, to pass as ``a`` to the next step.

    Raises
    ------
    ValueError
        On a bad ``h``, mismatched shapes or a non-callable ``accel``.

    References
    ----------
    .. [1] W. C. Swope et al., J. Chem. Phys. 76 (1982) 637–649.

    Examples
    --------
    >>> x, v, a = velocity_verlet_step([1.0], [0.0], harmonic_accel(1.0), 0.1)
    >>> float(x[0]), round(float(v[0]), 6), float(a[0])
    (0.995, -0.09975, -0.995)
    """
    x, v, h = _state(x, v, h, accel) if check else (x, v, h)
    a_t = _eval(accel, x, v) if a is None else as_array(a, "a", shape=x.shape)
    v_half = v + a_t * (0.5 * h)  # stage 1: v(t + h/2) = v(t) + a(t) h/2
    x_next = x + v_half * h  # stage 2: x(t + h) = x(t) + v(t + h/2) h
    a_next = _eval(accel, x_next, v_half)  # stage 3: a(t + h) from the forces at x(t + h)
    v_next = v_half + a_next * (0.5 * h)  # v(t + h) = v(t) + [a(t) + a(t + h)] h/2
    return x_next, v_next, a_next


def rk4_step(x, v, accel: Accel, h: float, a=None, *, check: bool = True):
    """One step of classical fourth-order Runge–Kutta on ``y = (x, v)``.

    ``k1 = (v, a(x, v))``, ``k2``, ``k3`` at the midpoint, ``k4`` at the end;
    ``y(t+h) = y + h (k1 + 2 k2 + 2 k3 + k4) / 6``.

    Parameters
    ----------
    x, v : array_like
        Positions and velocities at time t (same shape).
    accel : callable
        ``accel(x, v)`` → accelerations (shape of ``x``).
    h : float
        Time step, > 0.
    a : array_like, optional
        ``a(t)`` if already known (used as the first stage).

    Returns
    -------
    x_new, v_new : numpy.ndarray
        The state at ``t + h``.
    a_new : None
        The acceleration at the new state is not computed.

    Raises
    ------
    ValueError
        On a bad ``h``, mismatched shapes or a non-callable ``accel``.

    References
    ----------
    .. [1] E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
       Equations I*, Springer, 1993, section II.1.

    Examples
    --------
    >>> x, v, _ = rk4_step([1.0], [0.0], harmonic_accel(1.0), 0.1)
    >>> round(float(x[0]), 8), round(float(np.cos(0.1)), 8)
    (0.99500417, 0.99500417)
    """
    x, v, h = _state(x, v, h, accel) if check else (x, v, h)
    k1x, k1v = v, (_eval(accel, x, v) if a is None else as_array(a, "a", shape=x.shape))
    k2x = v + 0.5 * h * k1v
    k2v = _eval(accel, x + 0.5 * h * k1x, k2x)
    k3x = v + 0.5 * h * k2v
    k3v = _eval(accel, x + 0.5 * h * k2x, k3x)
    k4x = v + h * k3v
    k4v = _eval(accel, x + h * k3x, k4x)
    x_next = x + (h / 6.0) * (k1x + 2 * k2x + 2 * k3x + k4x)
    v_next = v + (h / 6.0) * (k1v + 2 * k2v + 2 * k3v + k4v)
    return x_next, v_next, None


_STEPPERS = {
    "explicit_euler": explicit_euler_step,
    "symplectic_euler": symplectic_euler_step,
    "velocity_verlet": velocity_verlet_step,
    "rk4": rk4_step,
}


def step(method: str, x, v, accel: Accel, h: float, a=None, *, check: bool = True):
    """One step of the named ``method`` (see :data:`METHODS`); returns ``(x, v, a_new)``.

    ``check=False`` skips the argument checks (see :func:`explicit_euler_step`).

    Examples
    --------
    >>> x, v, a = step("symplectic_euler", [1.0], [0.0], harmonic_accel(1.0), 0.1)
    >>> round(float(x[0]), 6)
    0.99
    """
    check_choice(method, "method", METHODS)
    return _STEPPERS[method](x, v, accel, h, a, check=check)


@dataclass
class Trajectory:
    """The result of :func:`simulate`.

    Attributes
    ----------
    t : ndarray, shape (steps + 1,)
        Times ``0, h, 2h, …``.
    x, v : ndarray, shape (steps + 1, *x0.shape)
        Positions and velocities; row 0 is the initial state.
    method : str
    h : float
    force_evaluations : int
        How many times ``accel`` was called.
    status : str
        ``"ok"``, or ``"diverged at step k"`` when the state stopped being finite (the
        rows after ``k`` are then NaN and a ``RuntimeWarning`` was issued).

    Unpacks as ``x, v = simulate(...)``.
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    method: str
    h: float
    force_evaluations: int = 0
    status: str = "ok"
    extra: dict = field(default_factory=dict)

    def __iter__(self):
        yield self.x
        yield self.v

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def simulate(method: str, x0, v0, accel: Accel, h: float, steps: int) -> Trajectory:
    """Integrate ``x'' = accel(x, v)`` from ``(x0, v0)`` for ``steps`` steps of size ``h``.

    Parameters
    ----------
    method : {"explicit_euler", "symplectic_euler", "velocity_verlet", "rk4"}
        The integrator (see the module docstring).
    x0, v0 : array_like
        Initial positions and velocities, same shape (a scalar, ``(d,)`` or ``(n, d)``).
    accel : callable
        ``accel(x, v)`` → accelerations of the shape of ``x`` (``M⁻¹ f``).
    h : float
        Time step, > 0.
    steps : int
        Number of steps, >= 1.

    Returns
    -------
    Trajectory
        ``x`` and ``v`` of shape ``(steps + 1, *x0.shape)`` (``x, v = simulate(...)``
        works), the times, the number of force evaluations and a status.

    Raises
    ------
    ValueError
        If ``method`` is unknown, ``h`` is not a positive number, ``steps`` < 1,
        ``x0``/``v0`` differ in shape or are not finite, ``accel`` is not callable or
        returns the wrong shape.
    TypeError
        If ``h`` or ``steps`` are of the wrong type.

    Warns
    -----
    RuntimeWarning
        When the integration blows up (the state becomes infinite or NaN); the
        trajectory's ``status`` then says at which step.

    References
    ----------
    .. [1] E. Hairer, C. Lubich, G. Wanner, "Geometric numerical integration illustrated
       by the Störmer–Verlet method", Acta Numerica 12 (2003) 399–450.

    Examples
    --------
    >>> x, v = simulate("explicit_euler", [1.0], [0.0], harmonic_accel(1.0), 0.1, 3)
    >>> x[:, 0].round(4).tolist()
    [1.0, 1.0, 0.99, 0.97]
    """
    check_choice(method, "method", METHODS)
    h = check_positive(h, "h")
    steps = check_int(steps, "steps", low=1)
    check_callable(accel, "accel")
    x = as_array(x0, "x0", ndim=None)
    v = as_array(v0, "v0", ndim=None)
    if x.shape != v.shape:
        raise ValueError(f"`x0` and `v0` must have the same shape, got {x.shape} and {v.shape}")
    stepper = _STEPPERS[method]
    X = np.full((steps + 1, *x.shape), np.nan)
    V = np.full((steps + 1, *x.shape), np.nan)
    X[0], V[0] = x, v
    calls = [0]

    def counted(xx, vv):
        calls[0] += 1
        return accel(xx, vv)

    a = None
    status = "ok"
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(steps):
            # arguments were checked above, and finiteness is checked after every step
            x, v, a = stepper(x, v, counted, h, a, check=False)
            if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v))):
                status = f"diverged at step {k + 1}"
                warnings.warn(
                    f"{method} with h={h:g} blew up at step {k + 1} (t={(k + 1) * h:g}): "
                    "the state is no longer finite; use a smaller h or a stabler method",
                    RuntimeWarning,
                    stacklevel=2,
                )
                break
            X[k + 1], V[k + 1] = x, v
    t = h * np.arange(steps + 1)
    return Trajectory(t, X, V, method, h, calls[0], status)


# ---------------------------------------------------------------------------------------
# Test problems: the harmonic oscillator and the Kepler orbit
# ---------------------------------------------------------------------------------------


def harmonic_accel(omega: float = 1.0) -> Accel:
    """The harmonic oscillator ``a = -ω² x`` (spring k = m ω²), as an ``accel(x, v)``.

    Examples
    --------
    >>> harmonic_accel(2.0)(np.array([1.0]), np.array([0.0]))
    array([-4.])
    """
    omega = check_positive(omega, "omega")
    w2 = omega * omega

    def accel(x, v):
        return -w2 * x

    return accel


def harmonic_exact(x0, v0, omega: float, t):
    """Exact solution ``x(t) = x0 cos ωt + (v0/ω) sin ωt`` and its velocity.

    Returns
    -------
    x, v : ndarray, shape (len(t), *x0.shape)

    Examples
    --------
    >>> x, v = harmonic_exact([1.0], [0.0], 1.0, [0.0, np.pi])
    >>> x[:, 0].round(12).tolist()
    [1.0, -1.0]
    """
    omega = check_positive(omega, "omega")
    x0 = as_array(x0, "x0", ndim=None)
    v0 = as_array(v0, "v0", shape=x0.shape)
    t = as_array(t, "t", ndim=(0, 1)).reshape(-1, *([1] * x0.ndim))
    c, s = np.cos(omega * t), np.sin(omega * t)
    return x0 * c + (v0 / omega) * s, -x0 * omega * s + v0 * c


def harmonic_energy(x, v, omega: float = 1.0, m: float = 1.0):
    """Energy ``E = ½ m v² + ½ m ω² x²`` summed over the last axis (or a scalar state).

    Examples
    --------
    >>> float(harmonic_energy(np.array([1.0]), np.array([0.0])))
    0.5
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(v, dtype=float)
    e = 0.5 * m * (v * v + omega * omega * x * x)
    return e.sum(axis=-1) if e.ndim else e


def kepler_accel(mu: float = 1.0) -> Accel:
    """Gravity of a fixed centre, ``a = -μ x / |x|³`` (x of shape ``(..., d)``).

    Examples
    --------
    >>> kepler_accel(1.0)(np.array([2.0, 0.0]), np.zeros(2))
    array([-0.25, -0.  ])
    """
    mu = check_positive(mu, "mu")

    def accel(x, v):
        r = np.linalg.norm(x, axis=-1, keepdims=True)
        return -mu * x / r**3

    return accel


def kepler_energy(x, v, mu: float = 1.0):
    """Specific energy ``E = ½|v|² − μ/|x|`` of a Kepler orbit.

    Examples
    --------
    >>> float(kepler_energy(np.array([1.0, 0.0]), np.array([0.0, 1.0])))
    -0.5
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(v, dtype=float)
    return 0.5 * np.sum(v * v, axis=-1) - mu / np.linalg.norm(x, axis=-1)


def kepler_initial_state(r: float = 1.0, mu: float = 1.0, eccentricity: float = 0.0):
    """Initial state at the perihelion (近日点) of a Kepler orbit.

    Starts at ``(r, 0)`` with speed ``sqrt(μ (1 + e) / r)`` along +y: ``e = 0`` gives a
    circle of radius r, ``0 < e < 1`` an ellipse with perihelion r. The period is
    ``2π sqrt(a³/μ)`` with ``a = r / (1 - e)``.

    Returns
    -------
    x0, v0 : ndarray, shape (2,)
    period : float

    Examples
    --------
    >>> x0, v0, T = kepler_initial_state(1.0, 1.0, 0.0)
    >>> v0.tolist(), round(T, 6)
    ([0.0, 1.0], 6.283185)
    """
    r = check_positive(r, "r")
    mu = check_positive(mu, "mu")
    e = float(eccentricity)
    if not 0.0 <= e < 1.0:
        raise ValueError(f"`eccentricity` must be in [0, 1) for a closed orbit, got {e}")
    a = r / (1.0 - e)
    return np.array([r, 0.0]), np.array([0.0, np.sqrt(mu * (1.0 + e) / r)]), float(
        2 * np.pi * np.sqrt(a**3 / mu)
    )


def convergence_study(method: str, hs, *, omega: float = 1.0, T: float = 1.0,
                      x0: float = 1.0, v0: float = 0.0):
    """Global error at time ``T`` on the harmonic oscillator for each step ``h``.

    Parameters
    ----------
    method : str
        One of :data:`METHODS`.
    hs : array_like
        Step sizes; each must divide ``T`` into a whole number of steps (it is rounded).
    omega, T, x0, v0 : float, optional
        The oscillator and the final time.

    Returns
    -------
    errors : ndarray
        ``max(|x - x_exact|, |v - v_exact| / ω)`` at ``T`` for each h.
    order : float
        The slope of ``log(error)`` against ``log(h)`` (least squares): the measured
        order of accuracy.

    Examples
    --------
    >>> errs, p = convergence_study("velocity_verlet", [0.1, 0.05, 0.025])
    >>> round(p, 1)
    2.0
    """
    check_choice(method, "method", METHODS)
    hs = as_array(hs, "hs", ndim=1, min_size=2)
    if np.any(hs <= 0):
        raise ValueError(f"`hs` must be positive step sizes, got {hs.tolist()}")
    acc = harmonic_accel(omega)
    xe, ve = harmonic_exact([x0], [v0], omega, [T])
    errors = []
    for h in hs:
        n = max(1, int(round(T / h)))
        traj = simulate(method, [x0], [v0], acc, T / n, n)
        errors.append(max(abs(traj.x[-1, 0] - xe[0, 0]), abs(traj.v[-1, 0] - ve[0, 0]) / omega))
    errors = np.array(errors)
    hh = T / np.maximum(1, np.round(T / hs))
    order = float(np.polyfit(np.log(hh), np.log(errors), 1)[0])
    return errors, order
