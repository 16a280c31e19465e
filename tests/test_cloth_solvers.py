"""The implicit step's linear solve on a realistic (cotton-like) sheet: multigrid-
preconditioned CG agrees with a direct solve, and the V-cycle is a valid CG preconditioner."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from anim_course.cloth import grid, implicit_system, simulate, step_implicit
from anim_course.cloth.multigrid import GridMultigrid

H = 1 / 30


def cotton(cells):
    """0.2 kg/m² in total, k = 10⁴ N/m, k_d = 0.05, pinned at the top corners."""
    n = cells + 1
    return grid(n, n, size=1.0, mass=0.2 / n ** 2, k=1e4, k_d=0.05, pinned="top corners")


@pytest.fixture(scope="module")
def hanging():
    c = cotton(16)
    run = simulate(c, method="implicit", h=H, steps=20, tol=1e-8)
    assert run.ok and run.max_strain[-1] < 1.05          # a realistic, barely stretched sheet
    return c, run.x, run.v


def direct_dv(c, x, v):
    A, b = implicit_system(c, x, v, H)
    free = np.repeat(c.free, 3)
    dv = np.zeros_like(b)
    dv.reshape(-1, 3)[c.pinned] = -v[c.pinned]
    rhs = b - A @ dv
    lu = spla.splu(A.tocsr()[free][:, free].tocsc(), permc_spec="MMD_AT_PLUS_A",
                   diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    dv[free] = lu.solve(rhs[free])
    return dv


@pytest.mark.parametrize("tol", [1e-3, 1e-4, 1e-6])
def test_multigrid_cg_agrees_with_the_direct_solve_to_the_tolerance(hanging, tol):
    c, x, v = hanging
    ref = direct_dv(c, x, v)
    s = step_implicit(c, x, v, H, tol=tol, preconditioner="multigrid")
    err = np.linalg.norm((s.v - v).ravel() - ref) / np.linalg.norm(ref)
    assert s.ok and err <= 10 * tol
    # pinned particles stay exactly where they are (the filter is exact)
    assert np.array_equal(s.x[c.pinned], x[c.pinned])


def test_multigrid_needs_far_fewer_iterations_than_block_jacobi(hanging):
    c, x, v = hanging
    mg = step_implicit(c, x, v, H, tol=1e-4, preconditioner="multigrid")
    bj = step_implicit(c, x, v, H, tol=1e-4, preconditioner="block", max_iter=5000)
    assert bj.ok and mg.cg_iterations * 4 < bj.cg_iterations
    np.testing.assert_allclose(mg.v, bj.v, atol=1e-2 * np.abs(bj.v - v).max())


def test_galerkin_blocks_equal_the_sparse_triple_product(hanging):
    c, x, v = hanging
    A, _ = implicit_system(c, x, v, H)
    mg = GridMultigrid(c, dtype=np.float64).update(A)
    fine = A.tocsr()
    for level in mg.levels:
        P = level.P                    # (3 N_fine, 3 N_coarse): the node weights ⊗ I₃
        coarse = (P.T @ fine @ P).toarray()
        np.testing.assert_allclose(level.A.matrix.toarray(), coarse, atol=1e-12 * abs(coarse).max())
        fine = sp.csr_matrix(coarse)


def test_vcycle_is_symmetric_positive_definite_on_the_free_entries(hanging):
    c, x, v = hanging
    A, _ = implicit_system(c, x, v, H)
    mg = GridMultigrid(c, dtype=np.float64).update(A)
    rng = np.random.default_rng(0)
    free = np.repeat(c.free, 3)
    u, w = (rng.standard_normal(A.shape[0]) * free for _ in range(2))
    assert u @ mg(w) == pytest.approx(w @ mg(u), rel=1e-10)
    assert u @ mg(u) > 0 and np.all(mg(u)[~free] == 0)


def test_multigrid_needs_a_grid():
    from anim_course.cloth import make_cloth
    with pytest.raises(ValueError, match="grid cloth"):
        GridMultigrid(make_cloth(np.eye(3), [[0, 1], [1, 2]]))
    with pytest.raises(ValueError, match="more than 9"):
        GridMultigrid(grid(4, 4))


@pytest.mark.parametrize("cells, coarsest", [(32, 9), (64, 17), (128, 33)])
def test_the_hierarchy_of_a_sheet_stops_two_grids_down(cells, coarsest):
    mg = GridMultigrid.for_cloth(cotton(cells))
    assert len(mg.levels) == 2 and mg.levels[-1].n == coarsest ** 2


def test_multigrid_cg_agrees_with_the_direct_solve_on_a_fine_sheet():
    c = cotton(128)                      # coarsest grid 33 × 33, solved by banded Cholesky
    run = simulate(c, method="implicit", h=H, steps=4, tol=1e-6)
    ref = direct_dv(c, run.x, run.v)
    s = step_implicit(c, run.x, run.v, H, tol=1e-4)
    err = np.linalg.norm((s.v - run.v).ravel() - ref) / np.linalg.norm(ref)
    assert s.ok and err <= 10 * 1e-4, (s.cg_iterations, err)


def test_an_indefinite_system_is_reported_not_raised():
    # every spring at half its rest length, transverse stiffness kept: A is indefinite,
    # so the coarsest grid has no Cholesky factor
    c = cotton(32)
    x, v = 0.5 * c.x0, np.zeros_like(c.x0)
    with pytest.warns(RuntimeWarning, match="not positive definite"):
        s = step_implicit(c, x, v, H, definite=False)
    assert s.status == "cg_not_converged" and "positive definite" in s.message
    assert step_implicit(c, x, v, H).ok          # the default drops that term
