"""Multi-agent navigation: scenes and one simulation loop for VO, RVO, ORCA and social force.

:func:`simulate` moves discs of one radius toward their goals. Every step each agent
gets a preferred velocity (toward its goal at the preferred speed, slowing down in the
last step), its neighbours from a ``cKDTree`` (at most ``max_neighbors`` within
``neighbor_dist``, nearest first), and a new velocity from the chosen method:

* ``"vo"`` – sampling solver on plain velocity obstacles (apex ``v_B``): oscillates;
* ``"rvo"`` – sampling solver on reciprocal velocity obstacles (apex ``(v_A+v_B)/2``);
* ``"orca"`` – ORCA half-planes and the 2D linear program;
* ``"social_force"`` – Helbing's social-force model (forces, integrated in sub-steps).

References
----------
van den Berg, Lin & Manocha, ICRA 2008; van den Berg, Guy, Lin & Manocha, ISRR 2009;
Helbing, Farkas & Vicsek, Nature 407, 2000.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

from .._checks import as_points, check_choice, check_int, check_positive, check_scalar
from .orca import orca_velocities
from .velocity_obstacles import select_velocities_sampling

__all__ = ["circle_scenario", "crossing_scenario", "SimulationResult", "simulate",
           "preferred_velocities", "neighbor_lists", "min_pairwise_distance",
           "project_positions", "count_sign_reversals", "METHODS"]

METHODS = ("vo", "rvo", "orca", "social_force")


def circle_scenario(n: int, radius: float, center=(0.0, 0.0)):
    """``n`` agents evenly spaced on a circle, each with its goal at the antipode.

    Returns
    -------
    positions, goals : ndarray (n, 2)

    Examples
    --------
    >>> x, g = circle_scenario(4, 10.0)
    >>> np.round(x, 12).tolist()[:2], bool(np.allclose(g, -x))
    ([[10.0, 0.0], [0.0, 10.0]], True)
    """
    n = check_int(n, "n", low=1)
    radius = check_positive(radius, "radius")
    c = np.asarray(center, float)
    th = 2 * np.pi * np.arange(n) / n
    x = radius * np.stack([np.cos(th), np.sin(th)], axis=1)
    return x + c, c - x


def crossing_scenario(distance: float = 10.0):
    """Four agents crossing at right angles: from (±d, 0) and (0, ±d) to the opposite side.

    Examples
    --------
    >>> x, g = crossing_scenario(5.0)
    >>> x.shape, bool(np.allclose(g, -x))
    ((4, 2), True)
    """
    d = check_positive(distance, "distance")
    x = np.array([[-d, 0.0], [d, 0.0], [0.0, -d], [0.0, d]])
    return x, -x


@dataclass
class SimulationResult:
    """What :func:`simulate` returns.

    Attributes
    ----------
    trajectory : ndarray (steps + 1, n, 2)
        Positions, the initial ones first.
    velocities : ndarray (steps + 1, n, 2)
        Velocities used in each step (row 0 is the initial zero velocity).
    min_distance : ndarray (steps + 1,)
        Smallest centre-to-centre distance between any two agents at each step.
    arrived : ndarray (steps + 1,) of int
        Number of agents within ``goal_tolerance`` of their goal at each step.
    arrival_step : ndarray (n,) of int
        First step at which each agent was at its goal (−1: never).
    infeasible : ndarray (steps + 1,) of int
        ORCA: number of agents whose half-planes had no common point at each step.
    status : str
        ``"all arrived"``, ``"not all arrived"`` or a warning text.
    params : dict
        The parameters of the run.
    """

    trajectory: np.ndarray
    velocities: np.ndarray
    min_distance: np.ndarray
    arrived: np.ndarray
    arrival_step: np.ndarray
    infeasible: np.ndarray
    status: str
    params: dict = field(default_factory=dict)

    @property
    def steps(self) -> int:
        """Number of steps simulated."""
        return self.trajectory.shape[0] - 1

    @property
    def all_arrived_step(self) -> int:
        """Step at which the last agent arrived (−1 if some never did)."""
        return int(self.arrival_step.max()) if np.all(self.arrival_step >= 0) else -1

    def overlap_steps(self, radius: float | None = None) -> int:
        """Number of steps with at least one pair closer than two radii."""
        r = self.params["agent_radius"] if radius is None else radius
        return int(np.count_nonzero(self.min_distance < 2 * r * (1 - 1e-6)))


def preferred_velocities(positions, goals, speed, dt):
    """Velocity toward the goal at ``speed``, shortened to reach the goal in one step.

    Examples
    --------
    >>> preferred_velocities([[0.0, 0.0], [9.9, 0.0]], [[10.0, 0.0], [10.0, 0.0]], 2.0, 0.25)
    array([[2. , 0. ],
           [0.4, 0. ]])
    """
    x = np.asarray(positions, float)
    g = np.asarray(goals, float)
    e = g - x
    d = np.linalg.norm(e, axis=1, keepdims=True)
    s = np.minimum(speed, d / dt)
    return np.where(d > 0, e / np.maximum(d, 1e-300) * s, 0.0)


def neighbor_lists(positions, neighbor_dist, max_neighbors):
    """Indices of up to ``max_neighbors`` other agents within ``neighbor_dist``.

    Nearest first; missing entries are ``n`` (the number of agents), as ``cKDTree``
    pads its answer.

    Examples
    --------
    >>> neighbor_lists([[0, 0], [1, 0], [5, 0]], 2.0, 2).tolist()
    [[1, 3], [0, 3], [3, 3]]
    """
    x = np.asarray(positions, float)
    n = x.shape[0]
    k = min(max_neighbors + 1, n)
    _, nb = cKDTree(x).query(x, k=k, distance_upper_bound=neighbor_dist)
    nb = np.asarray(nb).reshape(n, k)
    self_hit = nb == np.arange(n)[:, None]
    # drop each agent itself (usually column 0), keep the nearest others
    order = np.argsort(self_hit, axis=1, kind="stable")
    nb = np.take_along_axis(nb, order, axis=1)[:, : k - 1]
    if nb.shape[1] < max_neighbors:
        nb = np.hstack([nb, np.full((n, max_neighbors - nb.shape[1]), n)])
    return nb


def min_pairwise_distance(positions) -> float:
    """Smallest distance between two of the points (``inf`` for a single point).

    Examples
    --------
    >>> min_pairwise_distance([[0, 0], [3, 4], [10, 0]])
    5.0
    """
    x = np.asarray(positions, float)
    if x.shape[0] < 2:
        return float("inf")
    d, _ = cKDTree(x).query(x, k=2)
    return float(d[:, 1].min())


def project_positions(positions, radius, iterations: int = 400, margin: float = 0.01):
    """Position-projection safeguard: push overlapping agents apart until none overlap.

    Every pair closer than ``2·radius·(1 + margin)`` is a distance constraint; each sweep
    moves both agents of a pair half-way to that distance along their normal, and an
    agent in several contacts takes the *average* of its corrections (Jacobi sweeps with
    constraint averaging, as in position-based dynamics). Averaging keeps a crowded agent
    from being shot out by the sum of its pushes, and the small margin keeps a resolved
    pair from touching again at the next sweep; sweeps stop as soon as no pair is closer
    than ``2·radius``. On the dense 100-agent circle this removes every overlap ORCA leaves
    (minimum centre distance 2·radius) in at most about 150 sweeps per step.

    Parameters
    ----------
    positions : array_like, shape (n, 2)
    radius : float
        Agent radius (> 0).
    iterations : int, optional
        Most sweeps per call. If overlaps remain after them (an impossible packing), the
        positions are returned as they are; check :func:`min_pairwise_distance`.
    margin : float, optional
        Relative clearance the pushes aim for (≥ 0).

    References
    ----------
    M. Müller, B. Heidelberger, M. Hennix and J. Ratcliff, "Position based dynamics",
    J. Vis. Commun. Image Represent. 18(2), 2007.

    Examples
    --------
    >>> project_positions([[0.0, 0.0], [1.0, 0.0]], 1.0).round(6).tolist()
    [[-0.51, 0.0], [1.51, 0.0]]
    """
    x = as_points(positions, "positions", dim=2).copy()
    radius = check_positive(radius, "radius")
    iterations = check_int(iterations, "iterations", low=1)
    margin = check_positive(margin, "margin", allow_zero=True)
    target = 2 * radius * (1 + margin)
    for _ in range(iterations):
        pairs = cKDTree(x).query_pairs(target, output_type="ndarray")
        if len(pairs) == 0:
            break
        i, j = pairs[:, 0], pairs[:, 1]
        d = x[j] - x[i]
        dist = np.linalg.norm(d, axis=1)
        if dist.min() >= 2 * radius * (1 - 1e-12):
            break
        nrm = d / np.maximum(dist, 1e-12)[:, None]
        push = 0.5 * (target - dist)[:, None] * nrm
        corr = np.zeros_like(x)
        np.add.at(corr, i, -push)
        np.add.at(corr, j, push)
        n_contacts = np.bincount(np.concatenate([i, j]), minlength=len(x))
        x += corr / np.maximum(n_contacts, 1)[:, None]
    return x


def count_sign_reversals(values, threshold: float = 1e-3) -> int:
    """How often a signal changes sign (ignoring values with ``|value| ≤ threshold``).

    Used to measure the oscillation of VO: count the reversals of an agent's lateral
    velocity.

    Examples
    --------
    >>> count_sign_reversals([0.1, 0.2, -0.1, 0.0, -0.3, 0.2])
    2
    """
    s = np.sign(np.asarray(values, float))
    s = s[np.abs(np.asarray(values, float)) > threshold]
    return int(np.count_nonzero(s[1:] != s[:-1]))


def simulate(positions, goals, method: str = "orca", dt: float = 0.25, steps: int = 400,
             agent_radius: float = 1.5, max_speed: float = 2.0,
             neighbor_dist: float = 15.0, time_horizon: float = 10.0, seed: int = 0, *,
             max_neighbors: int = 10, preferred_speed: float | None = None,
             perturbation: float = 0.05, n_samples: int = 250, w: float = 3.0,
             goal_tolerance: float | None = None, projection: bool = False,
             stop_when_arrived: bool = False, social_params=None,
             side_bias: float = 0.5, max_accel: float | None = None) -> SimulationResult:
    """Simulate agents walking to their goals with VO, RVO, ORCA or social force.

    Parameters
    ----------
    positions, goals : array_like (n, 2)
        Start and goal of every agent.
    method : {"vo", "rvo", "orca", "social_force"}
    dt : float
        Time step (> 0).
    steps : int
        Number of steps.
    agent_radius, max_speed : float
        Disc radius (≥ 0) and speed limit (> 0).
    neighbor_dist : float
        Only agents closer than this are considered.
    time_horizon : float
        τ of ORCA; for VO/RVO, collisions later than τ cost nothing extra.
    seed : int
        Seed of the random generator (sampling, perturbation of preferred velocities).
    max_neighbors : int, optional
    preferred_speed : float, optional
        Speed toward the goal (default ``max_speed``).
    perturbation : float, optional
        Size of the random perturbation of preferred velocities, relative to the
        preferred speed (breaks the perfect symmetry that deadlocks reciprocal methods;
        0 turns it off).
    n_samples : int, optional
        Candidate velocities of the sampling (R)VO solver.
    w : float, optional
        Collision-time weight of the sampling solver's penalty.
    side_bias : float, optional
        VO/RVO sampling: penalty for passing a conflicting neighbour on the left (a
        "keep right" convention shared by all agents; 0 = the paper's plain penalty).
    max_accel : float, optional
        VO/RVO sampling: sample only velocities reachable with this acceleration.
    goal_tolerance : float, optional
        An agent has arrived within this distance of its goal (default ``agent_radius``).
    projection : bool, optional
        Apply :func:`project_positions` after each step (safeguard against overlaps).
    stop_when_arrived : bool, optional
        Stop early once every agent has arrived (the arrays are then shorter).
    social_params : SocialForceParams, optional
        Parameters of the social-force model (default: the paper's).

    Returns
    -------
    SimulationResult

    Raises
    ------
    ValueError
        If ``positions`` and ``goals`` differ in length, a radius is negative, ``dt`` ≤ 0,
        or ``method`` is unknown.

    Examples
    --------
    >>> x, g = circle_scenario(2, 5.0)
    >>> res = simulate(x, g, "orca", dt=0.25, steps=40, agent_radius=1.0, max_speed=1.0)
    >>> res.trajectory.shape, bool(res.min_distance.min() >= 2.0 - 1e-6)
    ((41, 2, 2), True)
    """
    x = as_points(positions, "positions", dim=2)
    g = as_points(goals, "goals", dim=2)
    if g.shape[0] != x.shape[0]:
        raise ValueError(f"`goals` must have one row per agent: `positions` has {x.shape[0]} "
                         f"rows, `goals` has {g.shape[0]}")
    method = check_choice(method, "method", METHODS)
    dt = check_positive(dt, "dt")
    steps = check_int(steps, "steps", low=0)
    radius = check_positive(agent_radius, "agent_radius", allow_zero=True)
    max_speed = check_positive(max_speed, "max_speed")
    neighbor_dist = check_positive(neighbor_dist, "neighbor_dist")
    time_horizon = check_positive(time_horizon, "time_horizon")
    max_neighbors = check_int(max_neighbors, "max_neighbors", low=1)
    speed = max_speed if preferred_speed is None else check_positive(preferred_speed,
                                                                     "preferred_speed")
    perturbation = check_scalar(perturbation, "perturbation", low=0.0)
    tol = radius if goal_tolerance is None else check_positive(goal_tolerance,
                                                               "goal_tolerance")
    tol = max(tol, 1e-9)
    rng = np.random.default_rng(seed)
    n = x.shape[0]
    sf = None
    if method == "social_force":
        from .social_force import SocialForceParams, social_force_step
        sf = social_params if social_params is not None else SocialForceParams()
        n_sub = max(1, int(np.ceil(dt / sf.max_substep)))

    X = [x.copy()]
    V = [np.zeros_like(x)]
    dmin = [min_pairwise_distance(x)]
    at_goal = np.linalg.norm(g - x, axis=1) <= tol
    arrived = [int(at_goal.sum())]
    arrival = np.where(at_goal, 0, -1)
    infeas = [0]
    v = np.zeros_like(x)
    status_extra = ""
    for step in range(1, steps + 1):
        vp = preferred_velocities(x, g, speed, dt)
        if perturbation > 0:
            ang = rng.uniform(0, 2 * np.pi, n)
            mag = perturbation * speed * rng.random(n)
            vp = vp + mag[:, None] * np.stack([np.cos(ang), np.sin(ang)], axis=1)
        n_bad = 0
        if method == "social_force":
            h = dt / n_sub
            for _ in range(n_sub):
                x, v = social_force_step(x, v, vp, radius, h, params=sf,
                                         neighbor_dist=neighbor_dist, max_speed=max_speed)
        else:
            nb = neighbor_lists(x, neighbor_dist, max_neighbors)
            if method == "orca":
                v, bad = orca_velocities(x, v, vp, nb, radius, max_speed, time_horizon, dt)
                n_bad = int(bad.sum())
            else:
                v = select_velocities_sampling(
                    x, v, vp, nb, radius, max_speed, rng,
                    alpha=0.5 if method == "rvo" else 0.0, n_samples=n_samples, w=w, dt=dt,
                    side_bias=side_bias, max_accel=max_accel)
            x = x + v * dt
        if projection and radius > 0:
            x = project_positions(x, radius)
        if not np.all(np.isfinite(x)):
            status_extra = f"simulation became non-finite at step {step}"
            warnings.warn(status_extra, RuntimeWarning, stacklevel=2)
            break
        X.append(x.copy())
        V.append(v.copy())
        dmin.append(min_pairwise_distance(x))
        at_goal = np.linalg.norm(g - x, axis=1) <= tol
        arrival = np.where((arrival < 0) & at_goal, step, arrival)
        arrived.append(int(at_goal.sum()))
        infeas.append(n_bad)
        if stop_when_arrived and np.all(arrival >= 0):
            break
    status = status_extra or ("all arrived" if np.all(arrival >= 0) else "not all arrived")
    params = dict(method=method, dt=dt, agent_radius=radius, max_speed=max_speed,
                  neighbor_dist=neighbor_dist, time_horizon=time_horizon, seed=seed,
                  max_neighbors=max_neighbors, preferred_speed=speed,
                  perturbation=perturbation, projection=projection, w=w,
                  side_bias=side_bias, n_samples=n_samples)
    return SimulationResult(np.array(X), np.array(V), np.array(dmin), np.array(arrived),
                            arrival, np.array(infeas), status, params)
