"""Reynolds' simple vehicle model (载体模型), shared by boids and steering behaviours.

Lecture 07–08. A vehicle is a point mass with a position, a velocity, a mass, a maximum
force and a maximum speed. Each step a behaviour asks for a *steering force*; it is
truncated to ``max_force``, turned into an acceleration, and the new velocity is
truncated to ``max_speed`` (Reynolds 1999, "Steering behaviors for autonomous
characters"):

.. code-block:: text

    steering_force = truncate(steering_direction, max_force)
    acceleration   = steering_force / mass
    velocity       = truncate(velocity + acceleration·dt, max_speed)
    position       = position + velocity·dt

All functions take structure-of-arrays state: positions and velocities of shape (n, 2).

References
----------
C. W. Reynolds, "Steering behaviors for autonomous characters", Game Developers
Conference 1999.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import as_points, check_callable, check_int, check_positive

__all__ = ["truncate", "normalize", "VehicleParams", "vehicle_step", "simulate_vehicles"]


def truncate(vectors, max_length):
    """Shorten every row longer than ``max_length`` to that length (direction kept).

    Examples
    --------
    >>> truncate([[3.0, 4.0], [0.3, 0.4]], 1.0).tolist()
    [[0.6000000000000001, 0.8], [0.3, 0.4]]
    """
    a = np.asarray(vectors, float)
    L = np.linalg.norm(a, axis=-1, keepdims=True)
    m = np.asarray(max_length, float)
    if m.ndim == 1:
        m = m[:, None]
    return a * np.minimum(1.0, m / np.maximum(L, 1e-300))


def normalize(vectors):
    """Unit vectors along each row (zero rows stay zero).

    Examples
    --------
    >>> normalize([[3.0, 4.0], [0.0, 0.0]]).tolist()
    [[0.6, 0.8], [0.0, 0.0]]
    """
    a = np.asarray(vectors, float)
    L = np.linalg.norm(a, axis=-1, keepdims=True)
    return np.where(L > 0, a / np.maximum(L, 1e-300), 0.0)


@dataclass(frozen=True)
class VehicleParams:
    """Mass, maximum steering force and maximum speed of the vehicles."""

    mass: float = 1.0
    max_force: float = 2.0
    max_speed: float = 2.0

    def __post_init__(self):
        check_positive(self.mass, "mass")
        check_positive(self.max_force, "max_force")
        check_positive(self.max_speed, "max_speed")


def vehicle_step(position, velocity, steering, dt, params: VehicleParams = VehicleParams()):
    """One step of the vehicle model (truncate force, integrate, truncate speed).

    Parameters
    ----------
    position, velocity, steering : array_like (n, 2)
    dt : float
        Time step (> 0).
    params : VehicleParams

    Returns
    -------
    position, velocity : ndarray (n, 2)

    Examples
    --------
    >>> x, v = vehicle_step([[0.0, 0.0]], [[1.0, 0.0]], [[0.0, 10.0]], 0.5,
    ...                     VehicleParams(mass=1.0, max_force=2.0, max_speed=1.0))
    >>> np.round(v, 4).tolist()           # force cut to 2, speed cut to 1
    [[0.7071, 0.7071]]
    """
    dt = check_positive(dt, "dt")
    f = truncate(steering, params.max_force)              # steering_force
    a = f / params.mass                                    # acceleration
    v = truncate(np.asarray(velocity, float) + a * dt, params.max_speed)
    return np.asarray(position, float) + v * dt, v


def simulate_vehicles(position, velocity, steering_fn, dt: float, steps: int,
                      params: VehicleParams = VehicleParams()):
    """Run ``steps`` vehicle steps with ``steering_fn(k, position, velocity) -> force``.

    Returns
    -------
    positions, velocities : ndarray (steps + 1, n, 2)

    Examples
    --------
    >>> X, V = simulate_vehicles([[0.0, 0.0]], [[0.0, 0.0]],
    ...                          lambda k, x, v: np.array([[1.0, 0.0]]), 0.1, 10)
    >>> X.shape, bool(X[-1, 0, 0] > 0)
    ((11, 1, 2), True)
    """
    x = as_points(position, "position", dim=2)
    v = as_points(velocity, "velocity", dim=2)
    if v.shape != x.shape:
        raise ValueError(f"`velocity` must have the shape of `position` {x.shape}, got {v.shape}")
    check_callable(steering_fn, "steering_fn")
    steps = check_int(steps, "steps", low=0)
    X, V = [x.copy()], [v.copy()]
    for k in range(steps):
        x, v = vehicle_step(x, v, steering_fn(k, x, v), dt, params)
        X.append(x.copy())
        V.append(v.copy())
    return np.array(X), np.array(V)
