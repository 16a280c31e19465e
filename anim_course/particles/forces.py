"""Force fields (力场) acting on particles.

A force is a small object called as ``force(x, v, m, t)`` with positions ``x`` and
velocities ``v`` of shape ``(n, d)``, masses ``m`` of shape ``(n,)`` and the time ``t``;
it returns the forces, shape ``(n, d)``. The particle system adds the forces of all its
fields into each particle's force accumulator (力累加器) ``f`` and divides by the mass:
``a = f / m`` (Newton's second law, the notes' ``a = M⁻¹ f``).

Everything is vectorised over the particles; particles never interact with each other
(assumption 1 of particle systems: no particle–particle collisions or forces).

Examples
--------
>>> import numpy as np
>>> x, v, m = np.zeros((2, 2)), np.array([[1.0, 0.0], [0.0, 2.0]]), np.ones(2)
>>> Gravity((0.0, -9.81))(x, v, m, 0.0)
array([[ 0.  , -9.81],
       [ 0.  , -9.81]])
>>> Drag(0.5)(x, v, m, 0.0)
array([[-0.5, -0. ],
       [-0. , -1. ]])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anim_course._checks import as_array, check_scalar, check_positive

__all__ = ["Force", "Gravity", "Drag", "Wind", "PointAttractor", "Vortex", "accumulate"]


class Force:
    """Base class: ``force(x, v, m, t)`` → forces of shape ``(n, d)``."""

    def __call__(self, x: np.ndarray, v: np.ndarray, m: np.ndarray, t: float) -> np.ndarray:
        raise NotImplementedError  # pragma: no cover - every field overrides it

    def add_to(self, f: np.ndarray, x, v, m, t, tmp=None) -> None:
        """Add this field's force into the accumulator ``f`` (in place).

        ``tmp`` is an optional scratch array of the shape of ``f``; fields whose force is
        cheap to form override this to avoid allocating large temporaries.
        """
        f += self(x, v, m, t)

    def _vec(self, value, name, d):
        arr = as_array(value, name, ndim=1)
        if arr.shape[0] != d:
            raise ValueError(
                f"`{name}` has {arr.shape[0]} components but the particles live in {d}D"
            )
        return arr


@dataclass
class Gravity(Force):
    """Uniform gravity ``f = m g`` (use an upward g for buoyant smoke or flames).

    Parameters
    ----------
    g : array_like, shape (d,)
        The acceleration, e.g. ``(0, -9.81)`` in 2D or ``(0, 0, -9.81)`` in 3D.
    """

    g: tuple = (0.0, -9.81)

    def __post_init__(self):
        self.g = as_array(self.g, "g", ndim=1)

    def __call__(self, x, v, m, t):
        return m[:, None] * self._vec(self.g, "g", x.shape[1])[None, :]

    def add_to(self, f, x, v, m, t, tmp=None):
        g = self._vec(self.g, "g", x.shape[1])
        for k in np.flatnonzero(g):  # a loop over the axes, not the particles
            f[:, k] += g[k] * m


@dataclass
class Drag(Force):
    """Linear air drag ``f = -k v`` (粘滞阻力), k >= 0."""

    k: float = 0.1

    def __post_init__(self):
        self.k = check_positive(self.k, "k", allow_zero=True)

    def __call__(self, x, v, m, t):
        return -self.k * v

    def add_to(self, f, x, v, m, t, tmp=None):
        if tmp is None:
            tmp = np.empty_like(f)
        np.multiply(v, -self.k, out=tmp)
        f += tmp


@dataclass
class Wind(Force):
    """Wind: drag towards the wind velocity, ``f = k (w(t) − v)``.

    Parameters
    ----------
    velocity : array_like, shape (d,)
        The wind velocity ``w``.
    k : float
        Coupling coefficient, >= 0.
    gust : float, optional
        Relative amplitude of a slow gust, ``w(t) = w (1 + gust sin(2π t / period))``.
    period : float, optional
        Gust period in seconds.
    """

    velocity: tuple = (1.0, 0.0)
    k: float = 0.5
    gust: float = 0.0
    period: float = 2.0

    def __post_init__(self):
        self.velocity = as_array(self.velocity, "velocity", ndim=1)
        self.k = check_positive(self.k, "k", allow_zero=True)
        self.gust = check_scalar(self.gust, "gust")
        self.period = check_positive(self.period, "period")

    def _w(self, d, t):
        w = self._vec(self.velocity, "velocity", d)
        return w * (1.0 + self.gust * np.sin(2 * np.pi * t / self.period))

    def __call__(self, x, v, m, t):
        return self.k * (self._w(x.shape[1], t)[None, :] - v)

    def add_to(self, f, x, v, m, t, tmp=None):
        if tmp is None:
            tmp = np.empty_like(f)
        np.subtract(self._w(x.shape[1], t)[None, :], v, out=tmp)
        tmp *= self.k
        f += tmp


@dataclass
class PointAttractor(Force):
    """Inverse-square point attractor (or repeller with a negative strength).

    ``f = s m (c − x) / (|c − x|² + ε²)^{3/2}``: the softening ``ε`` keeps the force
    finite at the centre.
    """

    center: tuple = (0.0, 0.0)
    strength: float = 1.0
    softening: float = 0.1

    def __post_init__(self):
        self.center = as_array(self.center, "center", ndim=1)
        self.strength = check_scalar(self.strength, "strength")
        self.softening = check_positive(self.softening, "softening")

    def __call__(self, x, v, m, t):
        r = self._vec(self.center, "center", x.shape[1])[None, :] - x
        d2 = np.einsum("ij,ij->i", r, r) + self.softening**2
        return (self.strength * m / (d2 * np.sqrt(d2)))[:, None] * r


@dataclass
class Vortex(Force):
    """A swirl around a centre (and, in 3D, an axis): ``f = s m (â × r) / (|r⊥|² + ε²)``.

    In 2D the axis is the out-of-plane one, so the force is ``s m (−r_y, r_x) / (|r|²+ε²)``
    (counter-clockwise for s > 0).
    """

    center: tuple = (0.0, 0.0)
    strength: float = 1.0
    axis: tuple = (0.0, 0.0, 1.0)
    softening: float = 0.2

    def __post_init__(self):
        self.center = as_array(self.center, "center", ndim=1)
        self.strength = check_scalar(self.strength, "strength")
        ax = as_array(self.axis, "axis", shape=(3,))
        n = np.linalg.norm(ax)
        if n == 0:
            raise ValueError("`axis` must be a non-zero vector, got (0, 0, 0)")
        self.axis = ax / n
        self.softening = check_positive(self.softening, "softening")

    def __call__(self, x, v, m, t):
        d = x.shape[1]
        r = x - self._vec(self.center, "center", d)[None, :]
        if d == 2:
            tang = np.stack([-r[:, 1], r[:, 0]], axis=1)
            r2 = np.einsum("ij,ij->i", r, r)
        else:
            tang = np.cross(self.axis[None, :], r)
            r2 = np.einsum("ij,ij->i", tang, tang)
        return (self.strength * m / (r2 + self.softening**2))[:, None] * tang


def accumulate(forces, x, v, m, t, out=None, tmp=None) -> np.ndarray:
    """Sum the forces of all fields into the force accumulator ``out`` (or a new array).

    ``out`` is cleared first; ``tmp`` is an optional scratch array of the same shape.
    A plain callable ``force(x, v, m, t)`` is accepted as a field too.

    Examples
    --------
    >>> import numpy as np
    >>> f = accumulate([Gravity((0, -10)), Drag(1.0)], np.zeros((1, 2)),
    ...                np.array([[2.0, 0.0]]), np.array([2.0]), 0.0)
    >>> f.tolist()
    [[-2.0, -20.0]]
    """
    if out is None:
        out = np.zeros_like(x)
    else:
        out.fill(0.0)
    for force in forces:
        if isinstance(force, Force):
            force.add_to(out, x, v, m, t, tmp)
        else:
            out += force(x, v, m, t)
    return out
