"""Triangle–triangle SAT against brute-force segment–triangle tests and LP."""

import numpy as np
import pytest
from scipy.optimize import linprog

from anim_course.collision.triangles import tri_tri_overlap


def _segment_hits_triangle(P0, P1, T):
    """Brute force, batched: does segment P0P1 cross triangle T (non-coplanar case)?

    Signed distances of the end points to the plane; the crossing point's barycentric
    coordinates must all be >= 0.
    """
    n = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
    s0 = np.einsum("nd,nd->n", n, P0 - T[:, 0])
    s1 = np.einsum("nd,nd->n", n, P1 - T[:, 0])
    crosses = (s0 * s1 <= 0) & (s0 != s1)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(crosses, s0 / (s0 - s1), 0.0)
    X = P0 + u[:, None] * (P1 - P0)
    # barycentric coordinates by sub-triangle areas (signed along n)
    def area(a, b, c):
        return np.einsum("nd,nd->n", np.cross(b - a, c - a), n)
    A = area(T[:, 0], T[:, 1], T[:, 2])
    l0 = area(X, T[:, 1], T[:, 2]) / A
    l1 = area(T[:, 0], X, T[:, 2]) / A
    l2 = area(T[:, 0], T[:, 1], X) / A
    return crosses & (l0 >= 0) & (l1 >= 0) & (l2 >= 0)


def _brute(A, B):
    """Non-coplanar triangles intersect iff an edge of one crosses the other."""
    hit = np.zeros(len(A), bool)
    for k in range(3):  # the 3 edges of each triangle
        hit |= _segment_hits_triangle(A[:, k], A[:, (k + 1) % 3], B)
        hit |= _segment_hits_triangle(B[:, k], B[:, (k + 1) % 3], A)
    return hit


def test_agrees_with_brute_force_segment_triangle_on_random_pairs():
    rng = np.random.default_rng(0)
    n = 40000
    A = rng.uniform(-1, 1, (n, 3, 3))
    B = rng.uniform(-1, 1, (n, 3, 3)) * 0.8 + rng.uniform(-0.6, 0.6, (n, 1, 3))
    sat = tri_tri_overlap(A, B)
    ref = _brute(A, B)
    assert np.array_equal(sat, ref), f"{np.count_nonzero(sat != ref)} disagreements"
    assert 0.1 < sat.mean() < 0.9
    assert np.array_equal(tri_tri_overlap(A, B, early_reject=False), sat)


def _lp_meet(P, Q):
    A_eq = np.zeros((5, 6))
    A_eq[:3, :3], A_eq[:3, 3:] = P.T, -Q.T
    A_eq[3, :3] = A_eq[4, 3:] = 1
    res = linprog(np.zeros(6), A_eq=A_eq, b_eq=[0, 0, 0, 1, 1], bounds=(0, None), method="highs")
    return res.status == 0


def test_coplanar_pairs_agree_with_lp():
    rng = np.random.default_rng(5)
    out = []
    for _ in range(300):
        P = np.c_[rng.uniform(-1, 1, (3, 2)), np.zeros(3)]
        Q = np.c_[rng.uniform(-1, 1, (3, 2)) + rng.uniform(-1, 1, 2), np.zeros(3)]
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        P, Q = P @ R.T, Q @ R.T  # a common tilted plane
        got = bool(tri_tri_overlap(P, Q)[0])
        assert got == _lp_meet(P, Q)
        out.append(got)
    assert 0.2 < np.mean(out) < 0.8  # containment, crossing and disjoint cases all occur


def test_touching_and_special_cases():
    T = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    shared_vertex = np.array([[1.0, 0, 0], [2, 0, 1], [2, 1, 0]])
    shared_edge = np.array([[1.0, 0, 0], [0, 1, 0], [1, 1, 1]])
    inside = np.array([[0.1, 0.1, 0], [0.3, 0.1, 0], [0.1, 0.3, 0]])  # coplanar, contained
    above = T + [0, 0, 1e-3]
    pierce = np.array([[0.2, 0.2, -1], [0.2, 0.2, 1], [0.3, 0.25, 1]])
    got = tri_tri_overlap(T, [shared_vertex, shared_edge, inside, above, pierce])
    assert got.tolist() == [True, True, True, False, True]
    # tolerance: a gap below tol * size does not separate
    assert tri_tri_overlap(T, above, tol=1e-2)[0]


def test_degenerate_triangles_are_refused():
    T = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    seg = np.array([[0.0, 0, 0], [1, 1, 1], [2, 2, 2]])  # collinear
    with pytest.raises(ValueError, match="degenerate .* index 1"):
        tri_tri_overlap(T, [T, seg])
    with pytest.raises(ValueError, match=r"shape \(n, 3, 3\)"):
        tri_tri_overlap(np.zeros((2, 3, 2)), T)
    with pytest.raises(ValueError, match="same number"):
        tri_tri_overlap([T, T], [T, T, T])
