"""Jacobian inverse kinematics (逆向雅克比方法, lecture 10-IK1).

The end effector ``P = f(θ)`` (P ∈ R^n, θ ∈ R^m) is linearised at the current pose::

    dP/dt = J(θ) dθ/dt,   J_ij = ∂f_i/∂θ_j           (Jacobian, n × m)
    V = J θ̇   →   θ̇ = J⁻¹ V                            (inverse-Jacobian step)
    θ_{k+1} = θ_k + Δt θ̇                               (iteration)

With ``V = P_target − f(θ_k)`` every iteration moves the effector towards the target.
``J⁻¹`` only exists for a square, non-singular J; the usual replacements are offered:

* ``"inverse"`` – ``θ̇ = J⁻¹ V`` (square J only: planar 2 joints, 3D 3 joints),
* ``"pinv"`` – the pseudo-inverse ``J⁺ = Jᵀ (J Jᵀ)⁻¹`` (via SVD, small singular values
  cut),
* ``"transpose"`` – ``θ̇ = α Jᵀ V`` with Buss's step ``α = ⟨V, J Jᵀ V⟩ / |J Jᵀ V|²``,
* ``"dls"`` – damped least squares ``θ̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ V`` (阻尼最小二乘), well
  behaved at singular poses such as the straight arm.

References
----------
S. R. Buss, "Introduction to inverse kinematics with Jacobian transpose, pseudoinverse
and damped least squares methods", 2004.
C. W. Wampler, "Manipulator inverse kinematic solutions based on vector formulations
and damped least-squares methods", IEEE SMC 16(1), 1986.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._checks import as_array, check_choice, check_int, check_positive, describe
from .skeleton import Chain, chain_frames

__all__ = ["IKResult", "jacobian", "jacobian_fd", "ik_step", "solve_jacobian", "METHODS"]

METHODS = ("inverse", "pinv", "transpose", "dls")


@dataclass
class IKResult:
    """What an IK solver returns.

    Attributes
    ----------
    theta : ndarray, shape (m,)
        Final joint angles.
    errors : ndarray, shape (k + 1,)
        Distance |P_target − f(θ)| before the first iteration and after every iteration.
    status : str
        ``"converged"`` (error below ``tol``), ``"out of reach"`` (target farther than the
        chain's reach: the arm ends pointing at it) or ``"stalled"`` (no progress, or the
        iteration budget ran out; for instance at a singular pose).
    iterations : int
        Iterations performed.
    method : str
        Name of the solver.
    positions : ndarray, shape (m + 1, d)
        Joint positions of the final pose.
    message : str
        A sentence explaining the status.
    history : ndarray, shape (k + 1, m)
        θ after every iteration (row 0 = θ_0).
    perturbations : int
        How many times the straight-chain fix (a small rotation) was applied (CCD).
    singular_steps : int
        Steps where J was (numerically) singular.
    """

    theta: np.ndarray
    errors: np.ndarray
    status: str
    iterations: int
    method: str
    positions: np.ndarray
    message: str = ""
    history: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    perturbations: int = 0
    singular_steps: int = 0

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    @property
    def error(self) -> float:
        """Final distance to the target."""
        return float(self.errors[-1])


def _check_chain(chain) -> Chain:
    if not isinstance(chain, Chain):
        raise TypeError(f"`chain` must be a Chain (see planar_chain), got {describe(chain)}")
    return chain


def _check_target(chain: Chain, target) -> np.ndarray:
    return as_array(target, "target", shape=(chain.dim,))


def _jacobian_from_frames(chain: Chain, R: np.ndarray, p: np.ndarray) -> np.ndarray:
    # World hinge axis of joint j: w_j = R_j a_j (Rot(a_j) leaves a_j fixed).
    w = np.einsum("jab,jb->ja", R, chain.axes)
    # J_:,j = ∂P/∂θ_j = w_j × (P − p_j)   (revolute joint)
    J = np.cross(w, p[-1] - p[:-1]).T
    return J[: chain.dim]


def jacobian(chain: Chain, theta) -> np.ndarray:
    """Analytic Jacobian ``J_ij = ∂f_i/∂θ_j`` of the end effector (revolute joints).

    Column ``j`` is ``w_j × (P − p_j)``: the velocity of the end effector when joint ``j``
    turns at unit angular speed about its world axis ``w_j``.

    Parameters
    ----------
    chain : Chain
    theta : array_like, shape (m,)

    Returns
    -------
    ndarray, shape (n, m)
        ``n = 2`` for planar chains, 3 otherwise.

    Examples
    --------
    >>> from anim_course.ik import planar_chain
    >>> jacobian(planar_chain([1.0, 1.0]), [0.0, np.pi / 2]).round(12)
    array([[-1., -1.],
           [ 1.,  0.]])
    """
    chain = _check_chain(chain)
    R, p = chain_frames(chain, theta)
    return _jacobian_from_frames(chain, R, p)


def jacobian_fd(chain: Chain, theta, h: float = 1e-6) -> np.ndarray:
    """Jacobian by central finite differences (to check :func:`jacobian`).

    Examples
    --------
    >>> from anim_course.ik import planar_chain
    >>> c = planar_chain([1.0, 0.5, 0.25])
    >>> t = np.array([0.3, -0.2, 0.9])
    >>> bool(np.allclose(jacobian_fd(c, t), jacobian(c, t), atol=1e-8))
    True
    """
    chain = _check_chain(chain)
    theta = chain.check_theta(theta)
    h = check_positive(h, "h")
    J = np.empty((chain.dim, chain.m))
    for j in range(chain.m):
        d = np.zeros(chain.m)
        d[j] = h
        fp = chain_frames(chain, theta + d)[1][-1, : chain.dim]
        fm = chain_frames(chain, theta - d)[1][-1, : chain.dim]
        J[:, j] = (fp - fm) / (2 * h)
    return J


def ik_step(J: np.ndarray, V: np.ndarray, method: str = "dls", lam: float = 0.1,
            rcond: float = 1e-6) -> tuple[np.ndarray, bool]:
    """Joint velocity ``θ̇`` for a desired effector velocity ``V``.

    Parameters
    ----------
    J : ndarray, shape (n, m)
    V : ndarray, shape (n,)
    method : {"inverse", "pinv", "transpose", "dls"}
    lam : float
        Damping λ of ``"dls"``.
    rcond : float
        Relative cut-off of small singular values (``"pinv"``) and the singularity test
        of ``"inverse"``.

    Returns
    -------
    theta_dot : ndarray, shape (m,)
    singular : bool
        J was numerically singular (``"inverse"`` then falls back to least squares;
        checked for ``"inverse"`` and ``"pinv"``, and for ``"transpose"`` when
        ``J Jᵀ V = 0``; ``"dls"`` needs no check).

    Examples
    --------
    >>> ik_step(np.eye(2), np.array([1.0, 2.0]), "inverse")[0]
    array([1., 2.])
    """
    n, m = J.shape

    def is_singular():
        s = np.linalg.svd(J, compute_uv=False)
        return bool(s.size == 0 or s[-1] <= rcond * max(s[0], 1e-300))

    if method == "inverse":
        if n != m:
            raise ValueError(
                f"`method`='inverse' needs a square Jacobian, got {n}×{m}: use 'pinv' or 'dls'"
            )
        if is_singular():
            return np.linalg.lstsq(J, V, rcond=rcond)[0], True
        return np.linalg.solve(J, V), False  # θ̇ = J⁻¹ V
    if method == "pinv":
        return np.linalg.pinv(J, rcond=rcond) @ V, is_singular()  # θ̇ = J⁺ V
    if method == "transpose":
        g = J.T @ V  # θ̇ = α Jᵀ V
        JJg = J @ g
        den = float(JJg @ JJg)
        alpha = float(V @ JJg) / den if den > 0 else 0.0
        return alpha * g, den == 0.0
    if method == "dls":
        A = J @ J.T + lam**2 * np.eye(n)  # θ̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ V
        return J.T @ np.linalg.solve(A, V), False
    raise ValueError(f"`method` must be one of {METHODS}; got {method!r}")


def _status(chain: Chain, target, err: float, tol: float, stalled: bool) -> tuple[str, str]:
    dist = float(np.linalg.norm(target - chain.base[: chain.dim]))
    if err <= tol:
        return "converged", f"reached the target within {tol:.3g}"
    if dist > chain.reach:
        return "out of reach", (
            f"the target is {dist:.4g} from the base but the chain reaches only "
            f"{chain.reach:.4g}: the arm points at it, {err:.3g} short"
        )
    why = "no more progress" if stalled else "the iteration budget ran out"
    return "stalled", f"{why} with error {err:.3g} (a singular pose or joint limits?)"


def solve_jacobian(
    chain: Chain,
    theta0,
    target,
    method: str = "dls",
    *,
    dt: float = 1.0,
    max_step: float = 0.2,
    max_move: float | None = None,
    lam: float = 0.1,
    max_iter: int = 200,
    tol: float | None = None,
    patience: int = 10,
    backtrack: int = 8,
    use_limits: bool = True,
) -> IKResult:
    """Jacobian IK: iterate ``θ_{k+1} = θ_k + Δt θ̇`` with ``θ̇`` from the chosen method.

    Parameters
    ----------
    chain : Chain
    theta0 : array_like, shape (m,)
        Initial pose θ_0.
    target : array_like, shape (d,)
        Target position of the end effector.
    method : {"inverse", "pinv", "transpose", "dls"}
        How ``θ̇`` is obtained from ``V = target − f(θ_k)`` (see the module docstring).
    dt : float
        The step Δt (0 < Δt ≤ 1 is sensible).
    max_step : float
        Step clamp: the largest joint change per iteration (radians); a longer step
        ``Δt θ̇`` is scaled down, which keeps the linearisation valid near singular poses.
    max_move : float, optional
        Clamp of the task-space step: ``V = P_target − f(θ_k)`` is shortened to at most
        this length (default a quarter of the chain's length), so that a far target does
        not make the linear model overshoot.
    lam : float
        Damping λ of ``"dls"``.
    max_iter : int
        Iteration budget.
    tol : float, optional
        Distance counted as reached; default ``1e-4 ×`` the chain's length.
    patience : int
        Stop as ``"stalled"`` when, over this many iterations, the error has not dropped
        by more than ``tol/1000`` and no joint has moved by more than 1e-6 rad.
    backtrack : int
        How many times a step that increases the error may be halved before the solver
        declares itself stalled (0 takes every step as it comes).
    use_limits : bool
        Clamp θ into ``chain.limits`` after every step.

    Returns
    -------
    IKResult

    Examples
    --------
    >>> from anim_course.ik import planar_chain
    >>> chain = planar_chain([1.0, 1.0])
    >>> res = solve_jacobian(chain, [0.3, 0.3], [1.0, 1.0], "inverse")
    >>> res.status, bool(res.error < 1e-4)
    ('converged', True)
    >>> solve_jacobian(chain, [0.3, 0.3], [3.0, 0.0]).status
    'out of reach'
    """
    chain = _check_chain(chain)
    theta = chain.check_theta(theta0, "theta0").copy()
    target = _check_target(chain, target)
    method = check_choice(method, "method", METHODS)
    dt = check_positive(dt, "dt")
    max_step = check_positive(max_step, "max_step")
    lam = check_positive(lam, "lam", allow_zero=True)
    max_iter = check_int(max_iter, "max_iter", low=0)
    patience = check_int(patience, "patience", low=1)
    backtrack = check_int(backtrack, "backtrack", low=0)
    tol = 1e-4 * chain.reach if tol is None else check_positive(tol, "tol")
    max_move = 0.25 * chain.reach if max_move is None else check_positive(max_move, "max_move")
    if method == "inverse" and chain.dim != chain.m:
        raise ValueError(
            f"`method`='inverse' needs a square Jacobian ({chain.dim}×{chain.m} here): "
            "use 'pinv', 'transpose' or 'dls'"
        )
    if use_limits:
        theta = chain.clamp(theta)
    d = chain.dim
    R, p = chain_frames(chain, theta)
    errors = [float(np.linalg.norm(target - p[-1, :d]))]
    hist = [theta.copy()]
    singular_steps = 0
    stalled = False
    k = 0
    while k < max_iter and errors[-1] > tol:
        J = _jacobian_from_frames(chain, R, p)
        V = target - p[-1, :d]  # desired effector velocity
        nV = float(np.linalg.norm(V))
        if nV > max_move:  # clamp the task-space step: stay where J is a good model
            V *= max_move / nV
        theta_dot, sing = ik_step(J, V, method, lam)
        singular_steps += sing
        step = dt * theta_dot
        big = float(np.max(np.abs(step)))
        if big > max_step:  # step clamp
            step *= max_step / big
        # θ_{k+1} = θ_k + Δt θ̇; if the linear model overshoots (the error grows), the
        # step is halved, up to `backtrack` times.
        for _ in range(backtrack + 1):
            trial = theta + step
            if use_limits:
                trial = chain.clamp(trial)
            Rt, pt = chain_frames(chain, trial)
            err = float(np.linalg.norm(target - pt[-1, :d]))
            if err < errors[-1]:
                break
            step = 0.5 * step
        else:
            if err >= errors[-1]:  # no step along θ̇ helps: a stationary point
                stalled = True
                break
        theta, R, p = trial, Rt, pt
        errors.append(err)
        hist.append(theta.copy())
        k += 1
        if k >= patience and errors[-1 - patience] - errors[-1] < 1e-3 * tol and \
                np.max(np.abs(hist[-1] - hist[-1 - patience])) < 1e-6:
            stalled = True  # neither the error nor the joints move any more
            break
    status, msg = _status(chain, target, errors[-1], tol, stalled)
    return IKResult(theta, np.array(errors), status, k, method, p[:, :d], msg,
                    np.array(hist), 0, singular_steps)
