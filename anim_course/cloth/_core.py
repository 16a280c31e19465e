"""Helpers shared by the cloth modules: state checks, spring geometry, sparse patterns.

Everything here works on a :class:`~anim_course.cloth.model.Cloth` and caches what
depends only on its topology (incidence matrices, the block sparsity pattern of the
Jacobians) in ``cloth._cache``, so that a step only computes numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .._checks import as_array
from .model import Cloth

#: A step has blown up when a spring is longer than this many rest lengths …
BLOWUP_STRAIN = 50.0
#: … or a particle is faster than this (m/s), or any value is NaN/inf.
BLOWUP_SPEED = 500.0

I3 = np.eye(3)


def dot(a, b):
    """a · b of two 1-D arrays without BLAS (whose threads only spin on vectors this size)."""
    return float(np.einsum("i,i->", a, b))


def check_state(cloth: Cloth, x, name="x"):
    """``x`` as a finite float array of shape (N, 3) (no copy when it already is one)."""
    if not isinstance(cloth, Cloth):
        raise TypeError(f"`cloth` must be a Cloth (from `grid` or `make_cloth`), got "
                        f"{type(cloth).__name__}")
    if (isinstance(x, np.ndarray) and x.dtype == np.float64
            and x.shape == (cloth.n_particles, 3) and np.isfinite(x).all()):
        return x
    return as_array(x, name, shape=(cloth.n_particles, 3))


def incidence(cloth: Cloth):
    """Sparse N × E incidence matrices (cached): ``signed`` has +1 at i and −1 at j,
    ``unsigned`` +1 at both ends. ``signed @ w`` sums per-spring vectors w (force on i,
    its negative on j) at the particles; ``unsigned @ B`` sums per-spring blocks."""
    inc = cloth._cache.get("incidence")
    if inc is None:
        e, n = cloth.n_springs, cloth.n_particles
        rows = np.concatenate([cloth.springs[:, 0], cloth.springs[:, 1]])
        cols = np.concatenate([np.arange(e), np.arange(e)])
        signed = sp.csr_matrix((np.concatenate([np.ones(e), -np.ones(e)]), (rows, cols)),
                               shape=(n, e))
        unsigned = sp.csr_matrix((np.ones(2 * e), (rows, cols)), shape=(n, e))
        inc = (signed, unsigned)
        cloth._cache["incidence"] = inc
    return inc


def _flat_matrices(cloth: Cloth):
    """Cached scalar CSR matrices acting on flat (raveled) arrays of 3-vectors.

    ``diff`` (3E × 3N) and ``sum`` (3N × 3E) are the incidence products of
    :func:`spring_diff` and :func:`scatter` for (E, 3) / (N, 3) arrays, one row per
    coordinate (kron with I₃). ``diff_axes`` and ``sum_axes`` are the same products for
    per-spring vectors stored axis by axis, shape (3, E): row a·E + e is coordinate a of
    spring e, so each of d[0], d[1], d[2] is contiguous. One product of a scalar matrix
    with a vector (scipy's csr_matvec) is several times faster than an N × E matrix
    times an (N, 3) array (csr_matvecs). The entries of every row keep the spring order
    of :func:`incidence`, so the sums are added in the same order, bit for bit.
    """
    mats = cloth._cache.get("flat_matrices")
    if mats is None:
        e = cloth.n_springs
        signed = incidence(cloth)[0]
        total = sp.kron(signed, I3, format="csr")          # +w at i, −w at j (3N × 3E)
        diff = (-total.T).tocsr()                          # x_j − x_i (3E × 3N)
        # row a·E + e of the axis-by-axis layout is row 3e + a of the per-spring one
        axes = (3 * np.arange(e)[None, :] + np.arange(3)[:, None]).ravel()
        mats = {"diff": diff, "sum": total, "diff_axes": diff[axes], "sum_axes": total[:, axes]}
        for m in mats.values():
            m.sort_indices()
        cloth._cache["flat_matrices"] = mats
    return mats


def spring_diff(cloth: Cloth, x):
    """x_j − x_i for every spring, shape (E, 3).

    A product with the cached 3E × 3N difference matrix (−1 at i, +1 at j): bit for bit
    the same as gathering both ends, and faster."""
    return (_flat_matrices(cloth)["diff"] @ np.ravel(x)).reshape(-1, 3)


def spring_diff_axes(cloth: Cloth, x):
    """x_j − x_i for every spring stored axis by axis, shape (3, E): rows x, y, z.

    The same numbers as ``spring_diff(cloth, x).T``; each row is contiguous, so
    per-spring formulas on d[0], d[1], d[2] run at full speed."""
    return (_flat_matrices(cloth)["diff_axes"] @ np.ravel(x)).reshape(3, -1)


def norm_axes(d, out=None):
    """|d| of vectors stored axis by axis, (3, E) → (E,): √(d_x² + d_y² + d_z²)."""
    return np.sqrt(np.einsum("ae,ae->e", d, d, out=out), out=out)


def dot_axes(a, b, out=None):
    """a · b of vectors stored axis by axis, (3, E) → (E,): a_x b_x + a_y b_y + a_z b_z."""
    return np.einsum("ae,ae->e", a, b, out=out)


def workspace(cloth: Cloth):
    """Scratch arrays of one value per spring (cached), reused by every step.

    Only for values that never leave the function that fills them."""
    ws = cloth._cache.get("spring_ws")
    if ws is None:
        names = ("length", "inv", "mag", "rate", "diag_length", "diag_ratio")
        ws = cloth._cache["spring_ws"] = {name: np.empty(cloth.n_springs) for name in names}
    return ws


def weight(cloth: Cloth):
    """m_i g for every particle, shape (N, 3) (cached; do not modify)."""
    w = cloth._cache.get("weight")
    if w is None:
        w = cloth._cache["weight"] = cloth.mass[:, None] * cloth.gravity
    return w


def spring_lengths(cloth: Cloth, x):
    """|x_j − x_i| for every spring, shape (E,)."""
    return norm_axes(spring_diff_axes(cloth, x))


def spring_geometry(cloth: Cloth, x):
    """d = x_j − x_i, l = |d|, u = d / l per spring (a zero-length spring gets u = 0)."""
    d = spring_diff(cloth, x)
    length = np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2 + d[:, 2] ** 2)
    safe = np.where(length > 0, length, 1.0)
    u = d * (1.0 / safe)[:, None]
    return d, length, u


def scatter(cloth: Cloth, w):
    """Σ over springs: +w on particle i, −w on particle j, shape (N, 3).

    A sparse incidence-matrix product (the vectorised form of np.add.at)."""
    return (_flat_matrices(cloth)["sum"] @ np.ravel(w)).reshape(-1, 3)


def scatter_axes(cloth: Cloth, w):
    """:func:`scatter` of per-spring vectors stored axis by axis, w of shape (3, E)."""
    return (_flat_matrices(cloth)["sum_axes"] @ np.ravel(w)).reshape(-1, 3)


@dataclass(frozen=True)
class BlockPattern:
    """Block sparsity pattern of the 3N × 3N Jacobians (BSR, 3×3 blocks).

    Blocks: the N diagonal blocks and, for every spring, (i, j) and (j, i). ``order``
    puts the blocks, listed as [diagonal; (i, j) per spring; (j, i) per spring], into
    BSR order; ``pos_*`` are the inverse positions.
    """

    indices: np.ndarray
    indptr: np.ndarray
    pos_diag: np.ndarray
    pos_ij: np.ndarray
    pos_ji: np.ndarray
    order: np.ndarray

    @property
    def n_blocks(self) -> int:
        return int(self.order.size)


def block_pattern(cloth: Cloth) -> BlockPattern:
    """The :class:`BlockPattern` of a cloth, computed once and cached."""
    pat = cloth._cache.get("pattern")
    if pat is not None:
        return pat
    n, e = cloth.n_particles, cloth.n_springs
    i, j = cloth.springs[:, 0], cloth.springs[:, 1]
    rows = np.concatenate([np.arange(n), i, j])
    cols = np.concatenate([np.arange(n), j, i])
    order = np.lexsort((cols, rows))
    pos = np.empty_like(order)
    pos[order] = np.arange(order.size)
    indptr = np.concatenate([[0], np.cumsum(np.bincount(rows, minlength=n))])
    pat = BlockPattern(indices=cols[order].astype(np.int32), indptr=indptr.astype(np.int32),
                       pos_diag=pos[:n], pos_ij=pos[n:n + e], pos_ji=pos[n + e:], order=order)
    cloth._cache["pattern"] = pat
    return pat


def block_sum(cloth: Cloth, blocks):
    """Σ of per-spring 3×3 blocks onto both end particles' diagonal, shape (N, 3, 3)."""
    return (incidence(cloth)[1] @ blocks.reshape(-1, 9)).reshape(-1, 3, 3)


def assemble(cloth: Cloth, off_blocks, diag_blocks):
    """A BSR matrix with ``off_blocks`` at (i, j) and (j, i) and ``diag_blocks`` on the diagonal."""
    pat = block_pattern(cloth)
    data = np.empty((pat.n_blocks, 3, 3))
    data[pat.pos_diag] = diag_blocks
    data[pat.pos_ij] = off_blocks
    data[pat.pos_ji] = off_blocks.transpose(0, 2, 1)
    n3 = 3 * cloth.n_particles
    return sp.bsr_matrix((data, pat.indices, pat.indptr), shape=(n3, n3))


def _diagnostics(cloth, x, v):
    """Spring lengths, squared speeds, largest strain, largest speed² and m g·x sum.

    Any NaN or inf in x or v makes one of the last three non-finite (x enters x·g, with
    0·inf = NaN), so finiteness needs no pass of its own."""
    ws = workspace(cloth)
    length = norm_axes(spring_diff_axes(cloth, x), out=ws["diag_length"])
    v2 = np.einsum("na,na->n", v, v)
    ratio = np.divide(length, cloth.rest_lengths, out=ws["diag_ratio"])     # l / l⁰
    smax = float(ratio.max()) if cloth.n_springs else 1.0
    mgx = dot(weight(cloth).ravel(), np.ravel(x))                          # Σ m g·x
    return length, v2, smax, float(np.max(v2)), mgx


def blowup_reason(cloth, x, v, blowup_strain, blowup_speed, diag=None):
    """Why a state is unphysical ("" if it is not), and its diagnostics (or None)."""
    length, v2, smax, v2max, mgx = _diagnostics(cloth, x, v) if diag is None else diag
    if not (np.isfinite(smax) and np.isfinite(v2max) and np.isfinite(mgx)):
        return "non-finite positions or velocities", None
    if smax > blowup_strain:
        return f"a spring is stretched to {smax:.3g} rest lengths (> {blowup_strain:g})", None
    if v2max > blowup_speed ** 2:
        return (f"a particle moves at {np.sqrt(v2max):.3g} m/s (> {blowup_speed:g} m/s)",
                None)
    return "", (length, v2, smax, v2max, mgx)


def finish_step(cloth, x_old, v_old, x, v, result, blowup_strain, blowup_speed):
    """Blow-up check and diagnostics shared by both integrators (one geometry pass).

    Fills ``result`` (a :class:`~anim_course.cloth.explicit.StepResult`) in place: the new
    state, or the state before the step with status ``"unstable"`` if the step blew up;
    the largest strain and the total energy.
    """
    with np.errstate(all="ignore"):
        why, diag = blowup_reason(cloth, x, v, blowup_strain, blowup_speed)
    if why:
        result.ok = False
        result.status = "unstable"
        result.message = "the step blew up: " + why + "; the state before the step is returned"
        result.x_unstable = np.where(np.isfinite(x), x, x_old)
        x, v = x_old.copy(), v_old.copy()
        diag = _diagnostics(cloth, x, v)
    length, v2, smax, _, mgx = diag
    result.x, result.v = x, v
    result.max_strain = smax
    stretch = np.subtract(length, cloth.rest_lengths, out=workspace(cloth)["diag_ratio"])
    # E = ½ Σ m |v|² + ½ Σ k (l − l⁰)² − Σ m g·x
    result.energy = (0.5 * dot(cloth.mass, v2) + 0.5 * float(np.einsum("e,e,e->", cloth.k, stretch,
                                                                         stretch)) - mgx)
    return result
