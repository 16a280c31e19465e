"""Explicit Euler + Provot's limiting, Baraff–Witkin implicit Euler, simulate."""

import warnings

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from anim_course.cloth import (Plane, Sphere, energy, grid, implicit_system, limit_strain,
                               make_cloth, modified_pcg, simulate, stability_map,
                               stable_step, step_explicit, step_implicit, strain, total_force)


def _frequency(signal, dt):
    """Oscillation frequency (rad/s) from the mean period between upward zero crossings."""
    s = signal - signal.mean()
    up = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    t = up + s[up] / (s[up] - s[up + 1])             # linear interpolation of the crossing
    return 2 * np.pi / (np.diff(t).mean() * dt)


@pytest.mark.parametrize("method", ["explicit", "implicit"])
def test_single_spring_oscillates_at_its_analytic_frequency(method):
    # one pinned particle, one free particle of mass m on a spring of stiffness k: ω = √(k/m)
    k, m = 40.0, 0.25
    c = make_cloth([[0, 0, 0], [1.0, 0, 0]], [[0, 1]], k=k, mass=m, gravity=(0, 0, 0),
                   pinned=[0])
    x0 = np.array([[0, 0, 0], [1.1, 0, 0.0]])
    h = 1e-3                                     # h ω = 0.013: 500 steps a period, 4 periods
    opts = {"tol": 1e-12} if method == "implicit" else {}
    run = simulate(c, method=method, h=h, steps=2000, x0=x0, **opts)
    omega = _frequency(run.frames[:, 1, 0], h)
    assert omega == pytest.approx(np.sqrt(k / m), rel=2e-3)


def test_two_free_particles_oscillate_at_reduced_mass_frequency():
    k, m = 10.0, 0.5
    c = make_cloth([[0, 0, 0], [1.0, 0, 0]], [[0, 1]], k=k, mass=m, gravity=(0, 0, 0))
    h = 1e-3                                     # 3 periods of 2π/√(2k/m) ≈ 1 s
    run = simulate(c, method="explicit", h=h, steps=3000, x0=[[-0.05, 0, 0], [1.05, 0, 0]])
    length = run.frames[:, 1, 0] - run.frames[:, 0, 0]
    assert _frequency(length, h) == pytest.approx(np.sqrt(2 * k / m), rel=2e-3)
    # momentum is conserved (no external force)
    v = np.diff(run.frames, axis=0)[-1] / h
    assert abs((m * v).sum(axis=0)).max() < 1e-9


def test_explicit_step_follows_the_notes_order():
    rng = np.random.default_rng(5)
    c = grid(4, 4, pinned=[0], k_d=0.3, drag=0.1)
    x = c.x0 + 0.01 * rng.standard_normal(c.x0.shape)
    v = rng.standard_normal(c.x0.shape)
    v[0] = 0
    h = 1e-3
    a = total_force(c, x, v) / c.mass[:, None]       # a = M⁻¹ f
    a[0] = 0
    v1 = v + h * a                                   # v += h a
    x1 = x + h * v1                                  # x += h v (the new v)
    s = step_explicit(c, x, v, h)
    np.testing.assert_allclose(s.v, v1)
    np.testing.assert_allclose(s.x, x1)
    assert s.ok and s.status == "ok" and s.cg_iterations == 0


def _plain_explicit_step(c, x, v, h):
    """The notes' explicit step, its largest strain and energy, in plain numpy (np.add.at)."""
    i, j = c.springs[:, 0], c.springs[:, 1]
    d = x[j] - x[i]
    length = np.linalg.norm(d, axis=1)
    u = d / length[:, None]
    rate = np.sum((v[j] - v[i]) * u, axis=1)
    fij = (c.k * (length - c.rest_lengths) + c.k_d * rate)[:, None] * u     # Hooke + damping
    f = np.zeros_like(x)
    np.add.at(f, i, fij)
    np.add.at(f, j, -fij)
    f += c.mass[:, None] * c.gravity - c.drag * v
    a = f / c.mass[:, None]
    a[c.pinned] = 0
    v1 = v + h * a
    v1[c.pinned] = 0
    x1 = x + h * v1
    l1 = np.linalg.norm(x1[j] - x1[i], axis=1)
    e1 = (0.5 * np.sum(c.mass * np.sum(v1 * v1, axis=1))
          + 0.5 * np.sum(c.k * (l1 - c.rest_lengths) ** 2) - np.sum(c.mass * (x1 @ c.gravity)))
    return x1, v1, np.max(l1 / c.rest_lengths), e1


@pytest.mark.parametrize("cloth", [
    grid(9, 7, k=300.0, k_shear=200.0, k_bend=50.0, k_d=0.7, drag=0.2, pinned="top corners"),
    grid(17, 17, size=1.0, mass=0.2 / 17 ** 2, k=1e4, k_d=0.05, pinned="top corners"),
    make_cloth([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.5], [2, 0, 0]],
               [[0, 1], [3, 0], [1, 2], [2, 3], [1, 4], [4, 3], [2, 4]],
               k=[5.0, 7.0, 9.0, 11.0, 13.0, 15.0, 17.0], mass=[1.0, 2.0, 3.0, 4.0, 5.0],
               k_d=0.3, drag=0.1, pinned=[2]),
])
def test_explicit_step_and_diagnostics_match_a_plain_numpy_step(cloth):
    rng = np.random.default_rng(11)
    scale = cloth.rest_lengths.min()
    h = 1e-4
    for _ in range(3):                              # several random states, same cloth
        x = cloth.x0 + 0.2 * scale * rng.standard_normal(cloth.x0.shape)
        v = rng.standard_normal(cloth.x0.shape)
        v[cloth.pinned] = 0
        x1, v1, smax, e1 = _plain_explicit_step(cloth, x, v, h)
        s = step_explicit(cloth, x, v, h)
        assert s.ok
        np.testing.assert_allclose(s.v, v1, rtol=1e-12, atol=1e-12 * np.abs(v1).max())
        np.testing.assert_allclose(s.x, x1, rtol=1e-13, atol=1e-15)
        assert s.max_strain == pytest.approx(smax, rel=1e-13)   # of the new state
        assert s.energy == pytest.approx(e1, rel=1e-11, abs=1e-12)
    # the scratch arrays reused between calls never leak into a result
    f1 = total_force(cloth, x, v)
    keep = f1.copy()
    total_force(cloth, x1, -v)
    np.testing.assert_array_equal(f1, keep)


def test_explicit_blowup_diagnostics_describe_the_state_returned():
    c = grid(6, 6, k=1e4, mass=1e-3, pinned="top corners")
    rng = np.random.default_rng(2)
    x = c.x0 + 0.02 * rng.standard_normal(c.x0.shape)
    v = np.zeros_like(x)
    with pytest.warns(RuntimeWarning, match="blew up"):
        s = step_explicit(c, x, v, 0.05)
    assert s.status == "unstable" and not s.ok
    np.testing.assert_array_equal(s.x, x)              # the state before the step …
    _, _, _, e0 = _plain_explicit_step(c, x, v, 0.0)   # … and its strain and energy
    i, j = c.springs.T
    assert s.max_strain == pytest.approx(np.max(np.linalg.norm(x[j] - x[i], axis=1)
                                                / c.rest_lengths), rel=1e-13)
    assert s.energy == pytest.approx(e0, rel=1e-11)


def _hanging(m=8, k=1e4):
    return grid(m, m, k=k, pinned="top corners", k_d=1.0)


def test_implicit_bounded_where_explicit_is_reported_unstable():
    c = _hanging()
    h = 1 / 30
    with pytest.warns(RuntimeWarning, match="blew up at step"):
        exp = simulate(c, method="explicit", h=h, steps=300)
    assert not exp.ok and exp.status == "unstable"
    assert exp.unstable_step is not None and exp.unstable_step < 300
    assert f"blew up at step {exp.unstable_step}" in exp.message
    assert np.all(np.isfinite(exp.frames)) and np.all(np.isfinite(exp.x))
    imp = simulate(c, method="implicit", h=h, steps=300)
    assert imp.ok and imp.steps == 300
    assert np.all(np.isfinite(imp.frames))
    # bounded: no spring beyond a few rest lengths, the cloth stays near its pins
    assert imp.max_strain.max() < 3.0
    assert np.abs(imp.frames).max() < 5.0
    # it settles: the kinetic energy at the end is tiny compared with the potential drop
    ke = energy(c, imp.x, imp.v).kinetic
    assert ke < 1e-2 * (imp.energy[0] - imp.energy[-1])
    assert imp.cg_iterations[1:].min() > 0


def test_blowup_reported_in_step_info_not_nan():
    c = _hanging()
    x, v = c.x0.copy(), np.zeros_like(c.x0)
    for _ in range(100):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            s = step_explicit(c, x, v, 1 / 30)
        assert np.all(np.isfinite(s.x)) and np.all(np.isfinite(s.v))
        if not s.ok:
            assert s.status == "unstable" and "blew up" in s.message
            assert [str(w.message) for w in caught] == [s.message]   # warned once
            np.testing.assert_array_equal(s.x, x)     # the last good state is returned
            break
        assert not caught
        x, v = s.x, s.v
    else:
        pytest.fail("explicit Euler at k = 1e4, h = 1/30 should blow up")


@pytest.mark.parametrize("method", ["explicit", "implicit"])
def test_strain_limiting_keeps_springs_within_ten_percent(method):
    c = grid(10, 10, k=200.0, pinned="top corners")   # soft: super-elastic without limiting
    h = 1e-3 if method == "explicit" else 1 / 60
    free = simulate(c, method=method, h=h, steps=60 if method == "implicit" else 600)
    assert free.max_strain.max() > 1.2                        # super-elasticity
    x, v = c.x0.copy(), np.zeros_like(c.x0)
    for _ in range(60):
        step = step_explicit if method == "explicit" else step_implicit
        s = step(c, x, v, h if method == "implicit" else 1e-2 / 3, tau_c=0.1)
        x, v = s.x, s.v
        assert s.ok
        assert strain(c, x).max() <= 1.1 * (1 + 1e-8)
        assert s.max_strain <= 1.1 * (1 + 1e-8)


def test_limit_strain_moves_only_free_ends_and_converges():
    c = make_cloth([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1], [1, 2]], pinned=[0])
    x = np.array([[0, 0, 0], [1.5, 0, 0], [3.5, 0, 0.0]])
    res = limit_strain(c, x, tau_c=0.1, omega=1.0, margin=0.0)
    assert res.ok and res.status == "ok" and res.sweeps >= 1
    np.testing.assert_allclose(res.x[0], 0)
    np.testing.assert_allclose(strain(c, res.x), [1.1, 1.1])
    xo = limit_strain(c, x, tau_c=0.1).x             # over-relaxed: within the limit too
    assert np.all(strain(c, xo) <= 1.1 + 1e-12) and np.all(strain(c, xo) > 1.0)
    # springs within the limit are left alone
    res2 = limit_strain(c, c.x0, tau_c=0.1)
    assert res2.sweeps == 0 and np.array_equal(res2.x, c.x0)
    # one sweep is not enough for the chain: reported, with a warning
    with pytest.warns(RuntimeWarning, match="still longer"):
        res3 = limit_strain(c, x, tau_c=0.1, omega=1.0, margin=0.0, max_iter=1)
    assert not res3.ok and res3.status == "max_iter"


@pytest.mark.parametrize("method", ["explicit", "implicit"])
def test_pinned_particles_never_move(method):
    c = grid(7, 7, k=500.0, pinned=[[0, 0], [0, 6], [3, 3]])
    h = 2e-3 if method == "explicit" else 1 / 30
    v0 = np.random.default_rng(6).standard_normal(c.x0.shape)   # even with pinned velocities
    run = simulate(c, method=method, h=h, steps=50, v0=v0, tau_c=0.1,
                   colliders=[Plane(height=-0.3)])
    assert run.ok
    for p in c.pinned:
        assert np.array_equal(run.frames[:, p], np.broadcast_to(c.x0[p], run.frames[:, p].shape))


def test_implicit_agrees_with_explicit_as_h_goes_to_zero():
    rng = np.random.default_rng(7)
    c = grid(5, 5, k=800.0, k_d=0.5, drag=0.05, pinned="top corners")
    x = c.x0 + 0.02 * rng.standard_normal(c.x0.shape)
    x[c.pinned] = c.x0[c.pinned]
    v = 0.3 * rng.standard_normal(c.x0.shape)
    v[c.pinned] = 0
    errs = []
    for h in (1e-3, 1e-4, 1e-5):
        ve = step_explicit(c, x, v, h).v
        vi = step_implicit(c, x, v, h, tol=1e-12, definite=False).v
        errs.append(np.abs(vi - ve).max() / np.abs(ve - v).max())
    # the relative difference of the velocity change is O(h)
    assert errs[-1] < 1e-3
    assert errs[1] < errs[0] / 5 and errs[2] < errs[1] / 5


def test_implicit_solves_the_notes_linear_system():
    rng = np.random.default_rng(8)
    c = grid(5, 6, k=3e3, k_d=0.4, drag=0.1, pinned="top corners")
    x = c.x0 + 0.02 * rng.standard_normal(c.x0.shape)
    x[c.pinned] = c.x0[c.pinned]
    v = rng.standard_normal(c.x0.shape)
    v[c.pinned] = 0
    h = 1 / 30
    from anim_course.cloth import force_jacobians
    dfdx, dfdv = force_jacobians(c, x, definite=True)
    M = np.repeat(c.mass, 3)
    A_ref = np.diag(M) - h * h * dfdx.toarray() - h * dfdv.toarray()
    b_ref = h * total_force(c, x, v).ravel() + h * h * (dfdx @ v.ravel())
    A, b = implicit_system(c, x, v, h)
    np.testing.assert_allclose(A.toarray(), A_ref, atol=1e-10)
    np.testing.assert_allclose(b, b_ref, atol=1e-10)
    # the step's Δv solves the system on the free particles (compare with a direct solve)
    free = np.repeat(c.free, 3)
    dv_direct = np.zeros(b.size)
    dv_direct[free] = spla.spsolve(A.tocsr()[free][:, free], b[free])
    s = step_implicit(c, x, v, h, tol=1e-10)
    np.testing.assert_allclose((s.v - v).ravel(), dv_direct, atol=1e-8)
    assert s.residual < 1e-9 and s.cg_iterations > 0


@pytest.mark.parametrize("pc", ["block", "diagonal", "none"])
def test_modified_pcg_preconditioners_agree(pc):
    c = grid(6, 6, k=1e4, pinned="top corners")
    run = simulate(c, method="implicit", h=1 / 30, steps=10)
    ref = step_implicit(c, run.x, run.v, 1 / 30, tol=1e-10, preconditioner="block")
    out = step_implicit(c, run.x, run.v, 1 / 30, tol=1e-10, preconditioner=pc)
    np.testing.assert_allclose(out.v, ref.v, atol=1e-7)


def test_modified_pcg_reports_maxiter_and_indefinite():
    A = np.diag([1.0, 2.0, 3.0, 4.0])
    with pytest.warns(RuntimeWarning, match="stopped after 1 iterations"):
        res = modified_pcg(A, np.ones(4), tol=1e-14, max_iter=1)
    assert not res.ok and res.status == "max_iter" and res.cg_iterations == 1 and res.residual > 0
    with pytest.warns(RuntimeWarning, match="not positive definite"):
        res = modified_pcg(-A, np.ones(4))
    assert res.status == "indefinite"


def test_collisions_keep_cloth_outside_sphere_and_ground():
    c = grid(9, 9, size=1.0, k=2e3, origin=(-0.5, 0.5, 0.6))
    ball = Sphere((0, 0, 0.3), 0.3, friction=0.5)
    floor = Plane(height=0.0)
    run = simulate(c, method="implicit", h=1 / 60, steps=90, colliders=[ball, floor])
    assert run.ok
    last = run.frames[-1]
    assert ball.distance(last).min() > -1e-9
    assert floor.distance(last).min() > -1e-9
    # the middle of the sheet rests on top of the ball
    mid = last[c.index(4, 4)]
    assert mid[2] == pytest.approx(0.6, abs=0.05)


def test_stability_map_from_runs():
    c = grid(5, 5, pinned="top corners")
    res = stability_map(c, [1e-3, 1 / 30], [1e2, 1e4], method="explicit", steps=30)
    assert res.ok and res.stable.shape == (2, 2)
    assert res.stable[0, 0] and res.stable[1, 0] and not res.stable[1, 1]
    assert res.limit(1e4) == (1e-3, 1 / 30)
    imp = stability_map(c, [1 / 30], [1e4], method="implicit", steps=30)
    assert imp.stable.all() and (imp.unstable_step == -1).all()


@pytest.mark.parametrize("call, match", [
    (lambda c, x, v: step_explicit(c, x, v, 0.0), "`h`"),
    (lambda c, x, v: step_explicit(c, x, v, -0.1), "`h`"),
    (lambda c, x, v: step_implicit(c, x, v, 0.0), "`h`"),
    (lambda c, x, v: step_implicit(c, x, v, 0.01, tol=-1.0), "`tol`"),
    (lambda c, x, v: step_implicit(c, x, v, 0.01, preconditioner="ilu"), "preconditioner"),
    (lambda c, x, v: step_explicit(c, x[:-1], v, 0.01), "`x`"),
    (lambda c, x, v: step_explicit(c, x, v[:, :2], 0.01), "`v`"),
    (lambda c, x, v: step_explicit(c, x, v, 0.01, tau_c=-0.1), "tau_c"),
    (lambda c, x, v: simulate(c, method="rk4", h=0.01, steps=3), "method"),
    (lambda c, x, v: simulate(c, method="explicit", h=0.01, steps=-1), "steps"),
    (lambda c, x, v: limit_strain(c, x, tau_c=-0.1), "tau_c"),
    (lambda c, x, v: stability_map(c, [0.0], [1.0]), "hs"),
    (lambda c, x, v: stability_map(c, [0.1], [-1.0]), "ks"),
])
def test_bad_integrator_input(call, match):
    c = grid(3, 3, pinned="top corners")
    with pytest.raises(ValueError, match=match):
        call(c, c.x0.copy(), np.zeros_like(c.x0))


def test_nan_input_is_refused():
    c = grid(3, 3)
    x = c.x0.copy()
    x[0, 0] = np.nan
    with pytest.raises(ValueError, match="finite"):
        step_implicit(c, x, np.zeros_like(x), 0.01)


def test_explicit_stability_limit_is_two_over_omega_max_as_the_notebook_states():
    # 07_cloth, the stability map: a 6 × 6 cotton sheet, k = 10⁴ N/m: 2/ω_max = 0.51 ms, and
    # explicit (symplectic) Euler is stable just below it and blows up just above it
    small = grid(6, 6, density=0.2, k_d=0.05, pinned="top corners")
    h_lim = stable_step(small)
    assert round(h_lim * 1e3, 2) == 0.51
    m = stability_map(small, [0.95 * h_lim, 1.05 * h_lim], [1e4], method="explicit", steps=200)
    assert m.stable.tolist() == [[True, False]]
    # the coarse map of the notebook: stable at 0.3 ms, blown up at 1 ms
    coarse = stability_map(small, [3e-4, 1e-3], [1e4], method="explicit", steps=60)
    assert coarse.stable.tolist() == [[True, False]]


def test_stable_step_of_one_spring_is_two_over_omega():
    k, m = 40.0, 0.25
    c = make_cloth([[0, 0, 0], [1.0, 0, 0]], [[0, 1]], k=k, mass=m, pinned=[0])
    assert stable_step(c) == pytest.approx(2 / np.sqrt(k / m))


def test_density_gives_the_mass_of_a_real_fabric():
    c = grid(11, 11, density=0.2)                    # 1 m² of cotton
    assert c.mass.sum() == pytest.approx(0.2) and np.allclose(c.mass, 0.2 / 121)
    with pytest.raises(ValueError, match="density"):
        grid(3, 3, density=0.0)
