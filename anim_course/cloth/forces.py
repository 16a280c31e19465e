"""Forces on the cloth and their Jacobians ∂f/∂x, ∂f/∂v (sparse, 3×3 blocks).

Lecture 14: the Hooke spring force (线弹性弹簧)

    f_ij = k_ij (|x_j − x_i| − l⁰_ij) (x_j − x_i) / |x_j − x_i|        (force on i)

summed over the springs E at each particle, f_i = Σ_(i,j)∈E f_ij, plus gravity m_i g,
spring damping k_d ((v_j − v_i)·u) u along each spring and air drag −c v_i.

The Jacobians are 3N × 3N matrices of 3×3 blocks, non-zero only on the diagonal and
where particles i and j share a spring (notes: "只有当质点 i 和质点 j 之间有弹簧连接时
非零（对角线上也非零）"). With d = x_j − x_i, l = |d|, u = d / l, the block of one spring is

    K_ij = ∂f_i/∂x_j = k_ij [ (1 − l⁰/l) (I − u uᵀ) + u uᵀ ],

symmetric, with ∂f_i/∂x_i = −Σ_j K_ij. Its damping counterpart is ∂f_i/∂v_j = k_d u uᵀ.
Everything is assembled vectorised from per-spring blocks into a precomputed block
sparsity pattern (BSR, blocksize 3): per step only the data array is refilled.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .._checks import as_array
from .model import Cloth

__all__ = [
    "spring_force",
    "spring_forces",
    "total_force",
    "spring_jacobian_blocks",
    "force_jacobians",
    "strain",
    "energy",
]

_I3 = np.eye(3)


def _check_state(cloth: Cloth, x, name="x"):
    if not isinstance(cloth, Cloth):
        raise TypeError(f"`cloth` must be a Cloth (from `grid` or `make_cloth`), got "
                        f"{type(cloth).__name__}")
    if (isinstance(x, np.ndarray) and x.dtype == np.float64
            and x.shape == (cloth.n_particles, 3) and np.isfinite(x).all()):
        return x
    return as_array(x, name, shape=(cloth.n_particles, 3))


def spring_force(xi, xj, k, l0):
    """Hooke force of a spring on particle i: f_ij = k (|x_j − x_i| − l⁰)(x_j − x_i)/|x_j − x_i|.

    Vectorised over leading axes (several springs at once).

    Parameters
    ----------
    xi, xj : array_like, shape (..., 3)
        End points (the force acts on the particle at ``xi``).
    k, l0 : float or array_like
        Stiffness and rest length.

    Returns
    -------
    ndarray, shape (..., 3)
        The force on i (the force on j is its negative).

    Raises
    ------
    ValueError
        If the two ends coincide (the direction is undefined).

    Examples
    --------
    >>> spring_force([0, 0, 0], [2, 0, 0], k=10.0, l0=1.0)
    array([10.,  0.,  0.])
    """
    xi = np.asarray(xi, dtype=float)
    xj = np.asarray(xj, dtype=float)
    d = xj - xi
    length = np.linalg.norm(d, axis=-1)
    if np.any(length == 0):
        raise ValueError("`xi` and `xj` coincide: the spring direction is undefined")
    k = np.asarray(k, dtype=float)
    l0 = np.asarray(l0, dtype=float)
    # lecture 14: f_ij = k_ij (|x_j − x_i| − l⁰_ij) (x_j − x_i) / |x_j − x_i|
    return (k * (length - l0) / length)[..., None] * d


def _diff(cloth: Cloth, x):
    """x_j − x_i for every spring, shape (E, 3).

    A product with the cached E × N difference matrix (−1 at i, +1 at j in each row):
    bit for bit the same as gathering both ends, about three times faster."""
    D = cloth._cache.get("difference")
    if D is None:
        D = (-_incidence(cloth)[0].T).tocsr()
        cloth._cache["difference"] = D
    return D @ x


def _lengths(cloth: Cloth, x):
    """|x_j − x_i| for every spring, shape (E,)."""
    d = _diff(cloth, x)
    return np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2 + d[:, 2] ** 2)


def _geometry(cloth: Cloth, x):
    """d = x_j − x_i, l = |d|, u = d / l per spring (a zero-length spring gets u = 0)."""
    d = _diff(cloth, x)
    length = np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2 + d[:, 2] ** 2)
    safe = np.where(length > 0, length, 1.0)
    u = d * (1.0 / safe)[:, None]
    return d, length, u


def _incidence(cloth: Cloth):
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


def _scatter(cloth: Cloth, w):
    """Σ over springs: +w on particle i, −w on particle j, shape (N, 3).

    A sparse incidence-matrix product (the vectorised form of np.add.at)."""
    return _incidence(cloth)[0] @ w


def spring_forces(cloth: Cloth, x, v=None):
    """Spring forces (Hooke + spring damping) summed at each particle, shape (N, 3).

    Implements f_i = Σ_(i,j)∈E k_ij (|x_j − x_i| − l⁰_ij)(x_j − x_i)/|x_j − x_i|, plus,
    when ``v`` is given, the damping k_d ((v_j − v_i)·u) u. No Python loop over springs:
    per-spring forces are summed per particle with ``np.bincount``.

    Examples
    --------
    >>> from anim_course.cloth import make_cloth
    >>> c = make_cloth([[0, 0, 0], [1, 0, 0]], [[0, 1]], k=10.0)
    >>> spring_forces(c, [[0, 0, 0], [1.5, 0, 0]])
    array([[ 5.,  0.,  0.],
           [-5.,  0.,  0.]])
    """
    x = _check_state(cloth, x)
    d = _diff(cloth, x)
    if v is not None:
        v = _check_state(cloth, v, "v")
        dv = _diff(cloth, v)
    length = np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2 + d[:, 2] ** 2)
    inv = 1.0 / np.where(length > 0, length, np.inf)
    # lecture 14, Hooke: f_ij = k_ij (|x_j − x_i| − l⁰_ij) (x_j − x_i)/|x_j − x_i|
    mag = cloth.k * (length - cloth.rest_lengths)
    if v is not None:
        # spring damping along the spring: k_d ((v_j − v_i) · u),  u = d / l
        mag += cloth.damping * (dv[:, 0] * d[:, 0] + dv[:, 1] * d[:, 1] + dv[:, 2] * d[:, 2]) * inv
    mag *= inv
    w = d * mag[:, None]                   # f_ij on i, one row per spring
    return _scatter(cloth, w)


def total_force(cloth: Cloth, x, v):
    """The total force f_i on every particle: springs + damping + gravity + air drag.

    f_i = Σ_(i,j)∈E f_ij + m_i g − c v_i (the pinned particles are included; the
    integrators ignore it there).

    Examples
    --------
    >>> from anim_course.cloth import make_cloth
    >>> c = make_cloth([[0, 0, 0], [1, 0, 0]], [[0, 1]], k=10.0, mass=2.0)
    >>> total_force(c, c.x0, [[0, 0, 0], [0, 0, 0]])[0]
    array([  0.  ,   0.  , -19.62])
    """
    x = _check_state(cloth, x)
    v = _check_state(cloth, v, "v")
    f = spring_forces(cloth, x, v)
    weight = cloth._cache.get("weight")
    if weight is None:
        weight = cloth._cache["weight"] = cloth.mass[:, None] * cloth.gravity
    f += weight
    if cloth.drag:
        f -= cloth.drag * v
    return f


def spring_jacobian_blocks(cloth: Cloth, x, *, definite=False, geometry=None):
    """The 3×3 block K_ij = ∂f_i/∂x_j of every spring, shape (E, 3, 3).

    K_ij = k_ij [ (1 − l⁰/l)(I − u uᵀ) + u uᵀ ]; the other blocks of a spring are
    ∂f_j/∂x_i = K_ij and ∂f_i/∂x_i = ∂f_j/∂x_j = −K_ij.

    Parameters
    ----------
    definite : bool, optional
        Clamp the transverse factor (1 − l⁰/l) at 0 for compressed springs (l < l⁰), so
        that −∂f/∂x is positive semi-definite and the implicit system stays symmetric
        positive definite (the usual treatment of buckling in Baraff–Witkin style
        solvers). The exact Jacobian is the default.

    Examples
    --------
    >>> from anim_course.cloth import make_cloth
    >>> c = make_cloth([[0, 0, 0], [1, 0, 0]], [[0, 1]], k=10.0, rest_lengths=[0.5])
    >>> spring_jacobian_blocks(c, c.x0)[0]
    array([[10.,  0.,  0.],
           [ 0.,  5.,  0.],
           [ 0.,  0.,  5.]])
    """
    x = _check_state(cloth, x)
    _, length, u = geometry if geometry is not None else _geometry(cloth, x)
    safe = np.where(length > 0, length, np.inf)
    c = 1.0 - cloth.rest_lengths / safe          # transverse factor 1 − l⁰/l
    if definite:
        c = np.maximum(c, 0.0)
    uu = u[:, :, None] * u[:, None, :]
    return cloth.k[:, None, None] * (c[:, None, None] * (_I3 - uu) + uu)


def _pattern(cloth: Cloth) -> dict:
    """Block sparsity pattern of the Jacobians, computed once per cloth and cached.

    Blocks: the N diagonal blocks and, for every spring, (i, j) and (j, i). Returns the
    BSR ``indices``/``indptr`` and, for each block source, its position in BSR order.
    """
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
    pat = {
        "indices": cols[order].astype(np.int32),
        "indptr": indptr.astype(np.int32),
        "pos_diag": pos[:n],
        "pos_ij": pos[n:n + e],
        "pos_ji": pos[n + e:],
        "n_blocks": order.size,
        "order": order,
    }
    cloth._cache["pattern"] = pat
    return pat


def _block_sum(cloth: Cloth, blocks):
    """Σ of per-spring 3×3 blocks onto both end particles' diagonal, shape (N, 3, 3)."""
    return (_incidence(cloth)[1] @ blocks.reshape(-1, 9)).reshape(-1, 3, 3)


def _assemble(cloth: Cloth, off_blocks, diag_blocks, out=None):
    """A BSR matrix with ``off_blocks`` at (i, j) and (j, i) and ``diag_blocks`` on the diagonal."""
    pat = _pattern(cloth)
    data = np.empty((pat["n_blocks"], 3, 3)) if out is None else out.data
    data[pat["pos_diag"]] = diag_blocks
    data[pat["pos_ij"]] = off_blocks
    data[pat["pos_ji"]] = off_blocks.transpose(0, 2, 1)
    if out is not None:
        return out
    n3 = 3 * cloth.n_particles
    return sp.bsr_matrix((data, pat["indices"], pat["indptr"]), shape=(n3, n3))


def force_jacobians(cloth: Cloth, x, v=None, *, definite=False):
    """The Jacobians ∂f/∂x and ∂f/∂v as scipy.sparse BSR matrices of 3×3 blocks.

    Parameters
    ----------
    cloth : Cloth
    x : array_like, shape (N, 3)
        Positions.
    v : array_like, shape (N, 3), optional
        Velocities (unused: the damping force is linear in v; accepted for symmetry).
    definite : bool, optional
        See :func:`spring_jacobian_blocks`.

    Returns
    -------
    dfdx, dfdv : scipy.sparse.bsr_matrix, shape (3N, 3N)
        ∂f/∂x of the elastic (Hooke) forces, and ∂f/∂v of spring damping and air drag.
        Both are symmetric with symmetric 3×3 blocks. The position derivative of the
        damping force (non-symmetric, zero when v = 0) is left out, as Baraff and
        Witkin do.

    References
    ----------
    D. Baraff and A. Witkin, "Large steps in cloth simulation", SIGGRAPH 1998, 43–54.

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(3, 3)
    >>> dfdx, dfdv = force_jacobians(c, c.x0)
    >>> dfdx.shape, dfdx.blocksize, bool(abs(dfdx - dfdx.T).max() < 1e-9)
    ((27, 27), (3, 3), True)
    """
    x = _check_state(cloth, x)
    geo = _geometry(cloth, x)
    K = spring_jacobian_blocks(cloth, x, definite=definite, geometry=geo)
    dfdx = _assemble(cloth, K, -_block_sum(cloth, K))
    u = geo[2]
    D = cloth.damping[:, None, None] * (u[:, :, None] * u[:, None, :])
    diag_v = -_block_sum(cloth, D) - cloth.drag * _I3
    dfdv = _assemble(cloth, D, diag_v)
    return dfdx, dfdv


def strain(cloth: Cloth, x):
    """Strain ratio |x_j − x_i| / l⁰ of every spring (1 = rest length), shape (E,).

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(3, 3)
    >>> float(strain(c, c.x0).max())
    1.0
    """
    x = _check_state(cloth, x)
    return _lengths(cloth, x) / cloth.rest_lengths


def energy(cloth: Cloth, x, v):
    """Kinetic, elastic and gravitational energy (J), and their total.

    E = ½ Σ m_i |v_i|² + ½ Σ k_ij (|x_j − x_i| − l⁰_ij)² − Σ m_i g·x_i.

    Examples
    --------
    >>> from anim_course.cloth import make_cloth
    >>> c = make_cloth([[0, 0, 0], [1, 0, 0]], [[0, 1]], k=10.0, gravity=(0, 0, 0))
    >>> energy(c, [[0, 0, 0], [1.5, 0, 0]], [[0, 0, 0], [1, 0, 0]])["total"]
    1.75
    """
    x = _check_state(cloth, x)
    v = _check_state(cloth, v, "v")
    length = _lengths(cloth, x)
    kinetic = 0.5 * float(np.dot(cloth.mass, np.einsum("na,na->n", v, v)))
    elastic = 0.5 * float(np.dot(cloth.k, (length - cloth.rest_lengths) ** 2))
    grav = -float(np.dot(cloth.mass, x @ cloth.gravity))
    return {"kinetic": kinetic, "elastic": elastic, "gravity": grav,
            "total": kinetic + elastic + grav}
