"""Cloth: one implicit (Baraff–Witkin, modified PCG) step and one explicit step.

Two sheets of 1 m × 1 m, k = 10⁴ N/m for all three spring kinds, pinned at the two top
corners, timed in the state they reach after 30 implicit steps of h = 1/30 s (falling and
swinging, so the solver has real work to do):

* *cotton-like*: 0.2 kg/m² in total (m_i = 0.2 / (n + 1)² kg), k_d = 0.05: a realistic
  cloth, whose implicit matrix is dominated by h²k and has a condition number of 10⁶–10⁷;
* *heavy*: m_i = 1 kg per particle, k_d = 1 (the sheet measured before realistic masses:
  its springs are stretched many times over, an easy system for CG).

Each implicit case is compared with the same step whose assembled system is solved
directly (SuperLU on the free degrees of freedom, symmetric mode, MMD(AᵀA + A) ordering),
measured in this run; the note gives the CG iterations, the relative difference
|Δv_CG − Δv_direct| / |Δv_direct|, the step's status and the largest strain of the state.
The cotton sheet is also solved with Baraff and Witkin's block-Jacobi preconditioner at
the same tolerance, to show what multigrid buys. Scaling: 16, 32, 64 and 128 cells a side.

Peer baseline: when ``taichi`` is installed (``pip install anim-course[bench]``), its CPU
implicit mass–spring example is timed at 32 and 64 cells in the same run and the course's
step is compared with it; otherwise the table says it was not available.

Run: ``python benchmarks/run.py cloth`` (or this file directly). The machine is shared:
compare the CPU column and the ratios, both measured in the same run.
"""

from __future__ import annotations

import os

# single-threaded BLAS: the vectors are small and the machine is shared
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pathlib  # noqa: E402
import sys  # noqa: E402
import warnings  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402

from harness import Case, main  # noqa: E402
from anim_course.cloth import grid, implicit_system, simulate, step_explicit, step_implicit  # noqa: E402

H = 1 / 30
K = 1e4
TOL = 1e-4
SIZES = (16, 32, 64, 128)
TARGETS_IMPLICIT = {"cotton": {32: 10.0, 64: 40.0, 128: 200.0}, "heavy": {}}
TARGETS_EXPLICIT = {64: 2.0}
#: Runs per timed step: about a second of steps each, so that the median is not one of the
#: machine's slow spells (two shared cores; the same case has varied 1.5× between runs).
REPEAT = {16: 41, 32: 41, 64: 21, 128: 7}
LOOSE = {"blowup_strain": 1e6, "blowup_speed": 1e6}     # time the step, whatever the state


def sheet(kind, cells):
    n = cells + 1
    if kind == "cotton":
        return grid(n, n, size=1.0, mass=0.2 / n ** 2, k=K, k_d=0.05, pinned="top corners")
    return grid(n, n, size=1.0, mass=1.0, k=K, k_d=1.0, pinned="top corners")


def state(cloth):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        run = simulate(cloth, method="implicit", h=H, steps=30, tol=1e-6, **LOOSE)
    return run.x, run.v, float(run.max_strain[-1])


def direct_step(cloth, x, v):
    """The same linearised step, solved directly on the free degrees of freedom."""
    A, b = implicit_system(cloth, x, v, H)
    free = np.repeat(cloth.free, 3)
    dv = np.zeros_like(b)
    dv.reshape(-1, 3)[cloth.pinned] = -v[cloth.pinned]
    rhs = b - A @ dv
    lu = spla.splu(A.tocsr()[free][:, free].tocsc(), permc_spec="MMD_AT_PLUS_A",
                   diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    dv[free] = lu.solve(rhs[free])
    v1 = v + dv.reshape(-1, 3)
    return x + H * v1, v1


def implicit(cloth, x, v, pc):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return step_implicit(cloth, x, v, H, tol=TOL, preconditioner=pc, max_iter=20000,
                             **LOOSE)


def note(cloth, x, v, vd, s, smax):
    dv = (vd - v).ravel()
    err = np.linalg.norm((s.v - v).ravel() - dv) / np.linalg.norm(dv)
    return (f"CG {s.cg_iterations} it, |Δv CG − direct|/|Δv| = {err:.1e}, status {s.status}, "
            f"state max strain {smax:.3f}")


CASES = []
for kind in ("cotton", "heavy"):
    for cells in SIZES:
        cloth = sheet(kind, cells)
        x, v, smax = state(cloth)
        label = f"{kind} {cells}x{cells} ({cloth.n_particles} particles)"
        base = f"direct solve, {label}"
        _, vd = direct_step(cloth, x, v)
        CASES.append(Case(base, (lambda c=cloth, x=x, v=v: direct_step(c, x, v)),
                          repeat=1 if cells >= 64 else 3,
                          note="baseline: the same system, SuperLU (symmetric mode)"))
        s = implicit(cloth, x, v, "multigrid")
        CASES.append(Case(
            f"implicit step, multigrid PCG, {label}",
            (lambda c=cloth, x=x, v=v: implicit(c, x, v, "multigrid")),
            baseline=base, target_ms=TARGETS_IMPLICIT[kind].get(cells),
            repeat=REPEAT[cells], note=note(cloth, x, v, vd, s, smax)))
        if kind == "cotton" and cells <= 64:
            s = implicit(cloth, x, v, "block")
            CASES.append(Case(
                f"implicit step, block-Jacobi PCG, {label}",
                (lambda c=cloth, x=x, v=v: implicit(c, x, v, "block")),
                baseline=base, repeat=3, note=note(cloth, x, v, vd, s, smax)))
        if kind == "cotton":
            h_exp = 1e-4         # explicit Euler needs h ≲ 2/ω_max: tiny for a realistic sheet
            CASES.append(Case(
                f"explicit step, {label}",
                (lambda c=cloth, x=x, v=v: step_explicit(c, x, v, h_exp, **LOOSE)),
                target_ms=TARGETS_EXPLICIT.get(cells), repeat=8 * REPEAT[cells]))


TAICHI_SIZES = (32, 64)


def _taichi_cases():
    """Taichi's own CPU implicit mass–spring example at 32 and 64 cells, if installed.

    The example sizes its sparse-matrix builders for at most 10,000 triplets, fewer than
    a 32 × 32 sheet's stiffness matrix holds (it crashes there); the builders are made
    with room for every spring's four 2 × 2 blocks instead. One CPU thread, like the
    course's step (BLAS is single-threaded above).
    """
    try:
        import importlib

        ti = importlib.import_module("taichi")
        example = importlib.import_module("taichi.examples.simulation.implicit_mass_spring")
    except Exception as exc:   # not installed, or the example moved
        return [Case(f"taichi implicit mass–spring example (CPU), {n}x{n}", lambda: None,
                     repeat=1, note=f"not available here ({type(exc).__name__}); "
                                    "pip install anim-course[bench] to compare")
                for n in TAICHI_SIZES]
    ti.init(arch=ti.cpu, cpu_max_num_threads=1, log_level=ti.WARN)
    builder = ti.linalg.SparseMatrixBuilder
    cases = []
    for n in TAICHI_SIZES:
        room = 16 * (2 * n * (n + 1) + 2 * n * n) + 4 * (n + 1) ** 2

        def roomy(rows, cols, max_num_triplets=0, **kw):
            return builder(rows, cols, max_num_triplets=room, **kw)

        ti.linalg.SparseMatrixBuilder = roomy
        try:
            sim = example.Cloth(N=n)
        finally:
            ti.linalg.SparseMatrixBuilder = builder
        cases.append(Case(f"taichi implicit mass–spring example (CPU), {n}x{n}",
                          (lambda sim=sim: sim.update(H)), repeat=REPEAT[n],
                          note="peer: a 2D sheet (2 unknowns per particle, no bending "
                               "springs), float32, direct sparse LDLᵀ each step"))
    return cases


TAICHI = _taichi_cases()
CASES.extend(TAICHI)
for n, peer in zip(TAICHI_SIZES, TAICHI):
    if peer.repeat > 1:                       # taichi ran: the course's step against it
        cloth = sheet("cotton", n)
        x, v, _ = state(cloth)
        CASES.append(Case(
            f"implicit step, multigrid PCG, cotton {n}x{n}, against taichi",
            (lambda c=cloth, x=x, v=v: implicit(c, x, v, "multigrid")),
            baseline=peer.figure, repeat=REPEAT[n],
            note="the course's 3D step (3 unknowns per particle, bending springs too)"))


if __name__ == "__main__":
    main(CASES, "cloth")
