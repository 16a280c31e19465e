"""Intrinsic shape blending with edge tweaking (内在形状插值 + 边长调整), lecture 03.

Sederberg et al.'s method, exactly as in the course notes:

1. Write both key polygons A and B in turtle form: α0, θ1…θm, L0…Lm.
2. Interpolate the intrinsic quantities linearly:
       α0 = (1−t) α_A0 + t α_B0,   θi = (1−t) θ_Ai + t θ_Bi,   Li = (1−t) L_Ai + t L_Bi.
   The polygon drawn from these usually does not close.
3. Edge tweaking: keep the angles, change the lengths, Li = (1−t)L_Ai + t L_Bi + S_i,
   choosing S_0…S_m that minimise  f = Σ S_i² / L_ABi²  subject to closure
       φ1 = Σ [(1−t)L_Ai + t L_Bi + S_i] cos α_i = 0,
       φ2 = Σ [(1−t)L_Ai + t L_Bi + S_i] sin α_i = 0,
   with L_ABi = max(|L_Ai − L_Bi|, L_tol), L_tol = 0.0001·max_i |L_Ai − L_Bi|.
   Lagrange multipliers give  E λ1 + F λ2 = U,  F λ1 + G λ2 = V  with
       E = Σ L_ABi² cos² α_i,  F = Σ L_ABi² sin α_i cos α_i,  G = Σ L_ABi² sin² α_i,
       U = 2 Σ [(1−t)L_Ai + t L_Bi] cos α_i,  V = 2 Σ [(1−t)L_Ai + t L_Bi] sin α_i,
   solved by Cramer's rule, and  S_i = −½ L_ABi² (λ1 cos α_i + λ2 sin α_i).
4. Rebuild the vertices: x_i = x_{i−1} + L_{i−1} cos α_{i−1}, y_i likewise with sin.

References
----------
.. [1] T. W. Sederberg, P. Gao, G. Wang and H. Mu, "2-D shape blending: an intrinsic
   solution to the vertex path problem", Proc. SIGGRAPH 1993, pp. 15–18.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._checks import as_array, check_unit_interval
from .correspondence import check_pair
from .turtle import edge_directions, from_turtle, to_turtle, wrap_angle

__all__ = [
    "LagrangeSystem",
    "BlendSteps",
    "interpolate_turtle",
    "tweak_system",
    "edge_tweaks",
    "blend_steps",
    "intrinsic_blend",
    "linear_blend",
]


@dataclass(frozen=True)
class LagrangeSystem:
    """Every quantity of the edge-tweaking solve, named as in the notes.

    ``status`` is ``"ok"``; ``"equal lengths"`` when every L_Ai = L_Bi (the notes'
    weights are then all zero and carry no information, so the correction is spread with
    equal weights, which is scale-free); or ``"already closed"`` when EG − F² = 0 and the
    untweaked polygon already closes (then S = 0).
    """

    L_AB: np.ndarray
    L_tol: float
    E: float
    F: float
    G: float
    U: float
    V: float
    det: float
    lambda1: float
    lambda2: float
    S: np.ndarray
    status: str = "ok"


@dataclass(frozen=True)
class BlendSteps:
    """The in-between polygon at t and how it was obtained (for teaching and checking)."""

    t: float
    alpha0: float
    theta: np.ndarray
    L_interp: np.ndarray  # (1−t) L_A + t L_B, before tweaking
    alpha: np.ndarray  # α0 … αm
    system: LagrangeSystem | None
    L: np.ndarray  # lengths actually used (tweaked or not)
    path: np.ndarray  # (n + 1, 2): P0 … Pm and the end point of the last edge
    warnings: list = field(default_factory=list)

    @property
    def vertices(self) -> np.ndarray:
        """P0 … Pm, shape (n, 2)."""
        return self.path[:-1]

    @property
    def closure_error(self) -> float:
        """|end of last edge − P0|: 0 for a closed polygon (the gap without tweaking)."""
        return float(np.hypot(*(self.path[-1] - self.path[0])))


def interpolate_turtle(A, B, t: float):
    """Linear interpolation of α0, θi and Li between two key polygons (step 2).

    α_B0 is taken in the branch nearest α_A0 (α_B0 and α_B0 ± 2π are the same direction),
    so the shape turns the short way round.

    Returns
    -------
    alpha0 : float
    theta : ndarray, shape (m,)
    L : ndarray, shape (m + 1,)
    start : ndarray, shape (2,)
        The start vertex, interpolated linearly: (1−t) A0 + t B0.

    Examples
    --------
    >>> A = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> B = [[0, 0], [3, 0], [3, 1], [0, 1]]
    >>> interpolate_turtle(A, B, 0.5)[2]
    array([2., 1., 2., 1.])
    """
    t = check_unit_interval(t, "t")
    A, B = check_pair(A, B)
    ta, tb = to_turtle(A), to_turtle(B)
    alpha_b0 = ta.alpha0 + float(wrap_angle(tb.alpha0 - ta.alpha0))
    alpha0 = (1 - t) * ta.alpha0 + t * alpha_b0
    theta = (1 - t) * ta.theta + t * tb.theta
    L = (1 - t) * ta.L + t * tb.L
    start = (1 - t) * ta.start + t * tb.start
    return alpha0, theta, L, start


def tweak_system(LA, LB, alpha, t: float) -> LagrangeSystem:
    """Set up and solve the edge-tweaking system of the notes (step 3).

    Parameters
    ----------
    LA, LB : array_like, shape (m + 1,)
        Edge lengths L_A0 … L_Am and L_B0 … L_Bm of the key polygons.
    alpha : array_like, shape (m + 1,)
        α0 … αm, the (interpolated) edge directions of the in-between polygon.
    t : float
        The interpolation parameter in [0, 1].

    Returns
    -------
    LagrangeSystem
        L_AB, L_tol, E, F, G, U, V, det = EG − F², λ1, λ2 and S.

    Raises
    ------
    ValueError
        Arrays of different lengths, negative lengths, t outside [0, 1], or edges that are
        all parallel (no tweak of lengths can then close the gap).

    Examples
    --------
    >>> sysm = tweak_system([1, 1, 1, 1], [3, 1, 3, 1], np.arange(4) * np.pi / 2, 0.5)
    >>> round(sysm.E, 6), round(sysm.G, 6), float(np.abs(sysm.S).max()) < 1e-12
    (8.0, 0.0, True)
    """
    t = check_unit_interval(t, "t")
    LA = as_array(LA, "LA", ndim=1)
    LB = as_array(LB, "LB", shape=LA.shape)
    alpha = as_array(alpha, "alpha", shape=LA.shape)
    if np.any(LA < 0) or np.any(LB < 0):
        raise ValueError("edge lengths `LA` and `LB` must be non-negative")
    dL = np.abs(LA - LB)
    L_tol = 0.0001 * float(dL.max())  # L_tol = 0.0001 · max |L_Ai − L_Bi|
    L_AB = np.maximum(dL, L_tol)  # L_ABi = max(|L_Ai − L_Bi|, L_tol)
    status = "ok"
    w2 = L_AB**2
    if float(dL.max()) <= 1e-12 * max(float(LA.max()), float(LB.max())):
        # every edge keeps its length (to round-off): the notes' weights are all zero
        w2 = np.ones_like(L_AB)
        status = "equal lengths"
    c, s = np.cos(alpha), np.sin(alpha)
    Lbar = (1 - t) * LA + t * LB
    E = float(np.sum(w2 * c * c))
    F = float(np.sum(w2 * s * c))
    G = float(np.sum(w2 * s * s))
    U = float(2 * np.sum(Lbar * c))
    V = float(2 * np.sum(Lbar * s))
    det = E * G - F * F
    scale = float(Lbar.sum()) or 1.0
    if det <= 1e-14 * (E + G) ** 2:
        if np.hypot(U, V) <= 1e-12 * scale:
            return LagrangeSystem(L_AB, L_tol, E, F, G, U, V, det, 0.0, 0.0,
                                  np.zeros_like(LA), "already closed")
        raise ValueError(
            "EG − F² = 0: the weighted edges are all parallel, so no change of lengths can "
            "close the polygon (are the key polygons degenerate?)"
        )
    lam1 = (U * G - F * V) / det  # Cramer: |U F; V G| / |E F; F G|
    lam2 = (E * V - F * U) / det  #         |E U; F V| / |E F; F G|
    S = -0.5 * w2 * (lam1 * c + lam2 * s)  # S_i = −½ L_ABi² (λ1 cos α_i + λ2 sin α_i)
    return LagrangeSystem(L_AB, L_tol, E, F, G, U, V, det, lam1, lam2, S, status)


def edge_tweaks(LA, LB, alpha, t: float) -> np.ndarray:
    """S0 … Sm, the edge-length corrections that close the in-between polygon.

    See :func:`tweak_system` for the parameters; this returns its ``S``.

    Examples
    --------
    >>> S = edge_tweaks([1, 2, 1, 2], [1, 1, 1, 1], np.arange(4) * np.pi / 2, 0.5)
    >>> float(np.abs(S).max()) < 1e-12  # a rectangle blends into a square and stays closed
    True
    """
    return tweak_system(LA, LB, alpha, t).S


def blend_steps(A, B, t: float, tweak: bool = True) -> BlendSteps:
    """Intrinsic blending with every intermediate quantity kept (see :class:`BlendSteps`).

    Examples
    --------
    >>> A = [[0, 0], [2, 0], [2, 1], [0, 1]]
    >>> B = [[0, 0], [1, 0], [1, 2], [0, 2]]
    >>> steps = blend_steps(A, B, 0.5)
    >>> steps.closure_error < 1e-12
    True
    """
    t = check_unit_interval(t, "t")
    A, B = check_pair(A, B)
    alpha0, theta, L_interp, start = interpolate_turtle(A, B, t)
    alpha = edge_directions(alpha0, theta)
    warnings = []
    system = None
    L = L_interp
    if tweak:
        system = tweak_system(to_turtle(A).L, to_turtle(B).L, alpha, t)
        L = L_interp + system.S
        if np.any(L < 0):
            bad = np.flatnonzero(L < 0).tolist()
            warnings.append(
                f"edge tweaking made edge(s) {bad} negative: the in-between folds over "
                "(key shapes too different for this vertex correspondence)"
            )
    path = from_turtle(start, alpha0, theta, L)
    return BlendSteps(t, alpha0, theta, L_interp, alpha, system, L, path, warnings)


def intrinsic_blend(A, B, t: float, tweak: bool = True) -> np.ndarray:
    """The in-between polygon at ``t`` by intrinsic interpolation (lecture 03).

    Parameters
    ----------
    A, B : array_like, shape (n, 2)
        Key polygons with the same vertex count and orientation (vertex i of A corresponds
        to vertex i of B).
    t : float
        Interpolation parameter in [0, 1]: 0 gives A, 1 gives B.
    tweak : bool, optional
        Apply edge tweaking (default). Without it the turtle path usually fails to close.

    Returns
    -------
    ndarray
        With ``tweak=True``: shape (n, 2), the vertices P0 … Pm of a polygon that closes
        to round-off. With ``tweak=False``: shape (n + 1, 2), the open turtle path whose
        last point (≠ P0 in general) shows the gap.

    Raises
    ------
    ValueError
        Different vertex counts, fewer than 3 vertices, opposite orientations, non-finite
        values, a zero-length edge, or t outside [0, 1].

    References
    ----------
    .. [1] T. W. Sederberg, P. Gao, G. Wang and H. Mu, "2-D shape blending: an intrinsic
       solution to the vertex path problem", SIGGRAPH 1993.

    Examples
    --------
    >>> A = [[0, 0], [2, 0], [2, 1], [0, 1]]
    >>> np.allclose(intrinsic_blend(A, A, 0.7), A)
    True
    """
    steps = blend_steps(A, B, t, tweak=tweak)
    return steps.vertices if tweak else steps.path


def linear_blend(A, B, t: float) -> np.ndarray:
    """Linear vertex interpolation (1−t)·A + t·B, the baseline the method improves on.

    Raises
    ------
    ValueError
        As :func:`intrinsic_blend`.

    Examples
    --------
    >>> linear_blend([[0, 0], [2, 0], [0, 2]], [[0, 0], [4, 0], [0, 4]], 0.5)[1]
    array([3., 0.])
    """
    t = check_unit_interval(t, "t")
    A, B = check_pair(A, B)
    return (1 - t) * A + t * B
