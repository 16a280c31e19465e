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

from dataclasses import dataclass

import numpy as np

from ._core import (I3, assemble, block_sum, check_state, dot, dot_axes, norm_axes,
                    scatter_axes, spring_diff_axes, spring_geometry, spring_lengths, weight,
                    workspace)
from .model import Cloth

__all__ = [
    "spring_force",
    "spring_forces",
    "total_force",
    "spring_jacobian_blocks",
    "force_jacobians",
    "strain",
    "Energy",
    "energy",
]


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

    References
    ----------
    Course notes, lecture 14 (线弹性弹簧, Hooke 定律).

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


def spring_forces(cloth: Cloth, x, *, v=None):
    """Spring forces (Hooke + spring damping) summed at each particle, shape (N, 3).

    Implements f_i = Σ_(i,j)∈E k_ij (|x_j − x_i| − l⁰_ij)(x_j − x_i)/|x_j − x_i|, plus,
    when ``v`` is given, the damping k_d ((v_j − v_i)·u) u. No Python loop over springs:
    the per-spring forces are summed per particle by one sparse incidence product.

    Parameters
    ----------
    cloth : Cloth
        The mass–spring model.
    x : array_like, shape (N, 3)
        Positions.
    v : array_like, shape (N, 3), optional
        Velocities; without them the damping term is left out.

    Returns
    -------
    ndarray, shape (N, 3)
        Σ_j f_ij at every particle (N).

    Raises
    ------
    ValueError, TypeError
        If ``x`` or ``v`` is not a finite (N, 3) array, or ``cloth`` is not a Cloth.

    References
    ----------
    Course notes, lecture 14 (Provot 的衣服模型, 每个弹簧上受到的力).

    Examples
    --------
    >>> from anim_course.cloth import make_cloth
    >>> c = make_cloth([[0, 0, 0], [1, 0, 0]], [[0, 1]], k=10.0)
    >>> spring_forces(c, [[0, 0, 0], [1.5, 0, 0]])
    array([[ 5.,  0.,  0.],
           [-5.,  0.,  0.]])
    """
    x = check_state(cloth, x)
    ws = workspace(cloth)                  # scratch arrays, one value per spring
    d = spring_diff_axes(cloth, x)         # x_j − x_i, rows d[0], d[1], d[2] (x, y, z)
    length = norm_axes(d, out=ws["length"])
    inv = ws["inv"]                        # 1 / l (0 for a zero-length spring)
    inv[:] = 0.0
    np.divide(1.0, length, out=inv, where=length > 0)
    # lecture 14, Hooke: f_ij = k_ij (|x_j − x_i| − l⁰_ij) (x_j − x_i)/|x_j − x_i|
    mag = np.subtract(length, cloth.rest_lengths, out=ws["mag"])
    mag *= cloth.k
    if v is not None:
        v = check_state(cloth, v, "v")
        dv = spring_diff_axes(cloth, v)    # v_j − v_i
        # spring damping along the spring: k_d ((v_j − v_i) · u),  u = d / l
        rate = dot_axes(dv, d, out=ws["rate"])
        rate *= cloth.k_d
        rate *= inv
        mag += rate
    mag *= inv
    d *= mag                               # f_ij on i, one column per spring
    return scatter_axes(cloth, d)


def total_force(cloth: Cloth, x, v):
    """The total force f_i on every particle: springs + damping + gravity + air drag.

    f_i = Σ_(i,j)∈E f_ij + m_i g − c v_i (the pinned particles are included; the
    integrators ignore it there).

    Parameters
    ----------
    cloth : Cloth
        The mass–spring model.
    x, v : array_like, shape (N, 3)
        Positions and velocities.

    Returns
    -------
    ndarray, shape (N, 3)
        The force f_i on every particle (N).

    Raises
    ------
    ValueError, TypeError
        If ``x`` or ``v`` is not a finite (N, 3) array.

    References
    ----------
    Course notes, lecture 14 (质点 i 上的总作用力).

    Examples
    --------
    >>> from anim_course.cloth import make_cloth
    >>> c = make_cloth([[0, 0, 0], [1, 0, 0]], [[0, 1]], k=10.0, mass=2.0)
    >>> total_force(c, c.x0, [[0, 0, 0], [0, 0, 0]])[0]
    array([  0.  ,   0.  , -19.62])
    """
    x = check_state(cloth, x)
    v = check_state(cloth, v, "v")
    f = spring_forces(cloth, x, v=v)
    f += weight(cloth)                     # m_i g
    if cloth.drag:
        f -= cloth.drag * v
    return f


def _jacobian_blocks(cloth, length, u, definite):
    safe = np.where(length > 0, length, np.inf)
    c = 1.0 - cloth.rest_lengths / safe          # transverse factor 1 − l⁰/l
    if definite:
        c = np.maximum(c, 0.0)
    uu = u[:, :, None] * u[:, None, :]
    return cloth.k[:, None, None] * (c[:, None, None] * (I3 - uu) + uu)


def spring_jacobian_blocks(cloth: Cloth, x, *, definite=False):
    """The 3×3 block K_ij = ∂f_i/∂x_j of every spring, shape (E, 3, 3).

    K_ij = k_ij [ (1 − l⁰/l)(I − u uᵀ) + u uᵀ ]; the other blocks of a spring are
    ∂f_j/∂x_i = K_ij and ∂f_i/∂x_i = ∂f_j/∂x_j = −K_ij.

    Parameters
    ----------
    cloth : Cloth
        The mass–spring model.
    x : array_like, shape (N, 3)
        Positions.
    definite : bool, optional
        Clamp the transverse factor (1 − l⁰/l) at 0 for compressed springs (l < l⁰), so
        that −∂f/∂x is positive semi-definite and the implicit system stays symmetric
        positive definite (the usual treatment of buckling in Baraff–Witkin style
        solvers). The exact Jacobian is the default.

    Returns
    -------
    ndarray, shape (E, 3, 3)
        One symmetric block per spring.

    Raises
    ------
    ValueError, TypeError
        If ``x`` is not a finite (N, 3) array.

    References
    ----------
    D. Baraff and A. Witkin, "Large steps in cloth simulation", SIGGRAPH 1998, 43–54.

    Examples
    --------
    >>> from anim_course.cloth import make_cloth
    >>> c = make_cloth([[0, 0, 0], [1, 0, 0]], [[0, 1]], k=10.0, rest_lengths=[0.5])
    >>> spring_jacobian_blocks(c, c.x0)[0]
    array([[10.,  0.,  0.],
           [ 0.,  5.,  0.],
           [ 0.,  0.,  5.]])
    """
    x = check_state(cloth, x)
    _, length, u = spring_geometry(cloth, x)
    return _jacobian_blocks(cloth, length, u, definite)


def force_jacobians(cloth: Cloth, x, *, definite=False):
    """The Jacobians ∂f/∂x and ∂f/∂v as scipy.sparse BSR matrices of 3×3 blocks.

    Parameters
    ----------
    cloth : Cloth
        The mass–spring model.
    x : array_like, shape (N, 3)
        Positions (∂f/∂v does not depend on the velocities: the damping is linear in v).
    definite : bool, optional
        See :func:`spring_jacobian_blocks`.

    Returns
    -------
    dfdx, dfdv : scipy.sparse.bsr_matrix, shape (3N, 3N)
        ∂f/∂x of the elastic (Hooke) forces, and ∂f/∂v of spring damping and air drag.
        Both are symmetric with symmetric 3×3 blocks. The position derivative of the
        damping force (non-symmetric, zero when v = 0) is left out, as Baraff and
        Witkin do.

    Raises
    ------
    ValueError, TypeError
        If ``x`` is not a finite (N, 3) array.

    References
    ----------
    D. Baraff and A. Witkin, "Large steps in cloth simulation", SIGGRAPH 1998, 43–54.
    Course notes, lecture 14 (两个 Jacobian 矩阵 ∂f/∂x 和 ∂f/∂v).

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(3, 3)
    >>> dfdx, dfdv = force_jacobians(c, c.x0)
    >>> dfdx.shape, dfdx.blocksize, bool(abs(dfdx - dfdx.T).max() < 1e-9)
    ((27, 27), (3, 3), True)
    """
    x = check_state(cloth, x)
    _, length, u = spring_geometry(cloth, x)
    K = _jacobian_blocks(cloth, length, u, definite)
    dfdx = assemble(cloth, K, -block_sum(cloth, K))
    D = cloth.k_d[:, None, None] * (u[:, :, None] * u[:, None, :])
    diag_v = -block_sum(cloth, D) - cloth.drag * I3
    dfdv = assemble(cloth, D, diag_v)
    return dfdx, dfdv


def strain(cloth: Cloth, x):
    """Strain ratio |x_j − x_i| / l⁰ of every spring (1 = rest length), shape (E,).

    Parameters
    ----------
    cloth : Cloth
        The mass–spring model.
    x : array_like, shape (N, 3)
        Positions.

    Returns
    -------
    ndarray, shape (E,)
        Length over rest length, per spring.

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(3, 3)
    >>> float(strain(c, c.x0).max())
    1.0
    """
    x = check_state(cloth, x)
    return spring_lengths(cloth, x) / cloth.rest_lengths


@dataclass(frozen=True)
class Energy:
    """The energy of a cloth state, in joules.

    Attributes
    ----------
    kinetic : float
        ½ Σ m_i |v_i|².
    elastic : float
        ½ Σ k_ij (|x_j − x_i| − l⁰_ij)².
    gravity : float
        −Σ m_i g·x_i.
    total : float
        Their sum.
    """

    kinetic: float
    elastic: float
    gravity: float

    @property
    def total(self) -> float:
        """Kinetic + elastic + gravitational energy."""
        return self.kinetic + self.elastic + self.gravity


def energy(cloth: Cloth, x, v):
    """Kinetic, elastic and gravitational energy of a state, and their total.

    E = ½ Σ m_i |v_i|² + ½ Σ k_ij (|x_j − x_i| − l⁰_ij)² − Σ m_i g·x_i.

    Parameters
    ----------
    cloth : Cloth
        The mass–spring model.
    x, v : array_like, shape (N, 3)
        Positions and velocities.

    Returns
    -------
    Energy

    Examples
    --------
    >>> from anim_course.cloth import make_cloth
    >>> c = make_cloth([[0, 0, 0], [1, 0, 0]], [[0, 1]], k=10.0, gravity=(0, 0, 0))
    >>> energy(c, [[0, 0, 0], [1.5, 0, 0]], [[0, 0, 0], [1, 0, 0]]).total
    1.75
    """
    x = check_state(cloth, x)
    v = check_state(cloth, v, "v")
    length = spring_lengths(cloth, x)
    kinetic = 0.5 * float(np.einsum("n,na,na->", cloth.mass, v, v))
    elastic = 0.5 * dot(cloth.k, (length - cloth.rest_lengths) ** 2)
    grav = -float(np.einsum("n,na,a->", cloth.mass, x, cloth.gravity))
    return Energy(kinetic=kinetic, elastic=elastic, gravity=grav)
