"""Run every benchmark script (or the named ones) and print one table.

Usage::

    python benchmarks/run.py            # all of benchmarks/bench_*.py
    python benchmarks/run.py blending   # only bench_blending.py

Each figure is the median of several runs; "vs baseline" is the baseline's time divided
by the figure's time, both measured in this run on this machine.
"""

from __future__ import annotations

import importlib.util
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

from harness import print_table, run_cases  # noqa: E402


def load(path: pathlib.Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def main(argv: list[str]) -> int:
    scripts = sorted(HERE.glob("bench_*.py"))
    if argv:
        wanted = {a.removeprefix("bench_").removesuffix(".py") for a in argv}
        unknown = wanted - {p.stem.removeprefix("bench_") for p in scripts}
        if unknown:
            names = ", ".join(p.stem.removeprefix("bench_") for p in scripts)
            print(f"unknown benchmark(s) {sorted(unknown)}; available: {names}")
            return 2
        scripts = [p for p in scripts if p.stem.removeprefix("bench_") in wanted]
    rows = []
    for path in scripts:
        mod = load(path)
        rows += run_cases(path.stem.removeprefix("bench_"), mod.CASES)
    print_table(rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
