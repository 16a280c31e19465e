"""Provot's model, Hooke forces and the sparse Jacobians (lecture 14)."""

import numpy as np
import pytest
import scipy.sparse as sp

from anim_course.cloth import (BEND, SHEAR, STRUCTURAL, energy, force_jacobians, grid,
                               make_cloth, spring_force, spring_forces,
                               spring_jacobian_blocks, strain, total_force)


def test_grid_springs_are_indexed_as_in_the_notes():
    m, n = 4, 5
    c = grid(m, n)
    idx = lambda i, j: i * n + j  # noqa: E731
    pairs = {kind: {tuple(p) for p in c.springs[c.kinds == kind].tolist()}
             for kind in (STRUCTURAL, SHEAR, BEND)}
    expect_struct = {(idx(i, j), idx(i + 1, j)) for i in range(m - 1) for j in range(n)} | \
                    {(idx(i, j), idx(i, j + 1)) for i in range(m) for j in range(n - 1)}
    expect_shear = {(idx(i, j), idx(i + 1, j + 1)) for i in range(m - 1) for j in range(n - 1)} | \
                   {(idx(i + 1, j), idx(i, j + 1)) for i in range(m - 1) for j in range(n - 1)}
    expect_bend = {(idx(i, j), idx(i + 2, j)) for i in range(m - 2) for j in range(n)} | \
                  {(idx(i, j), idx(i, j + 2)) for i in range(m) for j in range(n - 2)}
    assert pairs[STRUCTURAL] == expect_struct
    assert pairs[SHEAR] == expect_shear
    assert pairs[BEND] == expect_bend
    # rest lengths: cell sides, diagonals, two cell sides
    d = 1.0 / (m - 1)
    np.testing.assert_allclose(c.rest_lengths[c.kinds == SHEAR], np.hypot(1 / (m - 1), 1 / (n - 1)))
    assert np.isclose(c.rest_lengths[c.kinds == STRUCTURAL].max(), d)
    assert np.isclose(c.rest_lengths[c.kinds == BEND].max(), 2 * d)
    assert c.faces.shape == (2 * (m - 1) * (n - 1), 3)


def test_hooke_force_single_spring_by_hand():
    # f_ij = k (|x_j − x_i| − l0) (x_j − x_i)/|x_j − x_i| with k = 50, l0 = 1, length 5
    f = spring_force([1.0, 2.0, 0.0], [4.0, 6.0, 0.0], 50.0, 1.0)
    np.testing.assert_allclose(f, 50 * 4 * np.array([3, 4, 0]) / 5)
    with pytest.raises(ValueError, match="coincide"):
        spring_force([0, 0, 0], [0, 0, 0], 1.0, 1.0)


def test_forces_sum_per_particle_match_a_loop_and_newton_third_law():
    rng = np.random.default_rng(1)
    c = grid(5, 6, k=300.0, k_shear=200.0, k_bend=50.0, k_d=0.7, drag=0.2)
    x = c.x0 + 0.05 * rng.standard_normal(c.x0.shape)
    v = rng.standard_normal(c.x0.shape)
    f = spring_forces(c, x, v=v)
    ref = np.zeros_like(x)
    for s, (i, j) in enumerate(c.springs):          # independent, slow reference
        d = x[j] - x[i]
        L = np.linalg.norm(d)
        u = d / L
        fij = c.k[s] * (L - c.rest_lengths[s]) * u + c.k_d[s] * np.dot(v[j] - v[i], u) * u
        ref[i] += fij
        ref[j] -= fij
    np.testing.assert_allclose(f, ref, atol=1e-12)
    np.testing.assert_allclose(f.sum(axis=0), 0.0, atol=1e-10)    # internal forces cancel
    ft = total_force(c, x, v)
    np.testing.assert_allclose(ft, ref + c.mass[:, None] * c.gravity - 0.2 * v, atol=1e-12)


def test_spring_sums_and_differences_match_np_add_at_bit_for_bit():
    from anim_course.cloth._core import (scatter, scatter_axes, spring_diff, spring_diff_axes,
                                         spring_lengths)
    rng = np.random.default_rng(3)
    for c in (grid(6, 9), make_cloth(rng.standard_normal((7, 3)),
                                     [[0, 1], [5, 2], [1, 3], [6, 0], [4, 5], [2, 6], [3, 4]])):
        i, j = c.springs[:, 0], c.springs[:, 1]
        x = rng.standard_normal(c.x0.shape)
        w = rng.standard_normal((c.n_springs, 3))
        ref = np.zeros_like(x)
        for s in range(c.n_springs):                 # spring order, as the sparse products
            ref[i[s]] += w[s]
            ref[j[s]] -= w[s]
        np.testing.assert_array_equal(spring_diff(c, x), x[j] - x[i])
        np.testing.assert_array_equal(spring_diff_axes(c, x), (x[j] - x[i]).T)
        np.testing.assert_allclose(spring_lengths(c, x), np.linalg.norm(x[j] - x[i], axis=1),
                                   rtol=1e-15)
        np.testing.assert_array_equal(scatter(c, w), ref)
        np.testing.assert_array_equal(scatter_axes(c, np.ascontiguousarray(w.T)), ref)
        add_at = np.zeros_like(x)
        np.add.at(add_at, i, w)
        np.add.at(add_at, j, -w)
        np.testing.assert_allclose(scatter(c, w), add_at, rtol=0, atol=1e-14)


def _fd_jacobian(fun, x, eps=1e-6):
    x = x.ravel()
    cols = []
    for a in range(x.size):
        e = np.zeros_like(x)
        e[a] = eps
        cols.append((fun((x + e).reshape(-1, 3)) - fun((x - e).reshape(-1, 3))).ravel() / (2 * eps))
    return np.array(cols).T


def test_dfdx_matches_finite_differences():
    rng = np.random.default_rng(2)
    c = grid(4, 4, k=120.0, k_shear=80.0, k_bend=30.0, k_d=0.5, drag=0.1)
    x = c.x0 + 0.03 * rng.standard_normal(c.x0.shape)   # some springs stretched, some compressed
    s = strain(c, x)
    assert s.min() < 1 < s.max()
    v0 = np.zeros_like(x)
    dfdx, dfdv = force_jacobians(c, x)
    assert sp.issparse(dfdx) and dfdx.format == "bsr" and dfdx.blocksize == (3, 3)
    fd = _fd_jacobian(lambda y: total_force(c, y, v0), x)
    scale = np.abs(fd).max()
    assert np.abs(dfdx.toarray() - fd).max() <= 1e-6 * scale
    # symmetric with symmetric blocks
    dense = dfdx.toarray()
    np.testing.assert_allclose(dense, dense.T, atol=1e-10)
    # sparsity: non-zero blocks only on the diagonal and between spring-connected particles
    blocks = np.abs(dense.reshape(c.n_particles, 3, c.n_particles, 3)).sum(axis=(1, 3)) > 0
    conn = np.eye(c.n_particles, dtype=bool)
    conn[c.springs[:, 0], c.springs[:, 1]] = conn[c.springs[:, 1], c.springs[:, 0]] = True
    assert not np.any(blocks & ~conn)


def test_dfdv_matches_finite_differences():
    rng = np.random.default_rng(3)
    c = grid(3, 4, k_d=0.8, drag=0.3)
    x = c.x0 + 0.02 * rng.standard_normal(c.x0.shape)
    v = rng.standard_normal(c.x0.shape)
    _, dfdv = force_jacobians(c, x)
    fd = _fd_jacobian(lambda w: total_force(c, x, w), v)
    assert np.abs(dfdv.toarray() - fd).max() <= 1e-6 * np.abs(fd).max()


def test_jacobian_block_entries_by_hand():
    # spring along x, length 2, rest length 1: K = k[(1 − l0/l)(I − uuᵀ) + uuᵀ] = k diag(1, ½, ½)
    c = make_cloth([[0, 0, 0], [2, 0, 0]], [[0, 1]], k=10.0, rest_lengths=[1.0])
    K = spring_jacobian_blocks(c, c.x0)[0]
    np.testing.assert_allclose(K, np.diag([10.0, 5.0, 5.0]))
    # compressed: the transverse term is negative, and is clamped with definite=True
    xs = np.array([[0, 0, 0], [0.5, 0, 0.0]])
    assert spring_jacobian_blocks(c, xs)[0][1, 1] < 0
    assert spring_jacobian_blocks(c, xs, definite=True)[0][1, 1] == 0
    dfdx, _ = force_jacobians(c, c.x0)
    dense = dfdx.toarray()
    np.testing.assert_allclose(dense[0:3, 3:6], K)
    np.testing.assert_allclose(dense[0:3, 0:3], -K)


def test_energy_is_the_potential_of_the_force():
    rng = np.random.default_rng(4)
    c = grid(3, 3, k=70.0, k_d=0.0)
    x = c.x0 + 0.05 * rng.standard_normal(c.x0.shape)
    v = np.zeros_like(x)
    eps = 1e-6
    g = np.zeros(x.size)
    for a in range(x.size):
        e = np.zeros(x.size)
        e[a] = eps
        g[a] = (energy(c, (x.ravel() + e).reshape(-1, 3), v).total
                - energy(c, (x.ravel() - e).reshape(-1, 3), v).total) / (2 * eps)
    np.testing.assert_allclose(-g, total_force(c, x, v).ravel(), atol=1e-5)


@pytest.mark.parametrize("kwargs, match", [
    ({"k": -1.0}, "`k`"),
    ({"k_bend": -5.0}, "k_bend"),
    ({"mass": 0.0}, "mass"),
    ({"pinned": [0, 99]}, "pinned"),
    ({"pinned": [-1]}, "pinned"),
    ({"pinned": [[0, 7]]}, "pinned"),
    ({"size": -1.0}, "size"),
    ({"pinned": "left side"}, "pinned"),
])
def test_bad_model_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        grid(4, 5, **kwargs)


def test_bad_model_input_types_and_shapes():
    with pytest.raises(ValueError, match="`m`"):
        grid(1, 5)
    with pytest.raises(TypeError, match="`n`"):
        grid(3, 2.5)
    with pytest.raises(ValueError, match="same particle pair"):
        make_cloth(np.eye(3), [[0, 1], [1, 0]])
    with pytest.raises(ValueError, match="itself"):
        make_cloth(np.eye(3), [[1, 1]])
    with pytest.raises(ValueError, match="`k`"):
        make_cloth(np.eye(3), [[0, 1]], k=-3.0)
    with pytest.raises(ValueError, match="x"):
        spring_forces(grid(3, 3), np.zeros((4, 3)))
    with pytest.raises(TypeError, match="cloth"):
        spring_forces("cloth", np.zeros((4, 3)))
