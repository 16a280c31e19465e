"""Slow in and slow out (慢入慢出): easing curves and spacing charts, lecture 02.

An easing curve maps normalised time u ∈ [0, 1] to normalised progress s(u) ∈ [0, 1] with
s(0) = 0 and s(1) = 1. Its slope is the speed: an ease-in starts slowly (s'(0) = 0), an
ease-out arrives slowly (s'(1) = 0). A *spacing chart* (间距图) shows where each frame
lands along the path: close ticks are slow, wide ticks are fast.
"""

from __future__ import annotations

import numpy as np

from .._checks import as_array, check_choice, check_int, check_positive, check_scalar

__all__ = ["EASINGS", "ease", "ease_in", "ease_out", "ease_in_out", "smoothstep",
           "back_in", "spacing", "speed"]


def _u(u):
    u = as_array(u, "u", ndim=(0, 1))
    if np.any(u < 0) or np.any(u > 1):
        raise ValueError("`u` (normalised time) must lie in [0, 1]")
    return u


def ease_in(u, p: float = 2.0):
    """Power ease-in s = u^p (slow start). ``p`` = 1 is linear.

    Examples
    --------
    >>> float(ease_in(0.5, 2))
    0.25
    """
    p = check_scalar(p, "p", low=1.0)
    return _u(u) ** p


def ease_out(u, p: float = 2.0):
    """Power ease-out s = 1 − (1 − u)^p (slow arrival).

    Examples
    --------
    >>> float(ease_out(0.5, 2))
    0.75
    """
    p = check_scalar(p, "p", low=1.0)
    return 1.0 - (1.0 - _u(u)) ** p


def ease_in_out(u, p: float = 2.0):
    """Power ease-in-out: u^p scaled into the first half, mirrored in the second.

    Examples
    --------
    >>> float(ease_in_out(0.25, 2)), float(ease_in_out(0.5, 2))
    (0.125, 0.5)
    """
    p = check_scalar(p, "p", low=1.0)
    u = _u(u)
    return np.where(u < 0.5, 0.5 * (2 * u) ** p, 1.0 - 0.5 * (2 * (1 - u)) ** p)


def smoothstep(u):
    """The cubic Hermite ease s = 3u² − 2u³ (zero slope at both ends).

    Examples
    --------
    >>> float(smoothstep(0.25))
    0.15625
    """
    u = _u(u)
    return u * u * (3.0 - 2.0 * u)


def back_in(u, overshoot: float = 1.70158):
    """Ease-in that first moves *backwards* (anticipation, 预期): s = u²((c+1)u − c).

    The minimum, −4c³/(27(c+1)²), is reached at u = 2c/(3(c+1)).

    Examples
    --------
    >>> bool(back_in(0.2) < 0)
    True
    """
    c = check_scalar(overshoot, "overshoot", low=0.0)
    u = _u(u)
    return u * u * ((c + 1.0) * u - c)


EASINGS = {
    "linear": lambda u, p=1.0: _u(u) * 1.0,
    "ease in (slow in)": ease_in,
    "ease out (slow out)": ease_out,
    "ease in-out": ease_in_out,
    "smoothstep": lambda u, p=None: smoothstep(u),
    "anticipation (back)": lambda u, p=1.70158: back_in(u, p),
}


def ease(u, kind: str = "ease in-out", strength: float = 2.0):
    """Evaluate one of :data:`EASINGS` by name (``strength`` is p, or the overshoot).

    Examples
    --------
    >>> float(ease(0.5, "linear"))
    0.5
    """
    check_choice(kind, "kind", EASINGS)
    if kind in ("linear", "smoothstep"):
        return EASINGS[kind](u)
    return EASINGS[kind](u, strength)


def spacing(n_frames: int, kind: str = "ease in-out", strength: float = 2.0, distance: float = 1.0):
    """Positions of ``n_frames`` frames along a move of length ``distance`` (a spacing chart).

    Examples
    --------
    >>> spacing(5, "linear", distance=4.0)
    array([0., 1., 2., 3., 4.])
    """
    n_frames = check_int(n_frames, "n_frames", low=2)
    distance = check_positive(distance, "distance")
    u = np.linspace(0.0, 1.0, n_frames)
    return distance * ease(u, kind, strength)


def speed(u, kind: str = "ease in-out", strength: float = 2.0, h: float = 1e-4):
    """ds/du by central differences (one-sided at the ends): the speed profile of an easing."""
    u = _u(u)
    h = check_positive(h, "h")
    lo = np.clip(u - h, 0.0, 1.0)
    hi = np.clip(u + h, 0.0, 1.0)
    return (ease(hi, kind, strength) - ease(lo, kind, strength)) / (hi - lo)
