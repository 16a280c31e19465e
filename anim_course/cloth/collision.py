"""Collision of the cloth with simple obstacles: a ground plane and a sphere.

Collision detection and response (碰撞检测和响应) is one of the core problems of cloth
animation listed in lecture 14. The response here is the simplest one: a particle that
has entered an obstacle is projected back onto its surface (plus a small ``thickness``),
the inward normal component of its velocity is removed and its tangential velocity is
scaled by (1 − friction).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import as_array, check_scalar

__all__ = ["Plane", "Sphere", "collide"]


@dataclass(frozen=True)
class Plane:
    """The half-space n·x ≥ ``height`` is free; default: the ground z ≥ ``height``.

    Examples
    --------
    >>> Plane(height=-1.0).distance([[0, 0, 0.5]])
    array([1.5])
    """

    height: float = 0.0
    normal: tuple = (0.0, 0.0, 1.0)
    friction: float = 0.3
    thickness: float = 1e-3

    def __post_init__(self):
        check_scalar(self.height, "height")
        nrm = as_array(self.normal, "normal", shape=(3,))
        if np.linalg.norm(nrm) == 0:
            raise ValueError("`normal` must be a non-zero vector")
        check_scalar(self.friction, "friction", low=0.0, high=1.0)
        check_scalar(self.thickness, "thickness", low=0.0)

    def _n(self):
        n = np.asarray(self.normal, float)
        return n / np.linalg.norm(n)

    def distance(self, x):
        """Signed distance of points (n, 3) to the plane (negative inside)."""
        x = np.asarray(x, float)
        return x @ self._n() - self.height

    def normals(self, x):
        """Outward normal at each point, shape (n, 3)."""
        return np.broadcast_to(self._n(), np.shape(x)).copy()


@dataclass(frozen=True)
class Sphere:
    """A solid sphere of ``radius`` around ``center``.

    Examples
    --------
    >>> Sphere((0, 0, 0), 1.0).distance([[0, 0, 2.0]])
    array([1.])
    """

    center: tuple = (0.0, 0.0, 0.0)
    radius: float = 0.5
    friction: float = 0.3
    thickness: float = 1e-3

    def __post_init__(self):
        as_array(self.center, "center", shape=(3,))
        check_scalar(self.radius, "radius", low=0.0, low_inclusive=False)
        check_scalar(self.friction, "friction", low=0.0, high=1.0)
        check_scalar(self.thickness, "thickness", low=0.0)

    def distance(self, x):
        x = np.asarray(x, float)
        return np.linalg.norm(x - np.asarray(self.center, float), axis=-1) - self.radius

    def normals(self, x):
        d = np.asarray(x, float) - np.asarray(self.center, float)
        r = np.linalg.norm(d, axis=-1, keepdims=True)
        out = np.zeros_like(d)
        out[:, 2] = 1.0                      # the centre itself: push up
        ok = r[:, 0] > 0
        out[ok] = d[ok] / r[ok]
        return out


def collide(x, v, colliders, *, free=None, thickness=None):
    """Project particles out of the obstacles and fix their velocities (in place).

    Parameters
    ----------
    x, v : ndarray, shape (N, 3)
        Positions and velocities; modified in place.
    colliders : sequence of Plane or Sphere
    free : ndarray of bool (N,), optional
        Only these particles are moved (pinned particles stay).
    thickness : float, optional
        The cloth is kept this far outside each obstacle (default: each obstacle's own
        ``thickness``; make it about the sag of a cloth triangle over a curved obstacle
        so that triangles do not cut into it between particles).

    Returns
    -------
    int
        Number of particle contacts resolved.

    Examples
    --------
    >>> x = np.array([[0.0, 0.0, -0.2]]); v = np.array([[1.0, 0.0, -2.0]])
    >>> collide(x, v, [Plane(friction=0.0)], thickness=0.0), float(x[0, 2]), v[0].tolist()
    (1, 0.0, [1.0, 0.0, 0.0])
    """
    contacts = 0
    for obj in colliders:                      # loop over obstacles, not particles
        phi = obj.distance(x) - (obj.thickness if thickness is None else thickness)
        hit = phi < 0
        if free is not None:
            hit &= free
        if not np.any(hit):
            continue
        nrm = obj.normals(x[hit])
        x[hit] -= phi[hit, None] * nrm
        vh = v[hit]
        vn = np.einsum("na,na->n", vh, nrm)
        vh -= np.minimum(vn, 0.0)[:, None] * nrm          # remove the inward normal part
        vn_out = np.einsum("na,na->n", vh, nrm)[:, None] * nrm
        vh = vn_out + (1.0 - obj.friction) * (vh - vn_out)
        v[hit] = vh
        contacts += int(hit.sum())
    return contacts
