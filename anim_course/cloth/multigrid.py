"""Preconditioners for the large-step implicit system: block Jacobi and geometric multigrid.

With a realistic cloth (cotton: about 0.2 kg/m²) the implicit matrix
A = M − h²∂f/∂x − h∂f/∂v is dominated by h²·stiffness: the masses on its diagonal are
10⁵ times smaller than the spring terms, and its condition number grows to 10⁶–10⁷. Conjugate
gradients with the 3×3 block-Jacobi preconditioner of Baraff and Witkin then needs hundreds
of iterations, more for finer cloth. The low-energy error that CG removes so slowly is
*smooth* over the sheet: a multigrid V-cycle removes it on coarser grids.

:class:`GridMultigrid` is one symmetric V(1, 1)-cycle on Provot's m × n grid, used as the
preconditioner P⁻¹ of the modified conjugate gradients (so the method, the system and the
constraint filter stay those of the lecture). Everything that depends only on the grid is
built once per cloth: the bilinear interpolation P from each grid to the next finer one and
the linear map that takes the 3×3 blocks of a matrix to the blocks of its Galerkin coarse
matrix Pᵀ A P (the sparsity pattern never changes, so this is one sparse product per
level and step). Per step: the coarse matrices, the inverses of their 3×3 diagonal blocks
(the smoother is damped block Jacobi) and a banded Cholesky factor of the coarsest one,
which is solved exactly (numbered row by row, a grid of n points a side has a band of about
6n + 5 entries).

References
----------
W. L. Briggs, V. E. Henson and S. F. McCormick, *A Multigrid Tutorial*, 2nd ed., SIAM 2000.
R. Tamstorf, T. Jones and S. F. McCormick, "Smoothed aggregation multigrid for cloth
simulation", ACM Transactions on Graphics 34(6), 2015 (multigrid as the preconditioner of
Baraff–Witkin's modified conjugate gradients).
D. Baraff and A. Witkin, "Large steps in cloth simulation", SIGGRAPH 1998, 43–54 (the
block-diagonal preconditioner).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ._core import block_pattern
from .model import Cloth

__all__ = ["block_jacobi_inverse", "BlockJacobi", "BlockCSR", "GridMultigrid"]


def block_jacobi_inverse(diag):
    """Inverses of symmetric 3×3 blocks, by cofactors.

    Parameters
    ----------
    diag : ndarray, shape (N, 9)
        Row-major symmetric 3×3 blocks.

    Returns
    -------
    ndarray, shape (N, 9)
        Their inverses, row-major.

    Examples
    --------
    >>> B = np.array([[2.0, 0, 0, 0, 3.0, 1.0, 0, 1.0, 4.0]])
    >>> bool(np.allclose(block_jacobi_inverse(B).reshape(3, 3) @ B.reshape(3, 3), np.eye(3)))
    True
    """
    a, b, c, d, e, f = (diag[:, 0], diag[:, 1], diag[:, 2], diag[:, 4], diag[:, 5],
                        diag[:, 8])
    A0 = d * f - e * e                       # cofactors of [[a b c] [b d e] [c e f]]
    A1 = c * e - b * f
    A2 = b * e - c * d
    r = 1.0 / (a * A0 + b * A1 + c * A2)
    inv = np.empty_like(diag)
    inv[:, 0] = A0 * r
    inv[:, 1] = inv[:, 3] = A1 * r
    inv[:, 2] = inv[:, 6] = A2 * r
    inv[:, 4] = (a * f - c * c) * r
    inv[:, 5] = inv[:, 7] = (b * c - a * e) * r
    inv[:, 8] = (a * d - b * b) * r
    return inv


class BlockCSR:
    """A matrix of 3×3 blocks in a fixed pattern, multiplied in CSR form.

    scipy multiplies a CSR matrix about twice as fast as the same BSR matrix with 3×3
    blocks; the blocks are written into the CSR data through a permutation computed once.

    Parameters
    ----------
    indices, indptr : ndarray of int
        The block pattern (BSR ``indices`` and ``indptr``).
    """

    def __init__(self, indices, indptr, dtype=np.float64):
        nb, n = indices.size, indptr.size - 1
        label = sp.bsr_matrix((np.arange(1.0, 9 * nb + 1).reshape(nb, 3, 3), indices, indptr),
                              shape=(3 * n, 3 * n)).tocsr()
        label.sort_indices()
        self.perm = label.data.astype(np.int64) - 1
        self.matrix = sp.csr_matrix((np.zeros(9 * nb, dtype=dtype), label.indices,
                                     label.indptr), shape=label.shape)

    def set_blocks(self, blocks):
        """Write the blocks (nb, 9) or (nb, 3, 3), in BSR order."""
        self.matrix.data[...] = np.take(blocks.reshape(-1), self.perm)
        return self

    def __matmul__(self, x):
        return self.matrix @ x


def _diagonal_pattern(n, dtype=np.float64):
    """A block-diagonal :class:`BlockCSR` of n 3×3 blocks (refilled each step)."""
    return BlockCSR(np.arange(n, dtype=np.int32), np.arange(n + 1, dtype=np.int32), dtype)


def _block_diagonal(inv, dtype=np.float64):
    n = inv.shape[0]
    return sp.bsr_matrix((inv.reshape(n, 3, 3).astype(dtype), np.arange(n), np.arange(n + 1)),
                         shape=(3 * n, 3 * n)).tocsr()


class BlockJacobi:
    """Baraff and Witkin's preconditioner: the inverse 3×3 diagonal blocks of A.

    Parameters
    ----------
    diag : ndarray, shape (N, 9)
        The diagonal blocks of A, row-major.

    Examples
    --------
    >>> P = BlockJacobi(np.tile([2.0, 0, 0, 0, 2.0, 0, 0, 0, 2.0], (2, 1)))
    >>> P(np.ones(6)).tolist()
    [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    """

    def __init__(self, diag):
        self.matrix = _block_diagonal(block_jacobi_inverse(diag))

    def __call__(self, r):
        return self.matrix @ r


def _interpolation_1d(nf):
    """Linear interpolation from every other point of a line of ``nf`` points, (nf, nc)."""
    nc = nf // 2 + 1
    i = np.arange(nf)
    lo = np.minimum(i // 2, nc - 1)
    hi = np.minimum(lo + 1, nc - 1)
    odd = (i % 2 == 1) & (hi != lo)
    rows = np.concatenate([i, i[odd]])
    cols = np.concatenate([lo, hi[odd]])
    vals = np.concatenate([np.where(odd, 0.5, 1.0), np.full(odd.sum(), 0.5)])
    return sp.csr_matrix((vals, (rows, cols)), shape=(nf, nc))


class _Level:
    """One coarse grid: interpolation, Galerkin block map, BSR matrix and smoother."""

    def __init__(self, P, fine_indices, fine_indptr, dtype):
        # (3 N_fine, 3 N_coarse): the scalar weight per node pair, the same for x, y and z
        self.P = sp.kron(P, sp.identity(3), format="csr").astype(dtype)
        self.R = self.P.T.tocsr()                            # restriction Pᵀ
        nf, nc = P.shape
        # every fine block (i, j) adds P[i, I] P[j, J] × block to the coarse block (I, J)
        rows = np.repeat(np.arange(nf), np.diff(fine_indptr))
        cols = fine_indices
        coo = P.tocoo()
        par = [[] for _ in range(nf)]
        for r, cc, w in zip(coo.row, coo.col, coo.data):   # once per cloth, ≤ 4 parents
            par[r].append((cc, w))
        width = max(len(p) for p in par)
        pidx = np.zeros((nf, width), dtype=np.int64)
        pw = np.zeros((nf, width))
        for r, p in enumerate(par):
            for a, (cc, w) in enumerate(p):
                pidx[r, a], pw[r, a] = cc, w
        blk = np.arange(rows.size)
        I = pidx[rows][:, :, None]
        J = pidx[cols][:, None, :]
        W = pw[rows][:, :, None] * pw[cols][:, None, :]
        keep = W != 0
        key = (I * nc + J)[keep]
        src = np.broadcast_to(blk[:, None, None], W.shape)[keep]
        ukeys, target = np.unique(key, return_inverse=True)
        self.T = sp.csr_matrix((W[keep], (target, src)), shape=(ukeys.size, rows.size))
        crow, ccol = ukeys // nc, ukeys % nc
        self.indices = ccol.astype(np.int32)
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(crow, minlength=nc))]
                                     ).astype(np.int32)
        self.diag_pos = np.flatnonzero(crow == ccol)
        self.n = nc
        self.A = BlockCSR(self.indices, self.indptr, dtype)
        self.D = _diagonal_pattern(nc, dtype)                 # the smoother's blocks


class GridMultigrid:
    """Geometric multigrid V(1, 1)-cycle on a grid cloth, as a preconditioner P⁻¹ r.

    Built once per cloth (:meth:`for_cloth` caches it); :meth:`update` takes the current
    system matrix each step, and calling the object applies one V-cycle.

    Parameters
    ----------
    cloth : Cloth
        A grid cloth (made by :func:`~anim_course.cloth.model.grid`).
    coarsest : int, optional
        Coarsen until the grid has at most this many points per side; that grid is
        solved exactly (a banded Cholesky factor, LAPACK's pbtrf, refactored each step).
        The smooth error of a draped sheet is corrected better by a larger coarsest grid:
        cotton sheet, 32 × 32, 11 CG iterations with 9 against 16 with 5.
    omega : float, optional
        Damping of the block-Jacobi smoother.
    dtype : numpy dtype, optional
        Precision of the V-cycle's arithmetic (single precision halves the memory
        traffic of its matrix products; the conjugate gradients stay in double).

    Raises
    ------
    ValueError
        If the cloth is not a grid.

    References
    ----------
    W. L. Briggs, V. E. Henson and S. F. McCormick, *A Multigrid Tutorial*, SIAM 2000.
    R. Tamstorf, T. Jones and S. F. McCormick, "Smoothed aggregation multigrid for cloth
    simulation", ACM Transactions on Graphics 34(6), 2015.

    Examples
    --------
    >>> from anim_course.cloth import grid, implicit_system
    >>> c = grid(17, 17, pinned="top corners")
    >>> A, b = implicit_system(c, c.x0, np.zeros_like(c.x0), 1 / 30)
    >>> mg = GridMultigrid.for_cloth(c).update(A)
    >>> [level.n for level in mg.levels], mg(b).shape
    ([81], (867,))
    """

    def __init__(self, cloth: Cloth, *, coarsest=9, omega=0.8, dtype=np.float32):
        if not isinstance(cloth, Cloth) or cloth.shape is None or max(cloth.shape) <= coarsest:
            raise ValueError("`cloth` must be a grid cloth (made by `grid`) with more than "
                             f"{coarsest} particles on a side for multigrid")
        self.omega = float(omega)
        self.dtype = np.dtype(dtype)
        self._band = None                    # where the coarsest matrix goes in its band
        self.pinned = cloth.pinned
        free = cloth.free.astype(float)
        pat = block_pattern(cloth)
        indices, indptr = pat.indices, pat.indptr
        self.fine_diag = pat.pos_diag
        self.fine = BlockCSR(indices, indptr, self.dtype)
        self.fine_D = _diagonal_pattern(cloth.n_particles, self.dtype)
        self.levels = []
        m, n = cloth.shape
        while max(m, n) > coarsest:
            Pm, Pn = _interpolation_1d(m), _interpolation_1d(n)
            P = sp.kron(Pm, Pn, format="csr")
            P = sp.diags(free) @ P           # pinned nodes take no coarse correction
            level = _Level(P, indices, indptr, self.dtype)
            self.levels.append(level)
            indices, indptr = level.indices, level.indptr
            m, n = Pm.shape[1], Pn.shape[1]
            free = np.ones(P.shape[1])

    @classmethod
    def for_cloth(cls, cloth: Cloth):
        """The cloth's multigrid hierarchy, built on first use and cached.

        Coarsening stops at 9 points a side for sheets of up to 33 particles a side, at
        17 up to 65 and at 33 beyond (so 32, 64 and 128 cells are coarsened twice). An
        exact solve on more of the smooth error pays for its factorisation there (cotton
        sheet, 64 × 64 cells: 14 CG iterations instead of 19 with 9 × 9, about 12 % less
        time per step; 128 × 128: 15 instead of 25 with 17 × 17, about 30 % less).

        Parameters
        ----------
        cloth : Cloth
            A grid cloth.

        Returns
        -------
        GridMultigrid
        """
        mg = cloth._cache.get("multigrid")
        if mg is None:
            side = max(cloth.shape or (0,))
            coarsest = 9 if side <= 33 else 17 if side <= 65 else 33
            mg = cloth._cache["multigrid"] = cls(cloth, coarsest=coarsest)
        return mg

    def update(self, A, *, fine=None):
        """Set the fine matrix: coarse matrices, smoothers and the coarsest factor.

        Parameters
        ----------
        A : scipy.sparse.bsr_matrix
            The implicit system matrix, in the cloth's block pattern.
        fine : scipy.sparse.csr_matrix, optional
            The same matrix in CSR form, if the caller has it (used for the products).

        Returns
        -------
        GridMultigrid
            Itself.
        """
        data = A.data.reshape(-1, 9)
        own = self.fine.matrix
        if fine is None or fine.nnz != own.nnz:
            self.fine.set_blocks(data)
        elif self.dtype != np.float64:
            own.data[...] = fine.data            # the same CSR layout: a cast, no gather
        else:
            own = fine
        self.fine_matrix = own
        self.smoothers = [self.fine_D.set_blocks(block_jacobi_inverse(data[self.fine_diag]))
                          .matrix]
        for level in self.levels:
            data = level.T @ data                # Galerkin: blocks of Pᵀ A P
            level.A.set_blocks(data)
            self.smoothers.append(
                level.D.set_blocks(block_jacobi_inverse(data[level.diag_pos])).matrix)
        self.coarse = sla.cholesky_banded(self._banded(self.levels[-1].A.matrix),
                                          check_finite=False)
        return self

    def _banded(self, C):
        """The upper band of the coarsest matrix C (CSR, fixed pattern), as LAPACK stores it."""
        if self._band is None:
            coo = C.tocoo()
            upper = coo.col >= coo.row
            u = int((coo.col - coo.row).max())
            self._band = (u, upper, (u + coo.row[upper] - coo.col[upper], coo.col[upper]))
        u, upper, where = self._band
        ab = np.zeros((u + 1, C.shape[0]))
        ab[where] = C.data[upper]           # CSR data is in row-major (COO) order
        return ab

    def _vcycle(self, depth, b):
        if depth == len(self.levels):
            return sla.cho_solve_banded((self.coarse, False), b.astype(np.float64),
                                        check_finite=False).astype(self.dtype)
        A = self.fine_matrix if depth == 0 else self.levels[depth - 1].A.matrix
        D, w = self.smoothers[depth], self.omega
        fine = depth == 0
        x = D @ b
        x *= w                                   # pre-smoothing (damped block Jacobi)
        if fine:
            x.reshape(-1, 3)[self.pinned] = 0.0
        r = b - A @ x
        level = self.levels[depth]
        x += level.P @ self._vcycle(depth + 1, level.R @ r)   # restrict, solve, correct
        r = b - A @ x
        x += w * (D @ r)                         # post-smoothing
        if fine:
            x.reshape(-1, 3)[self.pinned] = 0.0
        return x

    def __call__(self, r):
        """One V(1, 1)-cycle: an approximation of A⁻¹ r (pinned entries zero).

        Parameters
        ----------
        r : ndarray, shape (3N,)
            A filtered residual.

        Returns
        -------
        ndarray, shape (3N,)
        """
        return self._vcycle(0, r.astype(self.dtype)).astype(np.float64)
