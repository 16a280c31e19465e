"""Timing helpers shared by every benchmark script.

A benchmark script defines ``CASES``: a list of :class:`Case`. Each case is a callable to
time; a case may name another case of the same script as its ``baseline``, and the table
then shows the ratio (baseline time / case time, so ``12.0x`` means twelve times faster
than the baseline measured in the same run). ``target_ms`` is the figure the issue asks
for; the table says whether it was met on this machine.

Run one script directly (``python benchmarks/bench_blending.py``) or all of them with
``python benchmarks/run.py [name ...]``.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field
from typing import Callable


@dataclass
class Case:
    figure: str
    run: Callable[[], object]
    baseline: str | None = None
    target_ms: float | None = None
    repeat: int = 7
    setup: Callable[[], object] | None = None
    note: str = ""


@dataclass
class Row:
    script: str
    figure: str
    median_ms: float
    cpu_ms: float = 0.0
    ratio: float | None = None
    baseline: str | None = None
    target_ms: float | None = None
    note: str = ""
    samples: list = field(default_factory=list)

    @property
    def verdict(self) -> str:
        if self.target_ms is None:
            return ""
        return "ok" if self.median_ms <= self.target_ms else "SLOW"


def time_case(case: Case) -> tuple[list[float], list[float]]:
    """Wall-clock and process CPU times (ms) of ``case.repeat`` runs after a warm-up.

    The CPU time (all threads of this process) is printed beside the wall time: on a
    machine shared with other work the wall time is inflated by waiting for a core,
    the CPU time much less so.
    """
    if case.setup is not None:
        case.setup()
    case.run()  # warm up (imports, caches)
    wall, cpu = [], []
    for _ in range(max(1, case.repeat)):
        c0, t0 = time.process_time(), time.perf_counter()
        case.run()
        wall.append(1e3 * (time.perf_counter() - t0))
        cpu.append(1e3 * (time.process_time() - c0))
    return wall, cpu


def run_cases(script: str, cases: list[Case]) -> list[Row]:
    rows: dict[str, Row] = {}
    for case in cases:
        samples, cpu = time_case(case)
        rows[case.figure] = Row(script, case.figure, statistics.median(samples),
                                statistics.median(cpu),
                                baseline=case.baseline, target_ms=case.target_ms,
                                note=case.note, samples=samples)
    for row in rows.values():
        if row.baseline is not None:
            if row.baseline not in rows:
                raise KeyError(f"{script}: baseline {row.baseline!r} is not a case")
            row.ratio = rows[row.baseline].median_ms / row.median_ms
    return list(rows.values())


def print_table(rows: list[Row]) -> None:
    head = (f"{'script':<18} {'figure':<58} {'median':>10} {'cpu':>10} {'vs baseline':>12} "
            f"{'target':>9}  ")
    print(head)
    print("-" * len(head))
    for r in rows:
        ratio = f"{r.ratio:.1f}x" if r.ratio is not None else "baseline" if any(
            o.baseline == r.figure for o in rows) else ""
        target = f"{r.target_ms:g} ms" if r.target_ms is not None else ""
        print(f"{r.script:<18} {r.figure:<58} {r.median_ms:>7.2f} ms {r.cpu_ms:>7.2f} ms "
              f"{ratio:>12} {target:>9}  "
              f"{r.verdict}{('  ' + r.note) if r.note else ''}")


def main(cases: list[Case], script: str = "") -> list[Row]:
    rows = run_cases(script, cases)
    print_table(rows)
    return rows
