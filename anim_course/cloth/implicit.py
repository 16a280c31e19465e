"""Baraff–Witkin large-step implicit Euler for the cloth (大步长隐式方法).

Lecture 14. Implicit Euler evaluates the force at the end of the step,

    Δv = v^{t+h} − v^t = h M⁻¹ f^{t+h},        Δx = x^{t+h} − x^t = h v^{t+h}      (公式1)

and linearises it with a first-order Taylor expansion,

    f^{t+h} ≈ f^t + ∂f/∂x Δx + ∂f/∂v Δv,     Δx = h (v^t + Δv),

which, multiplied by M, gives one sparse linear system per step:

    (M − h² ∂f/∂x − h ∂f/∂v) Δv = h f^t + h² (∂f/∂x) v^t.

M is block diagonal (3×3 blocks m_i I); both Jacobians are sparse with symmetric 3×3
blocks, non-zero on the diagonal and where two particles share a spring; so the system
matrix is sparse, symmetric and (with the compressed springs' transverse term dropped)
positive definite, and it is solved by conjugate gradients (共轭梯度法).

Pinned particles are handled as in Baraff and Witkin's modified preconditioned conjugate
gradient: their velocity change is prescribed (Δv_i = z_i = −v_i, so they stay put) and a
filter zeroes the constrained components of every residual and search direction, which
solves the system exactly on the free particles.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from dataclasses import dataclass

from .._checks import check_choice, check_int, check_positive, check_scalar, report
from ._core import (BLOWUP_SPEED, BLOWUP_STRAIN, block_pattern, check_state, dot, finish_step,
                    incidence, spring_diff, spring_geometry)
from .explicit import StepResult, apply_limit_and_contacts
from .model import Cloth
from .multigrid import BlockCSR, BlockJacobi, GridMultigrid

__all__ = ["CGResult", "implicit_system", "modified_pcg", "step_implicit"]


def _workspace(cloth: Cloth) -> dict:
    """Buffers and the BSR matrix of one cloth, built once; each step refills the data."""
    ws = cloth._cache.get("implicit_ws")
    if ws is None:
        pat = block_pattern(cloth)
        n, e = cloth.n_particles, cloth.n_springs
        data = np.zeros((pat.n_blocks, 3, 3))
        A = sp.bsr_matrix((data, pat.indices, pat.indptr), shape=(3 * n, 3 * n))
        ws = {
            "A": A,
            "A_csr": BlockCSR(pat.indices, pat.indptr),   # the same matrix, for products
            "stack": np.zeros((n + 2 * e, 9)),       # [diagonal blocks; (i, j); (j, i)]
            "free3": np.repeat(cloth.free.astype(float), 3),
        }
        cloth._cache["implicit_ws"] = ws
    return ws


def _system_parts(cloth: Cloth, x, v, h, definite):
    """Fill the blocks of A = M − h²∂f/∂x − h∂f/∂v (in the workspace) and return b (3N,).

    Per spring, with u the unit direction and c = 1 − l⁰/l (clamped at 0 if
    ``definite``): K = ∂f_i/∂x_j = k c I + k (1 − c) u uᵀ and D = ∂f_i/∂v_j = k_d u uᵀ,
    so the off-diagonal block of A is −(h²K + hD) = −(α I + β u uᵀ) with α = h² k c and
    β = h² k (1 − c) + h k_d. The six distinct entries are computed as flat arrays.
    Returns the workspace (with ``A`` filled and ``diag`` its diagonal blocks) and b.
    """
    ws = _workspace(cloth)
    signed, unsigned = incidence(cloth)
    n, e = cloth.n_particles, cloth.n_springs
    d, length, u = spring_geometry(cloth, x)
    safe = np.where(length > 0, length, np.inf)
    c = 1.0 - cloth.rest_lengths / safe                   # transverse factor 1 − l⁰/l
    if definite:
        np.maximum(c, 0.0, out=c)
    kc = cloth.k * c
    alpha = (h * h) * kc
    beta = (h * h) * (cloth.k - kc) + h * cloth.k_d
    u0, u1, u2 = u[:, 0], u[:, 1], u[:, 2]
    stack = ws["stack"]
    off = stack[n:n + e]                                   # −(α I + β u uᵀ), row-major 3×3
    off[:, 0] = -(alpha + beta * u0 * u0)
    off[:, 4] = -(alpha + beta * u1 * u1)
    off[:, 8] = -(alpha + beta * u2 * u2)
    off[:, 1] = -beta * u0 * u1
    off[:, 2] = -beta * u0 * u2
    off[:, 5] = -beta * u1 * u2
    off[:, 3] = off[:, 1]
    off[:, 6] = off[:, 2]
    off[:, 7] = off[:, 5]
    stack[n + e:] = off                                    # (j, i) block: the same (symmetric)
    # diagonal blocks: (m_i + h c) I + Σ_springs (h²K + hD)
    diag = stack[:n]
    diag[:] = unsigned @ off
    np.negative(diag, out=diag)
    diag[:, ::4] += (cloth.mass + h * cloth.drag)[:, None]
    np.take(stack, block_pattern(cloth).order, axis=0, out=ws["A"].data.reshape(-1, 9))
    ws["diag"] = diag
    # b = h f^t + h² (∂f/∂x) v^t, with (∂f/∂x v)_i = Σ K (v_j − v_i): one sum per particle
    dvel = spring_diff(cloth, v)
    s = dvel[:, 0] * u0 + dvel[:, 1] * u1 + dvel[:, 2] * u2
    coef_u = cloth.k * (length - cloth.rest_lengths) + cloth.k_d * s \
        + h * (cloth.k - kc) * s
    w = coef_u[:, None] * u + (h * kc)[:, None] * dvel
    f_plus = signed @ w
    f_plus += cloth.mass[:, None] * cloth.gravity
    if cloth.drag:
        f_plus -= cloth.drag * v
    f_plus *= h
    return ws, f_plus.ravel()


def implicit_system(cloth: Cloth, x, v, h, *, definite=True):
    """The large-step linear system A Δv = b of one implicit step.

    A = M − h² ∂f/∂x − h ∂f/∂v  (scipy.sparse BSR, 3×3 blocks) and
    b = h f^t + h² (∂f/∂x) v^t.

    Parameters
    ----------
    cloth : Cloth
        The mass–spring model.
    x, v : array_like, shape (N, 3)
        State at time t.
    h : float
        Time step (> 0).
    definite : bool, optional
        Drop the transverse stiffness of compressed springs (keeps A positive definite).

    Returns
    -------
    A : scipy.sparse.bsr_matrix, shape (3N, 3N)
        The system matrix (3×3 blocks).
    b : ndarray, shape (3N,)
        The right-hand side.

    Raises
    ------
    ValueError
        If h <= 0 or the arrays have the wrong shape.

    References
    ----------
    D. Baraff and A. Witkin, "Large steps in cloth simulation", SIGGRAPH 1998, 43–54.
    Course notes, lecture 14 (大步长隐式方法).

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(3, 3)
    >>> A, b = implicit_system(c, c.x0, np.zeros_like(c.x0), 0.01)
    >>> A.shape, bool(abs(A - A.T).max() < 1e-12), round(float(b[2]), 6)
    ((27, 27), True, -0.0981)
    """
    h = check_positive(h, "h")
    x = check_state(cloth, x)
    v = check_state(cloth, v, "v")
    ws, b = _system_parts(cloth, x, v, h, definite)
    return ws["A"].copy(), b


@dataclass
class CGResult:
    """The result of :func:`modified_pcg`.

    Attributes
    ----------
    dv : ndarray, shape (n,)
        The solution Δv (equal to ``z`` on the constrained entries).
    cg_iterations : int
        CG iterations made.
    residual : float
        |filter(b − A Δv)| / |filter(b)|.
    ok : bool
        The residual reached the tolerance.
    status : str
        ``"ok"``, ``"max_iter"`` (stopped at the iteration cap) or ``"indefinite"`` (a
        search direction with cᵀAc ≤ 0: A is not positive definite).
    message : str
        Explanation when not ``ok``.
    """

    dv: np.ndarray
    cg_iterations: int
    residual: float
    ok: bool
    status: str
    message: str = ""


def modified_pcg(A, b, *, z=None, free=None, preconditioner=None, tol=1e-4, max_iter=None):
    """Baraff–Witkin modified preconditioned conjugate gradients with constraint filtering.

    Solves A Δv = b on the free degrees of freedom, with Δv fixed to ``z`` on the
    constrained ones: every residual and search direction is filtered (its constrained
    components are zeroed), as in Baraff and Witkin's ``filter`` with S_i = 0.

    Parameters
    ----------
    A : sparse matrix, ndarray or LinearOperator, shape (n, n)
        Symmetric positive definite (on the free subspace).
    b : ndarray, shape (n,)
        Right-hand side.
    z : ndarray, shape (n,), optional
        Prescribed values on the constrained entries (default 0).
    free : ndarray of bool or float, shape (n,), optional
        1/True for free entries, 0/False for constrained ones (default all free).
    preconditioner : callable, optional
        ``P⁻¹ r``: applies an approximate inverse of A (e.g. block Jacobi).
    tol : float, optional
        Stop when rᵀP⁻¹r ≤ tol² · bᵀP⁻¹b (filtered b), i.e. a relative residual of
        about ``tol``.
    max_iter : int, optional
        Maximum iterations (default n).

    Returns
    -------
    CGResult
        Δv, the iterations, the residual; ``ok`` false (with a ``RuntimeWarning``) when
        CG stopped at ``max_iter`` or met a direction of non-positive curvature.

    References
    ----------
    D. Baraff and A. Witkin, "Large steps in cloth simulation", SIGGRAPH 1998, 43–54
    (section 5.3, the modified conjugate gradient method).
    Course notes, lecture 14 (共轭梯度法).

    Examples
    --------
    >>> A = np.array([[4.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 2.0]])
    >>> res = modified_pcg(A, np.array([1.0, 2.0, 3.0]), tol=1e-12)
    >>> bool(np.allclose(A @ res.dv, [1, 2, 3])), res.status
    (True, 'ok')
    >>> res = modified_pcg(A, np.array([1.0, 2.0, 3.0]), z=np.array([0, 0, 5.0]),
    ...                    free=np.array([1.0, 1.0, 0.0]), tol=1e-12)
    >>> float(res.dv[2]), bool(np.allclose((A @ res.dv)[:2], [1, 2]))
    (5.0, True)
    """
    return report(_modified_pcg(A, b, z, free, preconditioner, tol, max_iter))


def _modified_pcg(A, b, z, free, preconditioner, tol, max_iter):
    b = np.asarray(b, dtype=float)
    n = b.shape[0]
    if free is None:
        fixed = np.zeros(0, dtype=np.int64)
    else:
        fixed = np.flatnonzero(np.asarray(free, dtype=float) == 0)   # constrained entries
    dv = np.zeros(n) if z is None else np.array(z, dtype=float)
    keep = np.ones(n, dtype=bool)
    keep[fixed] = False
    dv[keep] = 0.0                                         # Δv = z on constrained entries
    precond = (lambda r: r.copy()) if preconditioner is None else preconditioner
    max_iter = n if max_iter is None else max_iter
    bf = b.copy()
    bf[fixed] = 0.0                                        # filter(b)
    bnorm = np.sqrt(dot(bf, bf))
    r = b - A @ dv
    r[fixed] = 0.0                                         # r = filter(b − AΔv)
    if bnorm == 0.0:
        rn = np.sqrt(dot(r, r))
        if rn == 0.0:
            return CGResult(dv, 0, 0.0, True, "ok")
        bnorm = rn
    c = precond(r)
    c[fixed] = 0.0                                         # c = filter(P⁻¹ r)
    delta_new = dot(r, c)
    delta0 = delta_new if not dv.any() else (dot(bf, precond(bf)) or delta_new)
    it = 0
    status = "ok"
    while delta_new > tol * tol * delta0:                  # loop over CG iterations
        if it >= max_iter:
            status = "max_iter"
            break
        q = A @ c
        q[fixed] = 0.0                                     # q = filter(A c)
        cq = dot(c, q)
        if cq <= 0.0:
            status = "indefinite"
            break
        alpha = delta_new / cq
        dv += alpha * c
        q *= alpha
        r -= q
        s = precond(r)                                     # s = P⁻¹ r
        delta_old, delta_new = delta_new, dot(r, s)
        c *= delta_new / delta_old
        c += s
        c[fixed] = 0.0                                     # c = filter(s + β c)
        it += 1
    res = float(np.sqrt(dot(r, r)) / bnorm)
    msg = {"ok": "",
           "max_iter": f"conjugate gradients stopped after {it} iterations at a relative "
                       f"residual of {res:.2g} (tol {tol:g})",
           "indefinite": "conjugate gradients met a direction of non-positive curvature: "
                         "the matrix is not positive definite"}[status]
    return CGResult(dv, it, res, status == "ok", status, msg)


def step_implicit(cloth: Cloth, x, v, h, *, tol=1e-4, max_iter=500, preconditioner="auto",
                  definite=True, tau_c=None, colliders=(), blowup_strain=BLOWUP_STRAIN,
                  blowup_speed=BLOWUP_SPEED):
    """One Baraff–Witkin implicit step: solve (M − h²∂f/∂x − h∂f/∂v)Δv = h f + h²(∂f/∂x)v.

    Then v^{t+h} = v^t + Δv and x^{t+h} = x^t + h v^{t+h} (notes' 公式1); pinned particles
    are constrained in the solver (Δv = −v there), so they never move.

    Parameters
    ----------
    cloth : Cloth
        The mass–spring model.
    x, v : array_like, shape (N, 3)
        State at time t.
    h : float
        Time step (> 0).
    tol : float, optional
        Relative (preconditioned) residual at which CG stops.
    max_iter : int, optional
        Maximum CG iterations.
    preconditioner : {"auto", "multigrid", "block", "diagonal", "none"}, optional
        P⁻¹ of the conjugate gradients: a geometric multigrid V-cycle
        (:class:`~anim_course.cloth.multigrid.GridMultigrid`, grid cloths only), Baraff and
        Witkin's block Jacobi (inverse 3×3 diagonal blocks), Jacobi, or none. ``"auto"``:
        multigrid for a grid larger than 9 × 9, else block Jacobi. When the coarsest
        grid's matrix is not positive definite (``definite=False`` under compression),
        multigrid gives way to block Jacobi, and CG reports an indefinite direction.
    definite : bool, optional
        Drop the transverse stiffness of compressed springs (keeps the matrix positive
        definite under buckling; see :func:`~anim_course.cloth.forces.spring_jacobian_blocks`).
    tau_c : float, optional
        Provot's τc, applied after the step (None: off).
    colliders : sequence of Plane or Sphere, optional
        Obstacles (projection response).
    blowup_strain, blowup_speed : float, optional
        As in :func:`~anim_course.cloth.explicit.step_explicit`.

    Returns
    -------
    StepResult
        The state at t + h (at t if the step blew up), with ``cg_iterations``,
        ``residual``, ``status`` (``"ok"``, ``"cg_not_converged"``, ``"unstable"``),
        ``max_strain``, ``energy``; a ``RuntimeWarning`` when not ``ok``.

    Raises
    ------
    ValueError
        If h <= 0, tol <= 0 or the arrays have the wrong shape.

    References
    ----------
    D. Baraff and A. Witkin, "Large steps in cloth simulation", SIGGRAPH 1998, 43–54.
    Course notes, lecture 14 (大步长隐式方法).

    Examples
    --------
    >>> from anim_course.cloth import grid
    >>> c = grid(5, 5, pinned="top corners")
    >>> s = step_implicit(c, c.x0, np.zeros_like(c.x0), 1 / 30)
    >>> s.status, s.cg_iterations > 0, bool(np.all(s.x[c.pinned] == c.x0[c.pinned]))
    ('ok', True, True)
    """
    h = check_positive(h, "h")
    tol = check_positive(tol, "tol")
    max_iter = check_int(max_iter, "max_iter", low=1)
    check_choice(preconditioner, "preconditioner",
                 ["auto", "multigrid", "block", "diagonal", "none"])
    tau_c = None if tau_c is None else check_scalar(tau_c, "tau_c", low=0.0)
    x = check_state(cloth, x)
    v = check_state(cloth, v, "v")
    n = cloth.n_particles
    ws, b = _system_parts(cloth, x, v, h, definite)
    A, free3 = ws["A"], ws["free3"]
    if preconditioner == "auto":
        preconditioner = "multigrid" if cloth.shape and max(cloth.shape) > 9 else "block"
    A_csr = ws["A_csr"].set_blocks(A.data).matrix
    if preconditioner == "multigrid":
        try:
            precond = GridMultigrid.for_cloth(cloth).update(A, fine=A_csr)   # multigrid.py
        except np.linalg.LinAlgError:    # no Cholesky factor of the coarsest grid: A is
            preconditioner = "block"     # indefinite there, CG will say so if it meets it
    if preconditioner == "block":
        precond = BlockJacobi(ws["diag"])                          # Baraff–Witkin
    elif preconditioner == "diagonal":
        dinv = 1.0 / ws["diag"][:, ::4].ravel()

        def precond(r):
            return dinv * r
    elif preconditioner == "none":
        precond = None
    z = np.zeros(3 * n)
    z.reshape(n, 3)[cloth.pinned] = -v[cloth.pinned]       # pinned: v^{t+h} = 0
    cg = _modified_pcg(A_csr, b, z, free3, precond, tol, max_iter)
    result = StepResult(cg_iterations=cg.cg_iterations, residual=cg.residual)
    if not cg.ok:
        result.ok, result.status, result.message = False, "cg_not_converged", cg.message
    # 公式1: v^{t+h} = v^t + Δv,  x^{t+h} = x^t + h v^{t+h}
    v_new = v + cg.dv.reshape(n, 3)
    x_new = x + h * v_new
    x_new, v_new = apply_limit_and_contacts(cloth, x, x_new, v_new, h, result, tau_c,
                                            colliders)
    return report(finish_step(cloth, x, v, x_new, v_new, result, blowup_strain,
                              blowup_speed))
