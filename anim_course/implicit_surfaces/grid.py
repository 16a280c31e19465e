"""A regular sampling grid (采样网格) of a box, shared by fields and polygonising.

Examples
--------
>>> g = make_grid([(-1, 1), (-1, 1), (0, 1)], 5)
>>> g.shape, g.spacing
((5, 5, 5), (0.5, 0.5, 0.25))
>>> g.points().shape
(125, 3)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import as_array, check_int, describe

__all__ = ["Grid", "make_grid"]


@dataclass(frozen=True)
class Grid:
    """Sample points ``origin + (i, j, k) * spacing`` for ``0 <= (i, j, k) < shape``.

    Attributes
    ----------
    origin : tuple of float
        The corner with the smallest coordinates (``xmin, ymin, zmin``).
    spacing : tuple of float
        Grid spacing along x, y, z (the "grid spacing" that bounds polygonising error).
    shape : tuple of int
        Number of samples along x, y, z.
    """

    origin: tuple
    spacing: tuple
    shape: tuple

    @property
    def size(self) -> int:
        """Number of sample points."""
        return int(np.prod(self.shape))

    @property
    def axes(self) -> tuple:
        """The sample coordinates along each axis (three 1D arrays)."""
        return tuple(o + h * np.arange(n) for o, h, n in zip(self.origin, self.spacing, self.shape))

    @property
    def bounds(self) -> tuple:
        """``((xmin, xmax), (ymin, ymax), (zmin, zmax))`` of the samples."""
        return tuple((o, o + h * (n - 1)) for o, h, n in zip(self.origin, self.spacing, self.shape))

    def points(self) -> np.ndarray:
        """All sample points as an ``(n, 3)`` array, x slowest, z fastest (C order)."""
        X, Y, Z = np.meshgrid(*self.axes, indexing="ij")
        return np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)

    def reshape(self, values) -> np.ndarray:
        """Field values at :meth:`points` reshaped to the grid's ``shape``."""
        return np.asarray(values).reshape(self.shape)


def make_grid(bounds, resolution) -> Grid:
    """A regular grid over a box.

    Parameters
    ----------
    bounds : array_like
        ``((xmin, xmax), (ymin, ymax), (zmin, zmax))`` or the flat
        ``(xmin, xmax, ymin, ymax, zmin, zmax)``; each ``max > min``.
    resolution : int or sequence of 3 int
        Number of samples per axis (>= 2), the same for all axes or one per axis.

    Returns
    -------
    Grid

    Raises
    ------
    ValueError
        If the bounds are not 3 increasing pairs or a resolution is below 2.
    TypeError
        If ``resolution`` is not integer.

    Examples
    --------
    >>> make_grid((0, 1, 0, 2, 0, 4), (2, 3, 5)).spacing
    (1.0, 1.0, 1.0)
    """
    b = as_array(bounds, "bounds")
    if b.size != 6:
        raise ValueError(
            "`bounds` must be ((xmin, xmax), (ymin, ymax), (zmin, zmax)), got "
            f"{describe(b)}"
        )
    b = b.reshape(3, 2)
    if np.any(b[:, 1] <= b[:, 0]):
        raise ValueError(f"`bounds` must have max > min on every axis, got {b.tolist()}")
    if np.ndim(resolution) == 0:
        res = (check_int(resolution, "resolution", low=2),) * 3
    else:
        r = list(np.ravel(resolution))
        if len(r) != 3:
            raise ValueError(f"`resolution` must be an int or 3 ints, got {describe(resolution)}")
        res = tuple(check_int(v, "resolution", low=2) for v in r)
    spacing = tuple(float((hi - lo) / (n - 1)) for (lo, hi), n in zip(b, res))
    return Grid(tuple(float(v) for v in b[:, 0]), spacing, res)
